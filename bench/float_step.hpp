// Bench-only: the paper's R' controller step (three-signal fuzzy encode,
// reward, R' update, ε-greedy choice) in floating point, for the
// fixed-vs-float comparison on the host (bench/fixed_vs_float_bench.cpp)
// and on Cortex-M (bench/cortex-m/fixed_float_probe.cpp).
//
// Same algorithm as rprime::core::paper_controller with the default
// agent_config (algorithm::rprime, phi_source::reached) and band_config:
// the same trapezoids (lower set falls 1 -> 0 across boundary ± half-width,
// nearer set wins a tie), min of the valid front discs, φ = mean of the
// three winning degrees, the same update order (greedy tested after the
// update, Fig. 2), and the same three rng_streams drawing one value each
// per step. Only the number type differs: T is float or double. Each
// division is replaced by a reciprocal computed once, as the fixed-point
// code does. Freestanding: no heap, no libm, no exceptions.
#pragma once

#include <cstdint>

#include "rprime/core/action.hpp"
#include "rprime/core/agent.hpp"
#include "rprime/core/fuzzy.hpp"

namespace rprime::bench {

template <class T>
class float_controller {
 public:
  static constexpr int state_count = 65;
  static constexpr int bump_state = 64;

  // Hyperparameters of the default agent_config (α 0.2, β 0.001, ε 0.1,
  // paper rewards) and the default bands.
  explicit float_controller(std::uint32_t seed) { configure(seed); }

  void configure(std::uint32_t seed) {
    const core::band_config b{};
    for (int i = 0; i < 3; ++i) {
      boundary_[i] = static_cast<T>(b.boundary_mm[i]);
      lo_[i] = static_cast<std::int32_t>(b.boundary_mm[i]) - b.half_width_mm[i];
      hi_[i] = static_cast<std::int32_t>(b.boundary_mm[i]) + b.half_width_mm[i];
      inv_two_w_[i] = T(1) / static_cast<T>(2 * b.half_width_mm[i]);
    }
    explore_rng_ = core::rng_stream(seed, 0);
    action_rng_ = core::rng_stream(seed, 1);
    tie_rng_ = core::rng_stream(seed, 2);
    epsilon_threshold_ = (std::uint64_t{1} << 32) / 10;  // ε = 0.1 of 2^32
    for (auto& row : table_) {
      for (T& v : row) v = T(0);
    }
    rho_ = T(0);
    has_prev_ = false;
  }

  struct encoded {
    int state;
    T phi;
    bool bump;
  };

  [[nodiscard]] encoded encode(const core::observation& o) const {
    bool front_valid = false;
    std::uint16_t front = 0;
    for (unsigned d = 1; d <= 5; ++d) {
      if (((o.valid_mask >> d) & 1u) == 0) continue;
      if (!front_valid || o.range_mm[d] < front) front = o.range_mm[d];
      front_valid = true;
    }
    T deg[3];
    const int l = classify(o.range_mm[0], (o.valid_mask & 1u) != 0, deg[0]);
    const int f = classify(front, front_valid, deg[1]);
    const int r = classify(o.range_mm[6], ((o.valid_mask >> 6) & 1u) != 0, deg[2]);
    const T phi = (deg[0] + deg[1] + deg[2]) * (T(1) / T(3));
    return {o.bump ? bump_state : (l << 4) | (f << 2) | r, phi, o.bump};
  }

  core::action learn_step(const core::observation& o) { return step(encode(o), true, core::action::forward, false); }
  core::action teach_step(const core::observation& o, core::action teacher) { return step(encode(o), false, teacher, true); }

  [[nodiscard]] T value(int s, int a) const { return table_[s][a]; }
  [[nodiscard]] T rho() const { return rho_; }

 private:
  // The winning set (0 nearest .. 3 farthest) and its degree in `deg`.
  int classify(std::uint16_t mm, bool valid, T& deg) const {
    deg = T(1);
    if (!valid) return 3;
    std::int32_t m = mm;
    if (m < core::fuzzy_min_mm) m = core::fuzzy_min_mm;
    if (m > core::fuzzy_max_mm) m = core::fuzzy_max_mm;
    for (int i = 0; i < 3; ++i) {
      if (m < lo_[i]) return i;
      if (m <= hi_[i]) {
        const T up = (static_cast<T>(m) - boundary_[i]) * inv_two_w_[i] + T(0.5);
        if (static_cast<T>(m) <= boundary_[i]) {
          deg = T(1) - up;
          return i;
        }
        deg = up;
        return i + 1;
      }
    }
    return 3;
  }

  [[nodiscard]] T max_value(int s) const {
    T m = table_[s][0];
    for (int a = 1; a < 4; ++a) m = table_[s][a] > m ? table_[s][a] : m;
    return m;
  }

  core::action step(const encoded& s, bool allow_explore, core::action forced, bool use_forced) {
    if (has_prev_) {
      const T r = s.bump ? T(-700) : reward_[static_cast<int>(prev_action_)];
      const T rp = r * s.phi;
      T& cell = table_[prev_state_][static_cast<int>(prev_action_)];
      const T next_max = max_value(s.state);
      cell += alpha_ * (rp - rho_ + next_max - cell);
      const T cur_max = max_value(prev_state_);
      if (cell == cur_max) rho_ += beta_ * (rp - rho_ + max_value(s.state) - cur_max);
    }
    const std::uint32_t u_explore = explore_rng_.next();
    const std::uint32_t u_action = action_rng_.next();
    const std::uint32_t u_tie = tie_rng_.next();
    const T best = max_value(s.state);
    int ties[4];
    std::uint32_t n = 0;
    for (int a = 0; a < 4; ++a) {
      if (table_[s.state][a] == best) ties[n++] = a;
    }
    // cppcheck-suppress shiftTooManyBits ; the product is 64-bit (std::uint64_t{u_tie} * n)
    core::action act = static_cast<core::action>(ties[(std::uint64_t{u_tie} * n) >> 32]);
    if (use_forced) {
      act = forced;
    } else if (allow_explore && u_explore < epsilon_threshold_) {
      act = static_cast<core::action>(u_action >> 30);
    }
    prev_state_ = s.state;
    prev_action_ = act;
    has_prev_ = true;
    return act;
  }

  T table_[state_count][4]{};
  T rho_ = T(0);
  T alpha_ = T(0.2);
  T beta_ = T(0.001);
  T reward_[4]{T(100), T(50), T(50), T(-50)};
  T boundary_[3]{};
  T inv_two_w_[3]{};
  std::int32_t lo_[3]{};
  std::int32_t hi_[3]{};
  std::uint64_t epsilon_threshold_ = 0;
  core::rng_stream explore_rng_{};
  core::rng_stream action_rng_{};
  core::rng_stream tie_rng_{};
  int prev_state_ = 0;
  core::action prev_action_ = core::action::forward;
  bool has_prev_ = false;
};

}  // namespace rprime::bench
