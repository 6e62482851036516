// Deterministic learning on random sonar readings, for the flash store
// tests: the tables they save are full and differ per seed. No host
// facilities (store_test also runs on the cross targets).
#pragma once

#include <cstdint>

#include "rprime/core/controller.hpp"

namespace rprime::test {

// How learn_randomly draws an observation: every disc valid, each range
// min_mm + (a draw mod span_mm), contact when a draw mod bump_one_in is 0;
// the draws come from rng_stream{seed, stream}.
struct random_readings {
  std::uint32_t stream;
  std::uint32_t min_mm;
  std::uint32_t span_mm;
  std::uint32_t bump_one_in;
};

// `steps` learning steps of `c` on readings drawn as `how` says.
inline void learn_randomly(core::paper_controller& c, std::uint32_t seed, int steps, const random_readings& how) {
  core::rng_stream rng{seed, how.stream};
  for (int i = 0; i < steps; ++i) {
    core::observation o;
    for (auto& r : o.range_mm) r = static_cast<std::uint16_t>(how.min_mm + rng.next() % how.span_mm);
    o.valid_mask = 0x7F;
    o.bump = rng.next() % how.bump_one_in == 0;
    (void)c.learn_step(o);
  }
}

}  // namespace rprime::test
