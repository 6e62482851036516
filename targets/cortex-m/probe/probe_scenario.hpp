// The deterministic scenario the Cortex-M instruction-count probes run
// (step_probe, bench/cortex-m/fixed_float_probe): a seeded stream of
// observations and a scripted teacher. Integer-only, no heap.
#pragma once

#include <cstdint>

#include "rprime/core/action.hpp"
#include "rprime/core/agent.hpp"

namespace rprime::probe {

// Next observation: ranges uniform in 150..5349 mm, one disc invalid in
// 1 of 16 observations, bump in 1 of 50.
inline core::observation next_observation(core::rng_stream& rng) {
  core::observation o;
  for (auto& r : o.range_mm) r = static_cast<std::uint16_t>(150 + rng.next() % 5200u);
  o.valid_mask = static_cast<std::uint8_t>(0x7Fu & ~(rng.next() % 16u == 0 ? 1u << (rng.next() % 7u) : 0u));
  o.bump = rng.next() % 50u == 0;
  return o;
}

// Scripted teacher: back off on bump, forward when the front (min of discs
// 1..5) is beyond 800 mm, else spin towards the freer side.
inline core::action teacher(const core::observation& o) {
  std::uint16_t front = o.range_mm[1];
  for (int i = 2; i <= 5; ++i) front = o.range_mm[i] < front ? o.range_mm[i] : front;
  if (o.bump) return core::action::backward;
  if (front > 800) return core::action::forward;
  return o.range_mm[0] > o.range_mm[6] ? core::action::spin_left : core::action::spin_right;
}

}  // namespace rprime::probe
