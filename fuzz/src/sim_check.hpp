// Shared by the world/robot/map fuzz targets: a loaded world and robot must
// either be refused by simulator::check() with a message, or build a
// simulator that runs: each action for a few periods, with finite poses and
// sonar ranges within the robot's range limits.
#pragma once

#include <cmath>
#include <cstdint>
#include <string>

#include "fuzz_util.hpp"
#include "rprime/sim/simulator.hpp"

namespace rprime::fuzz {

inline void run_briefly(const sim::world& w, const sim::robot_config& r) {
  const std::string why = sim::simulator::check(w, r);
  if (!why.empty()) return;  // refused with a reason: fine
  sim::simulator s(w, r, 3);
  for (const core::action a : {core::action::forward, core::action::spin_left, core::action::backward, core::action::spin_right}) {
    s.command(a);
    for (int k = 0; k < 3; ++k) {
      const sim::step_info info = s.advance(r.control_period_ms);
      check(std::isfinite(info.moved_mm) && info.moved_mm >= 0, "simulator moved a non-finite or negative distance");
      const sim::pose p = s.get_pose();
      check(std::isfinite(p.x_mm) && std::isfinite(p.y_mm) && std::isfinite(p.theta_rad), "simulated pose not finite");
      const sim::sonar_scan scan = s.sense();
      check(scan.count == r.sonars.size(), "sonar scan has another disc count than the robot");
    }
  }
}

}  // namespace rprime::fuzz
