#include "rprime/experiment/runner.hpp"

#include <memory>
#include <numbers>

#include "rprime/core/policy_image.hpp"
#include "rprime/experiment/reflex_link.hpp"
#include "rprime/experiment/sim_link.hpp"
#include "rprime/sim/rng.hpp"
#include "rprime/sim/simulator.hpp"

namespace rprime::experiment {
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

class eval_trajectory_sink final : public step_sink {
 public:
  eval_trajectory_sink(std::vector<eval_point>* out, std::uint32_t episode) : out_(out), episode_(episode) {}
  bool on_step(const step_event& e) override {
    if (out_ != nullptr) out_->push_back({episode_, static_cast<float>(e.x_mm), static_cast<float>(e.y_mm), e.bump_after});
    return true;
  }

 private:
  std::vector<eval_point>* out_;
  std::uint32_t episode_;
};

// Passes every step on with its phase changed to `as` (the teacher arm's
// learning phase is driven by the teacher but counted as learning).
class relabel_sink final : public step_sink {
 public:
  relabel_sink(step_sink* inner, phase as) : inner_(inner), as_(as) {}
  bool on_step(const step_event& e) override {
    step_event c = e;
    c.ph = as_;
    return inner_->on_step(c);
  }

 private:
  step_sink* inner_;
  phase as_;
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

void eval_summary::add(const eval_episode& e) {
  ++episodes;
  steps += e.steps;
  collisions += e.collisions;
  contacts += e.contacts;
  forward += e.forward;
  distance_mm += e.distance_mm;
  dither += e.dither;
  coverage_cells += e.coverage_cells;
  if (e.longest_collision_run > longest_collision_run) longest_collision_run = e.longest_collision_run;
  pinned += e.pinned ? 1 : 0;
  parked += e.parked ? 1 : 0;
  if (e.stuck) {
    ++stuck;
  } else {
    free_steps += e.steps;
    free_collisions += e.collisions;
  }
}

posix::result<void> evaluate_greedy(const sim::world& w, const sim::robot_config& r, runtime_controller& ctrl,
                                    std::uint64_t seed, const eval_options& o, eval_summary& out) {
  out = eval_summary{};
  auto made = make_sim_link(w, r, seed);
  if (!made) return made.error();
  std::unique_ptr<robot_link> link = std::move(made).value();
  if (o.reflex != nullptr) link = std::make_unique<reflex_link>(std::move(link), *o.reflex);
  sim::simulator& sim = *link->simulator();
  phase_runner s(*link, ctrl);
  reactive_teacher teacher(o.teacher);
  for (std::uint32_t ep = 0; ep < o.episodes; ++ep) {
    // Motors stopped first, so the settling period does not carry the last
    // episode's command: every controller starts from exactly the sampled pose.
    s.stop_robot();
    const auto p = sim.sample_start_pose();
    if (p.ok()) (void)sim.set_pose(p.value().x_mm, p.value().y_mm, p.value().theta_rad);
    (void)link->next_period();  // settle: a fresh scan at the new pose
    s.restart_episode();
    teacher.reset();
    eval_recorder rec(o.rules, o.end_when_stuck);
    eval_trajectory_sink traj(o.trajectory, ep);
    tee_sink recorded(&rec, o.trajectory != nullptr ? &traj : nullptr);
    tee_sink sink(&recorded, o.watch);
    const phase_result pr = o.teacher_drives ? s.run(phase::teacher, o.steps, &sink, &teacher)
                                             : s.run(phase::eval, o.steps, &sink);
    out.add(rec.episode());
    if (pr.reason == phase_end::interrupted) break;
  }
  link->close();
  return {};
}

posix::result<void> evaluate_greedy(const sim::world& w, const sim::robot_config& r, runtime_controller& ctrl,
                                    std::uint64_t seed, std::uint32_t episodes, std::uint32_t steps, eval_summary& out,
                                    const control::reflex_config* reflex, bool full_length) {
  eval_options o;
  o.episodes = episodes;
  o.steps = steps;
  o.reflex = reflex;
  o.end_when_stuck = !full_length;
  return evaluate_greedy(w, r, ctrl, seed, o, out);
}

run_outcome simulate_run(const sim::world& w, const sim::robot_config& r, const run_spec& spec) {
  run_outcome out;
  auto ctrl = std::make_unique<runtime_controller>(spec.encoder, spec.shield);
  core::agent_config ac = spec.agent;
  ac.seed = agent_seed(spec.seed);
  if (ctrl->configure(ac) != core::status::ok) {
    out.error = std::string("agent configuration: ") + core::describe_invalid(ac);
    return out;
  }
  if (ctrl->configure_bands(spec.bands) != core::status::ok) {
    out.error = std::string("band configuration: ") + core::describe_invalid(spec.bands);
    return out;
  }
  auto made = make_sim_link(w, r, spec.seed);
  if (!made) {
    out.error = made.error().message;
    return out;
  }
  std::unique_ptr<robot_link> link = std::move(made).value();
  const reflex_link* reflex = nullptr;
  if (spec.safety_reflex) {
    auto wrapped = std::make_unique<reflex_link>(std::move(link), spec.reflex);
    reflex = wrapped.get();
    link = std::move(wrapped);
  }

  phase_runner s(*link, *ctrl);
  metrics_recorder metrics(spec.window, spec.tail);
  trajectory_sink traj(out.trajectory);
  tee_sink sink(&metrics, spec.record_trajectory ? &traj : nullptr);
  if (spec.record_trajectory) out.trajectory.reserve(std::size_t{spec.teacher_steps} + spec.learn_steps);
  reactive_teacher teacher(spec.teacher);

  phase_result pr = s.run(phase::teacher, spec.teacher_steps, &sink, &teacher);
  if (pr.reason == phase_end::completed) {
    if (spec.teacher_drives) {
      relabel_sink as_learning(&sink, phase::learn);
      pr = s.run(phase::teacher, spec.learn_steps, &as_learning, &teacher);
    } else {
      pr = s.run(phase::learn, spec.learn_steps, &sink);
    }
  }
  s.stop_robot();
  link->close();
  metrics.finish();
  out.interrupted = pr.reason == phase_end::interrupted;
  if (pr.reason == phase_end::link_down) {
    out.error = pr.message;
    return out;
  }
  out.teacher = metrics.totals(phase::teacher);
  out.learn = metrics.totals(phase::learn);
  out.learn_tail_collisions = metrics.learn_tail_collisions();
  out.learn_head_collisions = metrics.learn_head_collisions();
  out.windows = metrics.windows();
  out.final_rho = ctrl->rho_double();
  out.saturations = ctrl->saturations();
  out.table_crc = ctrl->table_crc();
  out.reflex_overrides = reflex != nullptr ? reflex->reflex().counters().overrides : 0;
  out.image.resize(ctrl->image_bytes());
  const auto n = save_image(*ctrl, 0, out.image.data(), out.image.size());
  out.image.resize(n.ok() ? n.value() : 0);

  if (spec.eval_episodes > 0 && !out.interrupted) {
    eval_options eo;
    eo.episodes = spec.eval_episodes;
    eo.steps = spec.eval_steps;
    eo.end_when_stuck = !spec.eval_full_length;
    eo.reflex = spec.safety_reflex ? &spec.reflex : nullptr;
    eo.teacher_drives = spec.teacher_drives;
    eo.teacher = spec.teacher;
    if (const auto evaluated = evaluate_greedy(w, r, *ctrl, eval_seed(spec.seed), eo, out.eval); !evaluated) {
      out.error = evaluated.error().message;
      return out;
    }
  }
  out.ok = true;
  return out;
}

}  // namespace rprime::experiment
