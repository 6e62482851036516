// The PSOS standard SIP (server information packet), types 0x32 (stopped),
// 0x33 (moving) and 0x31 (no motor power), decoded with integer arithmetic
// into mm, mm/s and milliradians (psos-protocol.md §4). Freestanding.
#pragma once

#include <cstddef>
#include <cstdint>

#include "rprime/core/status.hpp"
#include "rprime/psos/packet.hpp"

namespace rprime::psos {

inline constexpr std::uint8_t sip_no_power = 0x31;  // UNCONFIRMED: 0x31 is CARMEN's value for M1's "no motor power"; ARIA accepts only 0x32/0x33
inline constexpr std::uint8_t sip_stopped = 0x32;  // SIP type: motors stopped
inline constexpr std::uint8_t sip_moving = 0x33;  // SIP type: moving
// true for the SIP packet types 0x31..0x33.
constexpr bool is_sip_type(std::uint8_t t) { return t >= sip_no_power && t <= sip_moving; }

// Conversion factors of one robot model, as scaled integers (ARIA
// ArRobotTypes / params files). Every *_e6 value is the factor x 10^6.
struct robot_profile {
  const char* subclass;          // SYNC2 subclass ARIA selects it by, e.g. "psos1m"
  std::int32_t dist_conv_e6;     // mm per position unit x 1e6 (P1: 0.05066)
  std::int32_t angle_conv_e9;    // rad per heading unit x 1e9 (ARIA built-in 0.0061359; its psos1m.p says 0.00614)
  std::int32_t vel_conv_e6;      // mm/s per wheel-speed unit x 1e6 (2.5332)
  std::int32_t range_conv_e6;    // mm per sonar unit x 1e6 (0.1734)
  std::int32_t diff_conv_mm;     // rad/s = (R - L) / 2 / diff_conv_mm (P1: 300). UNCONFIRMED: ARIA's DiffConv, not a measured wheelbase
  std::int16_t vel2_divisor;     // mm/s per VEL2 unit (4)
  std::int16_t max_vel_mm_s;     // TransVelMax
  std::int16_t max_rot_deg_s;    // RotVelMax
  std::uint8_t sonar_count;      // discs 0 .. sonar_count-1
  std::uint16_t heading_units;   // heading units per turn (1024)
};

// The selectable profiles, Pioneer 1 first:
//   Pioneer 1 (ARIA pion1m/psos1m, identical factors);
//   Pioneer AT (ARIA pionat): DistConv 0.07, max 500 mm/s.
inline constexpr robot_profile profiles[] = {
    {"psos1m", 50660, 6135900, 2533200, 173400, 300, 4, 400, 100, 7, 1024},
    {"pionat", 70000, 6135900, 2533200, 173400, 300, 4, 500, 100, 7, 1024},
};
inline constexpr const robot_profile& pioneer1 = profiles[0];  // the Pioneer 1 factors
inline constexpr const robot_profile& pioneer_at = profiles[1];  // the Pioneer AT factors

// Looks a profile up by its SYNC2 subclass, case-insensitively. Pioneer 1
// answers to pion1m, pion1x, psos1m, psos1x and psos43m; the AT to pionat.
// Returns: the profile, or nullptr if the subclass is not a PSOS robot.
const robot_profile* find_profile(const char* subclass);

// Longest reading list a SIP of max_count bytes can carry.
inline constexpr std::size_t max_sip_readings = (max_data - 24) / 3;

// One sonar reading of a SIP.
struct sonar_sample {
  std::uint8_t disc = 0;  // disc number, < sonar_count
  std::uint16_t raw = 0;  // range in sonar units, as sent
  std::uint16_t range_mm = 0;  // raw x RangeConv, saturated at 65535
};

// A decoded server information packet (the robot's status, every ~100 ms).
struct sip {
  std::uint8_t type = 0;          // 0x31, 0x32 or 0x33
  std::uint16_t x_raw = 0;        // 15-bit position units, as sent
  std::uint16_t y_raw = 0;  // 15-bit position units, as sent
  std::int32_t x_mm = 0;          // x_raw x DistConv (0 .. 1660 mm on a P1; UNCONFIRMED: M1 says ~3 m roll-over, ARIA's 15 bits give 1.66 m)
  std::int32_t y_mm = 0;  // y_raw x DistConv
  std::int16_t th_raw = 0;        // heading units
  std::int32_t th_mrad = 0;       // th_raw x AngleConv, in milliradians
  std::int32_t left_mm_s = 0;     // wheel speeds x VelConv
  std::int32_t right_mm_s = 0;  // wheel speed x VelConv
  std::uint8_t battery_dv = 0;    // 0.1 V
  bool stall_left = false;        // stall/bump low byte bit 0
  bool stall_right = false;       // high byte bit 0
  std::uint16_t bumpers = 0;      // bits 1..7 of both bytes (P2 bumpers; 0 on a P1)
  std::int16_t control = 0;       // heading-servo setpoint, heading units
  std::uint16_t ptu = 0;          // PSOS: servo pulse width
  std::uint8_t say = 0;           // PSOS: sound cue
  std::uint8_t reading_count = 0;  // readings[] used
  sonar_sample readings[max_sip_readings]{};  // the new sonar readings
  std::uint16_t timer = 0;  // PSOS timer field
  std::uint8_t analog = 0;  // analog input port
  std::uint8_t digin = 0;  // digital input bits
  std::uint8_t digout = 0;  // digital output bits

  // type == sip_moving.
  [[nodiscard]] constexpr bool moving() const { return type == sip_moving; }
  // false when the SIP type says the motors have no power.
  [[nodiscard]] constexpr bool motors_powered() const { return type != sip_no_power; }
  // Body translational velocity from the wheel speeds (ARIA's rule), mm/s.
  [[nodiscard]] constexpr std::int32_t v_mm_s() const { return (left_mm_s + right_mm_s) / 2; }
};

// Counts of SIPs decode_sip() rejected, by cause.
struct sip_errors {
  std::uint32_t bad_type = 0;     // not 0x31..0x33
  std::uint32_t bad_length = 0;   // data length != 24 + 3 x sonar count
  std::uint32_t bad_disc = 0;     // a reading names a disc >= sonar_count
  // All rejected SIPs.
  [[nodiscard]] constexpr std::uint32_t total() const { return bad_type + bad_length + bad_disc; }
};

// Decodes `p` with `prof`'s factors into `out`. A PSOS SIP ends at Digout,
// so the data must be exactly 24 + 3 x count bytes.
// Returns: ok; invalid_argument if p is not a SIP type; truncated or
// mismatch (too short / not exactly the length the sonar count implies);
// out_of_range if a reading's disc number is >= prof.sonar_count.
// On error `out` is unspecified and `errors` (if given) counts the cause.
status decode_sip(const packet_view& p, const robot_profile& prof, sip& out, sip_errors* errors = nullptr);

// Encodes a SIP (the server side): the inverse of decode_sip on the raw
// fields (x_raw, y_raw, th_raw, wheel speeds in raw units via the *_mm_s
// fields divided by VelConv, readings' raw values). Used by the simulator.
struct sip_raw {
  std::uint8_t type = sip_stopped;  // SIP type byte
  // Position, 15-bit units.
  std::uint16_t x = 0, y = 0;       // 15 bits
  std::int16_t th = 0;  // heading units
  // Wheel speeds, VelConv units.
  std::int16_t left = 0, right = 0; // VelConv units
  std::uint8_t battery_dv = 0;  // 0.1 V
  std::uint16_t stall = 0;          // low byte: left stall + rear bumpers; high byte: right + front
  std::int16_t control = 0;  // heading-servo setpoint
  std::uint16_t ptu = 0;  // servo pulse width
  std::uint8_t say = 0;  // sound cue
  std::uint8_t reading_count = 0;  // readings[] used
  // Sonar readings: disc number and raw range.
  struct { std::uint8_t disc; std::uint16_t raw; } readings[max_sip_readings]{};
  std::uint16_t timer = 0;  // PSOS timer field
  // Analog input, digital inputs, digital outputs.
  std::uint8_t analog = 0, digin = 0, digout = 0;
};
// Returns: the frame; invalid_argument if reading_count > max_sip_readings.
result<frame> encode_sip(const sip_raw& s);

// raw x factor / one, rounded half away from zero (64-bit intermediate).
constexpr std::int32_t scale(std::int64_t raw, std::int64_t factor, std::int64_t one) {
  const std::int64_t p = raw * factor;
  return static_cast<std::int32_t>(p >= 0 ? (p + one / 2) / one : -((-p + one / 2) / one));
}

}  // namespace rprime::psos
