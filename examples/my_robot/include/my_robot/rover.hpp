// The "Rover R7": a made-up differential-drive robot, as its vendor would
// describe it to someone porting rprime. It stands in for real hardware:
// here it is simulated in-process (a 4 m x 4 m room with a pillar), but the
// interface is the register-level one a driver would see.
//
//   Ultrasonic ring: 7 transducers numbered CLOCKWISE from the right:
//     0 = right (-90 deg), 1 = -50, 2 = -25, 3 = 0 (ahead), 4 = +25,
//     5 = +50, 6 = left (+90 deg). They fire round-robin, one every 20 ms
//     (a full sweep in 140 ms). Each result is a range in CENTIMETRES,
//     0 = no echo (nothing within 4 m), plus the tick it was taken at.
//   Drive: two wheel speed registers in mm/s, each clamped to +-500 mm/s;
//     axle track 300 mm.
//   Bumper: two front switches, bit 0 = left, bit 1 = right; held while in
//     contact. A wheel push against an obstacle stalls (the rover does not
//     move into it).
//   Timer: a free-running 32-bit millisecond tick counter (wraps).
#pragma once

#include <array>
#include <cstdint>

namespace my_robot {

inline constexpr std::uint8_t rover_sonar_count = 7;
inline constexpr std::int32_t rover_max_wheel_mm_s = 500;
inline constexpr std::int32_t rover_track_mm = 300;
inline constexpr double rover_radius_mm = 180.0;

struct pose {
  double x_mm = 0;
  double y_mm = 0;
  double heading_deg = 0;  // counter-clockwise from +x
};

class rover {
 public:
  // Starts at `start` with the ring empty (no echo yet) and the wheels still.
  explicit rover(pose start = {1000.0, 1000.0, 0.0});

  // --- the registers a driver sees ---
  [[nodiscard]] std::uint16_t sonar_range_cm(std::uint8_t transducer) const { return range_cm_[transducer]; }
  [[nodiscard]] std::uint32_t sonar_stamp_ms(std::uint8_t transducer) const { return stamp_ms_[transducer]; }
  void set_wheel_speeds(std::int32_t left_mm_s, std::int32_t right_mm_s);
  [[nodiscard]] std::uint8_t bumper_bits() const { return bumper_; }
  [[nodiscard]] std::uint32_t ticks_ms() const { return ticks_ms_; }

  // --- the simulation (a real robot just lives on) ---
  // Moves time on by `ms`: drives the wheels in 10 ms steps, fires the
  // transducers that are due.
  void advance(std::uint32_t ms);
  [[nodiscard]] const pose& where() const { return pose_; }
  [[nodiscard]] double odometer_mm() const { return odometer_mm_; }

 private:
  void move(double dt_s);
  void fire(std::uint8_t transducer);

  pose pose_;
  std::int32_t left_mm_s_ = 0;
  std::int32_t right_mm_s_ = 0;
  std::array<std::uint16_t, rover_sonar_count> range_cm_{};
  std::array<std::uint32_t, rover_sonar_count> stamp_ms_{};
  std::uint8_t bumper_ = 0;
  std::uint32_t ticks_ms_ = 0;
  std::uint32_t next_fire_ms_ = 0;
  std::uint8_t next_transducer_ = 0;
  double odometer_mm_ = 0;
};

}  // namespace my_robot
