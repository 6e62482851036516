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

// Which SIP layouts a robot model sends (bit set).
//   psos: PSOS (Pioneer 1, AT): the data ends at Digout, exactly 24 + 3n
//     bytes; bytes 15-16 are the PTU pulse width (no motors flag).
//   p2os: P2OS/AROS/ARCOS and the simulators MobileSim/AMRISim: the same
//     first 19 bytes and readings, bytes 15-16 are the Flags word (bit 0:
//     motors enabled), and more fields may follow Digout (ignored here).
inline constexpr std::uint8_t layout_psos = 1;  // PSOS layout accepted
inline constexpr std::uint8_t layout_p2os = 2;  // P2OS-family layout accepted

// The encoder's seven channels (left, five front, right) as sonar disc
// sets: bit d of signal_discs[k] means disc d feeds channel k. A channel
// reads the nearest of its discs (psos::robot's sonar); channel 0 is the left
// signal, 1..5 the front, 6 the right of the paper's three-signal encoder.
inline constexpr std::size_t signal_channels = 7;

// One robot model: conversion factors as scaled integers (ARIA params/*.p,
// cited per model in docs/PSOS.md), limits, sonar ring and SIP layouts.
// Every *_e6 value is the factor x 10^6. Lives in flash on the firmware.
struct robot_profile {
  const char* subclass;          // SYNC2 subclass ARIA selects it by, e.g. "psos1m"
  std::int32_t dist_conv_e6;     // mm per position unit x 1e6 (P1: 0.05066)
  std::int32_t angle_conv_e9;    // rad per heading unit x 1e9 (2 pi / heading_units)
  std::int32_t vel_conv_e6;      // mm/s per wheel-speed unit x 1e6 (P1: 2.5332)
  std::int32_t range_conv_e6;    // mm per sonar unit x 1e6 (P1: 0.1734)
  std::int32_t diff_conv_e6;     // ARIA DiffConv x 1e6: rad/s per (R - L) / 2 mm/s (P1: 1/300). UNCONFIRMED: not a measured wheelbase
  std::int16_t vel2_divisor;     // mm/s per VEL2 unit (P1: 4, P2/P3: 20)
  std::int16_t max_vel_mm_s;     // commands are clamped to this (P1 TransVelMax; P2/P3 MaxVelocity)
  std::int16_t max_rot_deg_s;    // commands are clamped to this (P1 RotVelMax; P2/P3 MaxRVelocity)
  std::uint8_t sonar_count;      // discs 0 .. sonar_count-1 may appear in a SIP
  std::uint16_t heading_units;   // heading units per turn (PSOS 1024, P2OS 4096)
  std::uint8_t layouts;          // layout_psos | layout_p2os: what its SIPs may be
  std::uint16_t signal_discs[signal_channels];  // the encoder's channels as disc sets
};

// The selectable profiles, Pioneer 1 first. Factors: ARIA params pion1m.p
// (= pion1x/psos1m/psos1x/psos43m), pionat.p, p2dx.p, p2at.p, p3dx.p,
// p3at.p, amigo.p. The Pioneer 1 and AT accept the P2OS layout too:
// MobileSim and AMRISim serve their pion1x/pionat models in it.
// The rings: P1/AT discs 0 (left, 90 deg), 1-5 (30..-30 deg), 6 (right);
// P2/P3 (8 front + 8 rear) discs 0 (90), 1-6 (50, 30, 10, -10, -30, -50),
// 7 (-90), rear 8-15 unused; AmigoBot 0 (90), 1-4 (41, 15, -15, -41),
// 5 (-90), rear 6-7 unused.
inline constexpr robot_profile profiles[] = {
    {"psos1m", 50660, 6135900, 2533200, 173400, 3333, 4, 400, 100, 7, 1024, layout_psos | layout_p2os,
     {1u << 0, 1u << 1, 1u << 2, 1u << 3, 1u << 4, 1u << 5, 1u << 6}},
    {"pionat", 70000, 6135900, 2533200, 173400, 3333, 4, 500, 100, 7, 1024, layout_psos | layout_p2os,
     {1u << 0, 1u << 1, 1u << 2, 1u << 3, 1u << 4, 1u << 5, 1u << 6}},
    {"p2dx", 840000, 1533981, 1000000, 268000, 5600, 20, 2200, 500, 16, 4096, layout_p2os,
     {1u << 0, 1u << 1, 1u << 2, (1u << 3) | (1u << 4), 1u << 5, 1u << 6, 1u << 7}},
    {"p2at", 1320000, 1533981, 1000000, 268000, 3400, 20, 1200, 300, 16, 4096, layout_p2os,
     {1u << 0, 1u << 1, 1u << 2, (1u << 3) | (1u << 4), 1u << 5, 1u << 6, 1u << 7}},
    {"p3dx", 485000, 1533981, 1000000, 1000000, 5600, 20, 2200, 500, 16, 4096, layout_p2os,
     {1u << 0, 1u << 1, 1u << 2, (1u << 3) | (1u << 4), 1u << 5, 1u << 6, 1u << 7}},
    {"p3at", 465000, 1533981, 1000000, 1000000, 3400, 20, 1200, 300, 16, 4096, layout_p2os,
     {1u << 0, 1u << 1, 1u << 2, (1u << 3) | (1u << 4), 1u << 5, 1u << 6, 1u << 7}},
    {"amigo", 508300, 1533981, 615400, 1000000, 11000, 20, 1000, 300, 8, 4096, layout_p2os,
     {1u << 0, 1u << 1, 1u << 2, (1u << 2) | (1u << 3), 1u << 3, 1u << 4, 1u << 5}},
};
inline constexpr std::size_t profile_count = sizeof profiles / sizeof profiles[0];  // entries of profiles[]
inline constexpr const robot_profile& pioneer1 = profiles[0];  // the Pioneer 1 factors
inline constexpr const robot_profile& pioneer_at = profiles[1];  // the Pioneer AT factors
inline constexpr const robot_profile& p3dx = profiles[4];  // the Pioneer 3-DX factors (8 or 16 sonars)

// Every SYNC2 subclass find_profile() knows, space-separated, for messages.
inline constexpr const char* known_subclasses = "pion1m pion1x psos1m psos1x psos43m pionat p2dx p2at p3dx p3at amigo";

// Looks a profile up by its SYNC2 subclass (or a profile's own name),
// case-insensitively. Pioneer 1 answers to pion1m, pion1x, psos1m, psos1x
// and psos43m; the others to their own names (known_subclasses).
// Returns: the profile, or nullptr for a subclass no profile covers.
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
  std::uint16_t ptu = 0;          // PSOS: servo pulse width; P2OS: the Flags word (bit 0 motors enabled)
  std::uint8_t say = 0;           // PSOS: sound cue; P2OS: compass
  std::uint8_t layout = layout_psos;  // the layout it came in: layout_psos (ends at Digout) or layout_p2os
  std::uint8_t trailer = 0;       // bytes after Digout (P2OS fields, not decoded)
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
  // false when the robot reports its motors disabled: a P2OS-layout SIP
  // with Flags bit 0 clear (motor button, e-stop, or no ENABLE yet), or a
  // 0x31 (no motor power) SIP. A PSOS-layout SIP has no motors flag: true.
  [[nodiscard]] constexpr bool motors_enabled() const {
    return motors_powered() && (layout != layout_p2os || (ptu & 1u) != 0);
  }
  // Body translational velocity from the wheel speeds (ARIA's rule), mm/s.
  [[nodiscard]] constexpr std::int32_t v_mm_s() const { return (left_mm_s + right_mm_s) / 2; }
};

// Counts of SIPs decode_sip() rejected, by cause, and the last one's
// details (for a message that says what was wrong).
struct sip_errors {
  std::uint32_t bad_type = 0;     // not 0x31..0x33
  std::uint32_t bad_length = 0;   // data shorter than 24 + 3 x sonar count, or longer where the layout ends at Digout
  std::uint32_t bad_disc = 0;     // a reading names a disc >= sonar_count
  std::uint8_t last_length = 0;   // data bytes of the last bad_length SIP
  std::uint8_t last_expected = 0; // what its sonar count implies (24 + 3n), for that profile
  std::uint8_t last_disc = 0;     // the disc number of the last bad_disc SIP
  // All rejected SIPs.
  [[nodiscard]] constexpr std::uint32_t total() const { return bad_type + bad_length + bad_disc; }
};

// Decodes `p` with `prof`'s factors into `out`. The first 24 + 3n bytes
// (n = the sonar count byte) are the same in both layouts. Exactly that
// long: the PSOS layout (if prof.layouts has it; else P2OS without extra
// fields). Longer: the P2OS layout (if prof.layouts has it), the rest
// ignored. Framing and checksum were already checked by the parser.
// Returns: ok; invalid_argument if p is not a SIP type; truncated (shorter
// than 24 + 3n) or mismatch (longer, for a PSOS-only profile);
// out_of_range if a reading's disc number is >= prof.sonar_count.
// On error `out` is left unchanged (every check comes before the first
// write) and `errors` (if given) counts the cause and keeps its details.
core::status decode_sip(const packet_view& p, const robot_profile& prof, sip& out, sip_errors* errors = nullptr);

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
  std::uint8_t trailer_len = 0;  // P2OS fields after Digout: trailer[0 .. trailer_len)
  std::uint8_t trailer[16]{};  // as sent (e.g. battery x10, charge state, rotational velocity, fault flags)
};
// Returns: the frame; invalid_argument if reading_count > max_sip_readings,
// trailer_len > 16, or the data would not fit one packet.
core::result<frame> encode_sip(const sip_raw& s);

// raw x factor / one, rounded half away from zero (64-bit intermediate).
constexpr std::int32_t scale(std::int64_t raw, std::int64_t factor, std::int64_t one) {
  const std::int64_t p = raw * factor;
  return static_cast<std::int32_t>(p >= 0 ? (p + one / 2) / one : -((-p + one / 2) / one));
}

}  // namespace rprime::psos
