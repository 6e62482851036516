#include "rprime/host/runner.hpp"

#include <memory>
#include <numbers>

#include "rprime/core/policy_image.hpp"
#include "rprime/host/reflex_link.hpp"
#include "rprime/host/sim_link.hpp"
#include "rprime/sim/rng.hpp"
#include "rprime/sim/simulator.hpp"

namespace rprime::host {
namespace {

class trajectory_sink final : public step_sink {
 public:
  explicit trajectory_sink(std::vector<trajectory_point>& out) : out_(&out) {}
  bool on_step(const step_event& e) override {
    out_->push_back(trajectory_point_of(e));
    return true;
  }

 private:
  std::vector<trajectory_point>* out_;
};

class tee_sink final : public step_sink {
 public:
  tee_sink(step_sink* a, step_sink* b) : a_(a), b_(b) {}
  bool on_step(const step_event& e) override {
    const bool ka = a_ == nullptr || a_->on_step(e);
    const bool kb = b_ == nullptr || b_->on_step(e);
    return ka && kb;
  }

 private:
  step_sink* a_;
  step_sink* b_;
};

}  // namespace

trajectory_point trajectory_point_of(const step_event& e) {
  trajectory_point p{e.ph, static_cast<float>(e.x_mm), static_cast<float>(e.y_mm), e.bump_after};
  p.theta_deg = static_cast<float>(e.theta_rad * 180.0 / std::numbers::pi);
  if (e.obs != nullptr) {
    for (std::size_t i = 0; i < p.range_mm.size(); ++i) p.range_mm[i] = e.obs->range_mm[i];
    p.valid_mask = e.obs->valid_mask;
  }
  if (e.rec != nullptr) {
    p.state = e.rec->state;
    p.phi = static_cast<float>(e.rec->phi.to_double());
    p.reward = static_cast<float>(e.rec->reward.to_double());
  }
  p.act = e.act;
  return p;
}

std::uint32_t agent_seed(std::uint64_t seed) {
  std::uint64_t s = seed ^ 0xA6E27C0FFEEull;
  return static_cast<std::uint32_t>(sim::rng::splitmix(s) >> 32);
}

std::uint64_t eval_seed(std::uint64_t seed) {
  std::uint64_t s = seed ^ 0xE7A1E7A1E7A1ull;
  return sim::rng::splitmix(s);
}

bool evaluate_greedy(const sim::world& w, const sim::robot_config& r, controller& ctrl, std::uint64_t seed,
                     std::uint32_t episodes, std::uint32_t steps, eval_summary& out, std::string& error,
                     const control::reflex_config* reflex, bool full_length, step_sink* watch) {
  out = eval_summary{};
  std::unique_ptr<robot_link> link = make_sim_link(w, r, seed, error);
  if (!link) return false;
  if (reflex != nullptr) link = std::make_unique<reflex_link>(std::move(link), *reflex);
  sim::simulator& sim = *link->simulator();
  session s(*link, ctrl);
  for (std::uint32_t ep = 0; ep < episodes; ++ep) {
    const auto p = sim.sample_start_pose();
    if (p.ok()) (void)sim.set_pose(p.value().x_mm, p.value().y_mm, p.value().theta_rad);
    (void)link->next_period();  // settle: a fresh scan at the new pose
    s.restart_episode();
    eval_recorder rec(50, 500, 500.0, !full_length);
    tee_sink sink(&rec, watch);
    const phase_result pr = s.run(phase::eval, steps, &sink);
    const eval_episode& e = rec.episode();
    ++out.episodes;
    out.steps += e.steps;
    out.collisions += e.collisions;
    out.contacts += e.contacts;
    out.forward += e.forward;
    out.distance_mm += e.distance_mm;
    out.dither += e.dither;
    if (e.stuck) {
      ++out.stuck;
      out.stuck_bumping += e.stuck_bumping ? 1 : 0;
    } else {
      out.free_steps += e.steps;
      out.free_collisions += e.collisions;
    }
    if (pr.reason == stop_reason::interrupted) break;
  }
  link->close();
  return true;
}

run_outcome simulate_run(const sim::world& w, const sim::robot_config& r, const run_spec& spec) {
  run_outcome out;
  auto ctrl = std::make_unique<controller>(spec.encoder);
  core::agent_config ac = spec.agent;
  ac.seed = agent_seed(spec.seed);
  if (ctrl->configure(ac) != status::ok) {
    out.error = std::string("agent configuration: ") + core::describe_invalid(ac);
    return out;
  }
  if (ctrl->configure_bands(spec.bands) != status::ok) {
    out.error = std::string("band configuration: ") + core::describe_invalid(spec.bands);
    return out;
  }
  std::unique_ptr<robot_link> link = make_sim_link(w, r, spec.seed, out.error);
  if (!link) return out;
  const reflex_link* reflex = nullptr;
  if (spec.safety_reflex) {
    auto wrapped = std::make_unique<reflex_link>(std::move(link), spec.reflex);
    reflex = wrapped.get();
    link = std::move(wrapped);
  }

  session s(*link, *ctrl);
  metrics_recorder metrics(spec.window, spec.tail);
  trajectory_sink traj(out.trajectory);
  tee_sink sink(&metrics, spec.record_trajectory ? &traj : nullptr);
  if (spec.record_trajectory) out.trajectory.reserve(std::size_t{spec.teacher_steps} + spec.learn_steps);
  reactive_teacher teacher(spec.teacher);

  phase_result pr = s.run(phase::teacher, spec.teacher_steps, &sink, &teacher);
  if (pr.reason == stop_reason::completed) pr = s.run(phase::learn, spec.learn_steps, &sink);
  s.stop_robot();
  link->close();
  metrics.finish();
  out.interrupted = pr.reason == stop_reason::interrupted;
  if (pr.reason == stop_reason::link_down) {
    out.error = pr.message;
    return out;
  }
  out.teacher = metrics.totals(phase::teacher);
  out.learn = metrics.totals(phase::learn);
  out.learn_tail_collisions = metrics.learn_tail_collisions();
  out.windows = metrics.windows();
  out.final_rho = ctrl->rho_double();
  out.saturations = ctrl->saturations();
  out.table_crc = ctrl->table_crc();
  out.reflex_overrides = reflex != nullptr ? reflex->reflex().counters().overrides : 0;
  out.image.resize(ctrl->image_bytes());
  const auto n = save_image(*ctrl, 0, out.image.data(), out.image.size());
  out.image.resize(n.ok() ? n.value() : 0);

  if (spec.eval_episodes > 0 && !out.interrupted) {
    if (!evaluate_greedy(w, r, *ctrl, eval_seed(spec.seed), spec.eval_episodes, spec.eval_steps, out.eval,
                         out.error, spec.safety_reflex ? &spec.reflex : nullptr, spec.eval_full_length)) {
      return out;
    }
  }
  out.ok = true;
  return out;
}

}  // namespace rprime::host
