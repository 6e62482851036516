// A double-precision reference agent fed the same transitions and actions
// as the fixed-point controller for the 10,000-step golden scenario. The
// fixed-point table must stay within `table_tolerance` reward units of it,
// and ρ within 1 %.
#include <catch2/catch.hpp>

#include <cmath>

#include "core/scenario.hpp"
#include "rprime/core/controller.hpp"

using namespace rprime;
using namespace rprime::core;

namespace {
constexpr double table_tolerance = 0.5;  // reward units
constexpr double rho_relative_tolerance = 0.01;

class reference_agent {
 public:
  explicit reference_agent(const agent_config& c)
      : algo_(c.algo), phi_src_(c.phi), alpha_(c.alpha.to_double()), beta_(c.r.beta.to_double()),
        gamma_(c.q.gamma.to_double()), bump_reward_(c.rewards.bump.to_double()) {
    reward_[0] = c.rewards.forward.to_double();
    reward_[1] = c.rewards.spin_right.to_double();
    reward_[2] = c.rewards.spin_left.to_double();
    reward_[3] = c.rewards.backward.to_double();
  }

  // The controller encoded `s` (state, φ, bump) and took `a` there.
  void step(std::uint16_t s, double phi, bool bump, action a) {
    if (has_prev_) {
      const double r = bump ? bump_reward_ : reward_[static_cast<int>(prev_a_)];
      const bool weighted = algo_ == algorithm::rprime || algo_ == algorithm::qprime;
      const double rp = weighted ? r * (phi_src_ == phi_source::reached ? phi : prev_phi_) : r;
      double& cell = q_[prev_s_][static_cast<int>(prev_a_)];
      if (algo_ == algorithm::q || algo_ == algorithm::qprime) {
        cell += alpha_ * (rp + gamma_ * max(s) - cell);
      } else {
        cell += alpha_ * (rp - rho_ + max(s) - cell);
        if (cell >= max(prev_s_)) {
          rho_ += beta_ * (rp - rho_ + max(s) - max(prev_s_));
          ++rho_updates_;
        }
      }
    }
    has_prev_ = true;
    prev_s_ = s;
    prev_a_ = a;
    prev_phi_ = phi;
  }

  double value(int s, int a) const { return q_[s][a]; }
  double rho() const { return rho_; }
  int rho_updates() const { return rho_updates_; }

 private:
  double max(int s) const {
    double m = q_[s][0];
    for (int a = 1; a < 4; ++a) m = std::fmax(m, q_[s][a]);
    return m;
  }
  algorithm algo_;
  phi_source phi_src_;
  double alpha_, beta_, gamma_;
  double reward_[4]{};
  double bump_reward_ = 0;
  double q_[65][4]{};
  double rho_ = 0;
  bool has_prev_ = false;
  std::uint16_t prev_s_ = 0;
  action prev_a_ = action::forward;
  double prev_phi_ = 1;
  int rho_updates_ = 0;
};

paper_controller g_ctrl;

void compare(const agent_config& cfg) {
  reference_agent ref(cfg);
  test::run_golden_scenario(g_ctrl, cfg, [&](int, const observation&, action a) {
    const step_record& r = g_ctrl.last();
    ref.step(r.state, r.phi.to_double(), r.bump, a);
  });
  double worst = 0;
  for (int s = 0; s < 65; ++s) {
    for (int a = 0; a < 4; ++a) {
      worst = std::fmax(worst, std::fabs(g_ctrl.value_double(static_cast<std::uint16_t>(s), static_cast<action>(a)) -
                                         ref.value(s, a)));
    }
  }
  INFO("algorithm " << to_string(cfg.algo) << ": worst table error " << worst << ", rho " << g_ctrl.rho_double()
                    << " vs " << ref.rho() << ", rho updates " << g_ctrl.counters().rho_updates << " vs "
                    << ref.rho_updates());
  CHECK(worst <= table_tolerance);
  CHECK(g_ctrl.saturations() == 0);
  if (cfg.algo == algorithm::r || cfg.algo == algorithm::rprime) {
    CHECK(std::fabs(g_ctrl.rho_double() - ref.rho()) <= rho_relative_tolerance * std::fabs(ref.rho()));
    CHECK(std::abs(static_cast<int>(g_ctrl.counters().rho_updates) - ref.rho_updates()) <= 10);
    CHECK(ref.rho() != 0.0);
  }
}
}  // namespace

TEST_CASE("fixed-point R' tracks a double reference over 10,000 steps", "[core][reference]") {
  compare(test::golden_config());
  agent_config cfg = test::golden_config();
  cfg.phi = phi_source::acted;
  compare(cfg);
}

TEST_CASE("fixed-point R tracks a double reference over 10,000 steps", "[core][reference]") {
  agent_config cfg = test::golden_config();
  cfg.algo = algorithm::r;
  compare(cfg);
  cfg.r.beta = q30::from_ratio(1, 100000);  // β = 1e-5 still moves ρ
  compare(cfg);
}

TEST_CASE("fixed-point Q and Q' track a double reference over 10,000 steps", "[core][reference]") {
  agent_config cfg = test::golden_config();
  cfg.algo = algorithm::q;
  compare(cfg);
  cfg.algo = algorithm::qprime;
  cfg.q.gamma = q30::from_ratio(95, 100);
  compare(cfg);
}
