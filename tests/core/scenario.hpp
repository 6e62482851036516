// A self-contained, integer-only toy world for core tests that need a long
// deterministic run (golden CRC, double reference, allocation count). No
// simulator, no floating point, no host facilities: the cross targets
// (Cortex-M under QEMU, qemu-user) rerun the same scenario and must
// reproduce golden_table_crc / golden_rho_raw bit for bit.
//
// The world keeps one range per sonar disc. forward shortens the front
// discs by ~25 mm (bumping below 230 mm), backward lengthens them by ~15 mm,
// a spin rotates the ring by one disc and draws a fresh range for the disc
// that comes into view. About 1 reading in 64 is invalid.
#pragma once

#include <cstdint>

#include "rprime/core/action.hpp"
#include "rprime/core/controller.hpp"

namespace rprime::test {

class toy_world {
 public:
  explicit toy_world(std::uint32_t seed) : rng_(seed == 0 ? 1u : seed) {
    for (auto& d : mm_) d = fresh_range();
  }

  [[nodiscard]] core::observation observe() {
    core::observation o{};
    for (unsigned d = 0; d < core::sonar_count; ++d) {
      const std::int32_t noisy = mm_[d] + static_cast<std::int32_t>(next() % 21u) - 10;
      o.range_mm[d] = static_cast<std::uint16_t>(noisy < 0 ? 0 : noisy);
      if ((next() & 63u) != 0) o.valid_mask = static_cast<std::uint8_t>(o.valid_mask | (1u << d));
    }
    o.bump = bump_;
    return o;
  }

  void apply(core::action a) {
    switch (a) {
      case core::action::forward:
        if (!bump_) {
          for (unsigned d = 1; d <= 5; ++d) mm_[d] -= 20 + static_cast<std::int32_t>(next() % 11u);
          mm_[0] += static_cast<std::int32_t>(next() % 21u) - 10;
          mm_[6] += static_cast<std::int32_t>(next() % 21u) - 10;
        }
        break;
      case core::action::backward:
        for (unsigned d = 1; d <= 5; ++d) mm_[d] += 10 + static_cast<std::int32_t>(next() % 11u);
        bump_ = false;
        break;
      case core::action::spin_left:  // the ring turns right-to-left: disc i sees what disc i+1 saw
        for (unsigned d = 0; d + 1 < core::sonar_count; ++d) mm_[d] = mm_[d + 1];
        mm_[core::sonar_count - 1] = fresh_range();
        bump_ = false;
        break;
      case core::action::spin_right:
        for (unsigned d = core::sonar_count - 1; d > 0; --d) mm_[d] = mm_[d - 1];
        mm_[0] = fresh_range();
        bump_ = false;
        break;
    }
    for (auto& d : mm_) {
      if (d < 150) d = 150;
      if (d > 6000) d = 6000;
    }
    for (unsigned d = 1; d <= 5; ++d) {
      if (mm_[d] < 230) bump_ = true;
    }
  }

  // A scripted avoider: forward while the front is clear, else spin toward
  // the side with more room.
  static core::action teacher(const core::observation& o) {
    std::uint16_t front = 65535;
    for (unsigned d = 1; d <= 5; ++d) {
      if (((o.valid_mask >> d) & 1u) != 0 && o.range_mm[d] < front) front = o.range_mm[d];
    }
    if (!o.bump && front > 600) return core::action::forward;
    return o.range_mm[0] >= o.range_mm[6] ? core::action::spin_left : core::action::spin_right;
  }

 private:
  std::uint32_t next() {  // xorshift32
    rng_ ^= rng_ << 13;
    rng_ ^= rng_ >> 17;
    rng_ ^= rng_ << 5;
    return rng_;
  }
  std::int32_t fresh_range() { return 250 + static_cast<std::int32_t>(next() % 3500u); }

  std::uint32_t rng_;
  std::int32_t mm_[core::sonar_count]{};
  bool bump_ = false;
};

// The golden scenario: agent seed 2024, world seed 12345, default
// configuration otherwise (R', α 0.2, β 0.001, ε 0.1), 2000 teacher steps
// then 8000 learning steps.
inline constexpr std::uint32_t golden_agent_seed = 2024;
inline constexpr std::uint32_t golden_world_seed = 12345;
inline constexpr int golden_teach_steps = 2000;
inline constexpr int golden_total_steps = 10000;
// The expected result (agent::table_crc() and rho_raw()). A change here is a
// change of the learning arithmetic or of this scenario: justify it.
inline constexpr std::uint32_t golden_table_crc = 0xA07CDF15u;
inline constexpr std::int64_t golden_rho_raw = 328773992827;  // ρ ≈ 76.55

// Runs the golden scenario on `c` (reset and configured here). `on_step`
// is called after every step with (step index, observation, action).
template <class Controller, class OnStep>
void run_golden_scenario(Controller& c, const core::agent_config& cfg, OnStep&& on_step) {
  c.reset();
  (void)c.configure(cfg);
  toy_world w(golden_world_seed);
  for (int i = 0; i < golden_total_steps; ++i) {
    const core::observation o = w.observe();
    const core::action a = i < golden_teach_steps ? c.teach_step(o, toy_world::teacher(o)) : c.learn_step(o);
    on_step(i, o, a);
    w.apply(a);
  }
}

inline core::agent_config golden_config() {
  core::agent_config cfg;
  cfg.seed = golden_agent_seed;
  return cfg;
}

// A hand-made encoded state of a three-signal encoder (the agent tests
// step the agent on states directly, without an encoder).
inline core::encoded_state es(std::uint16_t state, core::q16 phi, bool bump = false) {
  core::encoded_state s{};
  s.state = state;
  s.phi = phi;
  s.bump = bump;
  s.signal_count = 3;
  return s;
}

}  // namespace rprime::test
