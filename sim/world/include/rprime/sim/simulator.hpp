// The simulated Pioneer: a world, a robot, and seeded random streams.
//
// Per control step a caller does: command(v); advance(dt); sense().
// Determinism: for equal world, robot, seeds and call sequence, every
// output is bit-identical. The three random streams are independent, so
// paired experiments can share them across arms:
//   noise    - sonar noise and dropouts. Every sense() consumes a fixed
//              number of draws (per disc: one Gaussian and one uniform),
//              whatever the geometry, so step k always sees the same draws.
//   dynamics - random-walk people.
//   start    - sample_start_pose() (and the pose reset() picks).
// advance(), sense() and the accessors never allocate; they are not
// thread-safe on one object (use one simulator per thread).
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "rprime/core/action.hpp"
#include "rprime/core/status.hpp"
#include "rprime/hal/bump.hpp"
#include "rprime/hal/clock.hpp"
#include "rprime/hal/motor.hpp"
#include "rprime/posix/result.hpp"
#include "rprime/sim/free_space.hpp"
#include "rprime/sim/geometry.hpp"
#include "rprime/sim/rng.hpp"
#include "rprime/sim/robot.hpp"
#include "rprime/sim/sonar_model.hpp"
#include "rprime/sim/spatial_grid.hpp"
#include "rprime/sim/world.hpp"

namespace rprime::sim {

// World frame: x right, y up (mm); theta CCW from +x (radians).
struct pose {
  double x_mm = 0.0;  // mm
  double y_mm = 0.0;  // mm
  double theta_rad = 0.0;  // kept in (-pi, pi]
};

// Wheel speeds, mm/s.
struct wheel_speeds {
  double left_mm_s = 0.0;  // left wheel
  double right_mm_s = 0.0;  // right wheel
};

// One reading of every disc, taken at one instant.
struct sonar_scan {
  std::array<std::uint16_t, max_sonars> range_mm{};  // min..max range of the model
  std::uint16_t valid_mask = 0;  // bit i: disc i had an echo (else range = max, flagged)
  std::uint8_t count = 0;        // discs in use (robot_config::sonars.size())
  hal::millis taken_ms = 0;      // simulated time of the reading

  // true when disc i had an echo.
  [[nodiscard]] bool valid(std::size_t i) const { return ((valid_mask >> i) & 1u) != 0; }
  // The controller's view: discs 0..6 (missing discs read invalid) + bump.
  [[nodiscard]] rprime::core::observation to_observation(bool bump) const;
};

// Seeds of the simulator's random streams.
struct stream_seeds {
  std::uint64_t noise = 0;  // sonar noise and dropouts
  std::uint64_t dynamics = 0;  // people's random walks
  std::uint64_t start = 0;  // start poses
  // The three stream seeds derived (splitmix64) from one run seed.
  static stream_seeds from(std::uint64_t seed);
};

// What one advance() did.
struct step_info {
  bool blocked = false;    // the motion was cut short by contact
  bool bumped = false;     // bumped() after the step
  double moved_mm = 0.0;   // path length actually travelled, >= 0
};

// The 2D Pioneer 1 world: kinematics, contact, sonar, people. Deterministic
// for given seeds; not thread-safe.
class simulator {
 public:
  // Returns: "" if a simulator can be built from these, otherwise what is
  // wrong (the robot config, or the sonar model resolved from world and
  // robot). A world with no room for the robot is allowed: see
  // start_pose_found().
  static std::string check(const world& w, const robot_config& r);

  // Builds the simulator and calls reset(seed). Allocates (free-space grid,
  // obstacle state); nothing after construction does.
  // Throws: std::invalid_argument with check()'s message if it is not ""
  // (make_simulator() returns that message instead).
  simulator(world w, robot_config r, std::uint64_t seed = 0);

  // Reseeds the streams, puts people back at their starts, zeroes time,
  // odometry and the command, and places the robot at a sampled start pose
  // (at the world's bounds centre if there is no free space; then
  // start_pose_found() is false).
  void reset(std::uint64_t seed);
  // The same with the three stream seeds given.
  void reset(const stream_seeds& seeds);
  // false when the last reset found no free start pose.
  [[nodiscard]] bool start_pose_found() const { return start_found_; }

  // Teleports the robot. Does not touch time, odometry or the streams.
  // Returns: ok; invalid_argument on non-finite input; out_of_range if the
  // robot's circle would overlap an obstacle or a solid interior (nothing
  // changes).
  core::status set_pose(double x_mm, double y_mm, double theta_rad);

  // Draws a pose (uniform heading) in free space, from the start stream:
  // clearance >= clearance_mm from every surface and person, not inside a
  // solid, not inside a closed room of edges, reachable from world::home if
  // set (see free_space.hpp). Does not move the robot.
  // Returns: the pose; not_found if 1000 draws found no such place.
  core::result<pose> sample_start_pose(double clearance_mm = 150.0);

  // Sets the body velocity held from now on, clamped to the robot's
  // limits (clamp() in robot.hpp).
  void command(hal::velocity v);
  // Commands the robot profile's velocity for `a`.
  void command(core::action a) { command(robot_.actions.of(a)); }
  // The velocity held (after clamping).
  [[nodiscard]] hal::velocity commanded() const { return cmd_; }

  // Advances simulated time by dt: people move (they wait rather than walk
  // into the robot), then the robot follows the commanded velocity (exact
  // arcs) until it would touch an obstacle, where it stops, never
  // penetrating. Rotation is never blocked (the body is a circle).
  step_info advance(hal::millis dt);

  // One reading per disc at the current pose and time, with noise and
  // dropouts from the noise stream, then the sonar_model's fault models
  // (stuck, zero_reading, all_max) from their own stream (derived from the
  // noise seed; drawn only when a fault rate is > 0).
  sonar_scan sense();
  // The same without noise and dropouts (specular loss still applies);
  // consumes no random draws.
  [[nodiscard]] sonar_scan sense_ideal() const;

  // Contact: set when the last advance was blocked, and kept while the
  // robot stays within contact_tolerance_mm of an obstacle or person.
  [[nodiscard]] bool bumped() const { return bump_.any(); }
  // Which side touches: left/right of the heading; both for a frontal or
  // rear contact within +/-20 deg of the axis.
  [[nodiscard]] hal::bump_state bump_state() const { return bump_; }
  static constexpr double contact_tolerance_mm = 1.0;  // contact distance, mm

  // The robot's pose.
  [[nodiscard]] pose get_pose() const { return pose_; }
  // Path length travelled since reset, mm (forward and backward both add).
  [[nodiscard]] double odometry_mm() const { return odometry_mm_; }
  // Wheel speeds of the motion actually made in the last advance (0 when
  // blocked): R,L = v +/- omega x robot_config::wheel_offset_mm.
  [[nodiscard]] wheel_speeds wheels() const { return wheels_; }
  // Body velocity actually achieved in the last advance (mm/s, deg/s).
  [[nodiscard]] double actual_v_mm_s() const { return actual_v_; }
  // Rotational velocity achieved, deg/s.
  [[nodiscard]] double actual_omega_deg_s() const { return actual_omega_; }

  // Simulated time since reset: exact (64-bit) and as the HAL clock.
  [[nodiscard]] std::uint64_t time_ms() const { return time_ms_; }
  // time_ms() as a wrapping hal::millis.
  [[nodiscard]] hal::millis clock_ms() const { return static_cast<hal::millis>(time_ms_); }

  // Distance from the robot's circle to the nearest surface or person, mm
  // (0 at contact; no_hit in an empty world).
  [[nodiscard]] double clearance() const;

  // Where the people are now (same order as world::dynamics()).
  [[nodiscard]] std::span<const circle> people() const { return people_; }

  // The world.
  [[nodiscard]] const world& get_world() const { return world_; }
  // The robot model.
  [[nodiscard]] const robot_config& robot() const { return robot_; }
  // The sonar parameters in effect (defaults <- world <- robot overrides).
  [[nodiscard]] const sonar_model& sonar() const { return sonar_; }
  // Where the robot's centre can be.
  [[nodiscard]] const free_space& free() const { return free_; }
  // The seeds of the last reset.
  [[nodiscard]] const stream_seeds& seeds() const { return seeds_; }

 private:
  struct walker {
    std::size_t next = 1;   // path: index of the waypoint walked to
    int step = 1;           // path: +1 forward, -1 back (ping-pong)
    vec2 heading{1.0, 0.0}; // random walk: unit direction
    double leg_left_s = 0.0;
  };

  void reset_people();
  void move_people(double dt_s);
  double robot_sweep(vec2 p, vec2 dir, double len) const;  // free travel along dir (exact below len)
  bool static_within(vec2 p, double r) const;  // a static surface closer than r to p
  double clearance_at(vec2 p) const;          // centre to nearest surface or person
  void update_bump(bool blocked, vec2 blocked_dir);
  double true_range(std::size_t disc) const;   // nearest echo of a disc's cone, or no_hit
  double cast(const ray& r) const;  // nearest echo along r, or no_hit
  void apply_faults(sonar_scan& scan);  // the sonar_model's fault models, from fault_rng_

  world world_;
  robot_config robot_;
  sonar_model sonar_;
  free_space free_;
  spatial_grid grid_;
  std::vector<vec2> ray_dirs_;  // robot frame, disc-major: sonars x rays
  std::vector<circle> people_;
  std::vector<walker> walkers_;
  stream_seeds seeds_;
  rng noise_rng_;
  rng dynamics_rng_;
  rng start_rng_;
  rng fault_rng_;
  std::array<std::uint64_t, max_sonars> stuck_until_ms_{};  // disc stuck while time_ms_ < this
  std::array<std::uint16_t, max_sonars> stuck_mm_{};        // the reading a stuck disc repeats
  std::uint16_t stuck_valid_ = 0;                           // bit i: that reading was valid
  pose pose_;
  hal::velocity cmd_;
  hal::bump_state bump_;
  wheel_speeds wheels_;
  double actual_v_ = 0.0;
  double actual_omega_ = 0.0;
  double odometry_mm_ = 0.0;
  std::uint64_t time_ms_ = 0;
  bool start_found_ = false;
};

// Why `s`'s world cannot host its robot, or "" when it can: a home
// (world::home) where the robot does not fit (inside a wall or box, or
// outside the world), or no free start pose at all (a room smaller than
// the robot, zero-size bounds, a huge radius). Commands refuse such worlds
// instead of placing the robot inside an obstacle.
std::string describe_unplaceable(const simulator& s);

// A simulator of `w` and `r` seeded `seed`, or why there can be none
// (check()'s message). Running out of memory is not an error here:
// std::bad_alloc goes on to the program's entry point, which reports it.
posix::result<std::unique_ptr<simulator>> make_simulator(world w, robot_config r, std::uint64_t seed = 0);

}  // namespace rprime::sim
