// The robot a host command drives: the in-process simulator (sim_link.hpp),
// a PSOS robot on a serial port or TCP, or a CAN robot; the program's
// open_robot_link() (rprime/host/robot_link.hpp) chooses among them.
//
// A link gives the controller the HAL (sonar, motor, bump, clock) and paces
// it: next_period() returns when the next control period's sensor data is
// in (the simulator advances one period; a real robot waits for its clock).
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "rprime/control/action_profile.hpp"
#include "rprime/core/status.hpp"
#include "rprime/hal/bump.hpp"
#include "rprime/hal/clock.hpp"
#include "rprime/hal/motor.hpp"
#include "rprime/hal/sonar.hpp"

namespace rprime::sim {
class simulator;
}

namespace rprime::experiment {

// Which robot to open. Exactly one backend: `world` (default "corridor")
// unless serial, tcp or can is set.
struct link_options {
  std::string world = "corridor";  // shipped world name, or a .toml/.map path
  std::string robot;               // robot file name/path; "" = Pioneer 1
  bool allow_outside_includes = false;  // world file includes may leave its directory
  std::uint64_t seed = 1;          // simulator stream seed (start pose, noise, people)
  double noise_fraction = -1.0;    // >= 0 overrides the sonar noise (simulator only)
  std::string serial;              // PSOS robot on a serial device
  std::uint32_t baud = 9600;  // serial rate
  std::string tcp;                 // PSOS robot at HOST:PORT
  std::string robot_profile;       // PSOS: decode with this profile (a SYNC2 subclass, e.g. p3dx) whatever the robot says; "" = by SYNC2
  std::string can;                 // CAN robot on a SocketCAN interface
  double give_up_s = 10.0;         // PSOS/CAN: after a link loss, wait this long for the robot (s, > 0)
  bool safety_reflex = false;      // route the HAL through control::safety_reflex (off: the paper's setup)
};

// A robot (simulated, PSOS or CAN) as the HAL plus its control period.
class robot_link {
 public:
  virtual ~robot_link() = default;

  // The sonar ring.
  [[nodiscard]] virtual hal::sonar& sonar() = 0;
  // The drive.
  [[nodiscard]] virtual hal::motor& motor() = 0;
  // Contact.
  [[nodiscard]] virtual hal::bump& bump() = 0;
  // The link's clock (simulated time for the simulator).
  [[nodiscard]] virtual const hal::clock& clock() const = 0;
  // The velocity of each action on this robot (a simulated robot's file
  // may set them; a real robot uses the defaults).
  [[nodiscard]] virtual control::action_profile actions() const { return {}; }

  // Blocks until the next control period has begun (its sensor data is
  // fresh). Returns: ok; link_down when the robot stopped talking.
  virtual core::status next_period() = 0;

  // Stops the robot (best effort) and closes the connection. Idempotent;
  // the destructor calls it.
  virtual void close() = 0;

  // One line for logs, e.g. "simulator: world 'corridor' (sim/worlds/corridor.toml)".
  [[nodiscard]] virtual std::string describe() const = 0;

  // The simulator behind the link, for ground truth (pose, odometry) and
  // plots; nullptr for a real robot.
  [[nodiscard]] virtual sim::simulator* simulator() { return nullptr; }
};

}  // namespace rprime::experiment
