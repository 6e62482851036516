// Everything in rprime::sim (library rprime_sim_world, alias rprime::sim).
#pragma once

#include "rprime/sim/geometry.hpp"
#include "rprime/sim/loader.hpp"
#include "rprime/sim/robot.hpp"
#include "rprime/sim/sim_hal.hpp"
#include "rprime/sim/simulator.hpp"
#include "rprime/sim/world.hpp"
