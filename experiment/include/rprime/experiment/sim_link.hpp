// The in-process simulator as a robot_link (sim::simulator + sim::sim_hal).
#pragma once

#include <memory>
#include <string>

#include "rprime/experiment/robot_link.hpp"
#include "rprime/sim/loader.hpp"
#include "rprime/sim/robot.hpp"
#include "rprime/sim/world.hpp"

namespace rprime::host {

// Loads o.world (name or path) and o.robot, applies o.noise_fraction, and
// builds a simulator seeded with o.seed. nullptr + `error` on failure.
std::unique_ptr<robot_link> open_sim_link(const link_options& o, std::string& error);

// The same from an already loaded world and robot (experiments load once
// and build one simulator per run).
std::unique_ptr<robot_link> make_sim_link(const sim::world& w, const sim::robot_config& r, std::uint64_t seed,
                                          std::string& error);

// Loads the world and robot `o` names (noise override applied to the
// robot's sonar layer). Returns false and sets `error` on failure.
bool load_sim_setup(const link_options& o, sim::world& w, sim::robot_config& r, std::string& error);

}  // namespace rprime::host
