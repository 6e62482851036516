#include "rprime/experiment/phase_runner.hpp"

#include "rprime/experiment/interrupt_flag.hpp"
#include "rprime/sim/simulator.hpp"

namespace rprime::experiment {
namespace {

core::action ask_teacher(void* ctx, const core::observation& obs) { return static_cast<action_source*>(ctx)->next(obs); }

control::loop_config with_actions(control::loop_config cfg, const robot_link& link) {
  cfg.actions = link.actions();
  return cfg;
}

}  // namespace

const char* to_string(phase p) {
  switch (p) {
    case phase::teacher: return "teacher";
    case phase::learn: return "learn";
    case phase::eval: return "eval";
    case phase::run: return "run";
  }
  return "?";
}

const char* to_string(phase_end r) {
  switch (r) {
    case phase_end::completed: return "completed";
    case phase_end::sink_stopped: return "stopped";
    case phase_end::source_ended: return "teacher finished";
    case phase_end::interrupted: return "interrupted";
    case phase_end::link_down: return "link down";
  }
  return "?";
}

phase_runner::phase_runner(robot_link& link, runtime_controller& ctrl, control::loop_config cfg, std::uint32_t max_failed_periods)
    : link_(&link),
      ctrl_(&ctrl),
      loop_(ctrl, link.sonar(), link.bump(), link.motor(), link.clock(), with_actions(cfg, link)),
      max_failed_(max_failed_periods) {}

phase_result phase_runner::run(phase ph, std::uint64_t steps, step_sink* sink, action_source* teacher) {
  phase_result res;
  auto stop = [&](phase_end why, std::string msg = {}) {
    stop_robot();
    res.reason = why;
    res.message = std::move(msg);
    return res;
  };
  if (ph == phase::teacher && teacher == nullptr) return stop(phase_end::source_ended, "no teacher");
  sim::simulator* truth = link_->simulator();
  std::uint32_t failed = 0;
  while (res.steps < steps) {
    if (interrupted()) return stop(phase_end::interrupted);
    if (ph == phase::teacher && teacher->finished()) return stop(phase_end::source_ended);
    const double odo_before = truth != nullptr ? truth->odometry_mm() : 0.0;
    core::status s = core::status::ok;
    switch (ph) {
      case phase::teacher: s = loop_.tick_teach(ask_teacher, teacher); break;
      case phase::learn: s = loop_.tick_learn(); break;
      case phase::eval:
      case phase::run: s = loop_.tick_eval(); break;
    }
    const core::status paced = link_->next_period();
    if (paced != core::status::ok && interrupted()) return stop(phase_end::interrupted);
    if (paced != core::status::ok) return stop(phase_end::link_down, std::string("robot link: ") + to_string(paced));
    if (s != core::status::ok) {
      if (++failed >= max_failed_) {
        return stop(phase_end::link_down, std::string("sensors or motor failing for ") + std::to_string(failed) +
                                                " periods (last: " + to_string(s) + ")");
      }
      continue;
    }
    failed = 0;
    const auto bump = link_->bump().read();
    step_event e;
    e.step = step_;
    e.ph = ph;
    e.obs = &loop_.last().obs;
    e.rec = &loop_.last().step;
    e.act = loop_.last().step.act;
    e.bump_after = bump.ok() && bump.value().any();
    if (truth != nullptr) {
      const sim::pose p = truth->get_pose();
      e.has_truth = true;
      e.moved_mm = truth->odometry_mm() - odo_before;
      e.x_mm = p.x_mm;
      e.y_mm = p.y_mm;
      e.theta_rad = p.theta_rad;
      e.truth = truth;
    }
    ++step_;
    ++res.steps;
    if (sink != nullptr && !sink->on_step(e)) return stop(phase_end::sink_stopped);
  }
  return res;
}

}  // namespace rprime::experiment
