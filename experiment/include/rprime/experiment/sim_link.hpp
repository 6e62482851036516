// The in-process simulator as a robot_link (sim::simulator + sim::sim_hal).
#pragma once

#include <memory>
#include <string>

#include "rprime/experiment/robot_link.hpp"
#include "rprime/posix/result.hpp"
#include "rprime/sim/loader.hpp"
#include "rprime/sim/robot.hpp"
#include "rprime/sim/world.hpp"

namespace rprime::experiment {

// Loads o.world (name or path) and o.robot, applies o.noise_fraction, and
// builds a simulator seeded with o.seed; or says why it cannot.
posix::result<std::unique_ptr<robot_link>> open_sim_link(const link_options& o);

// The same from an already loaded world and robot (experiments load once
// and build one simulator per run).
posix::result<std::unique_ptr<robot_link>> make_sim_link(const sim::world& w, const sim::robot_config& r,
                                                         std::uint64_t seed);

// Loads the world and robot `o` names into `w` and `r` (noise override
// applied to the robot's sonar layer), or says why it cannot.
posix::result<void> load_sim_setup(const link_options& o, sim::world& w, sim::robot_config& r);

}  // namespace rprime::experiment
