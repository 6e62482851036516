// The rprime CAN message set: the ONE source of truth. hal/can/rprime.dbc is
// generated from these tables (rprime-can-dbc), the codec in messages.hpp
// packs and unpacks through them, and tests/can/dbc_test.cpp fails when the
// checked-in DBC differs from what the tables generate.
//
// Classic CAN, 11-bit ids, little-endian (Intel) signals. Lower id wins
// arbitration, so: stop < motor < sensors < status.
//
//   id     name               sender      dlc  when
//   0x010  stop               controller  1    on event (link lost, shutdown)
//   0x100  motor_cmd          controller  7    every control step
//   0x200  sonar_a            robot       8    every cycle: discs 0..2
//   0x201  sonar_b            robot       8    every cycle: discs 3..5
//   0x202  sonar_c            robot       4    every cycle: disc 6
//   0x210  bump               robot       2    every cycle
//   0x300  robot_status       robot       8    every cycle
//   0x301  controller_status  controller  8    every 100 ms
//
// One robot cycle is sonar_a, sonar_b, sonar_c and bump, all carrying the
// same 8-bit cycle counter; the receiver uses a set only when all four are
// there (sensor_assembler).
#pragma once

#include <cstddef>
#include <cstdint>

namespace rprime::can {

// The two nodes on the bus.
enum class node : std::uint8_t { controller, robot };
// Name of a node ("controller", "robot"). Never nullptr.
constexpr const char* to_string(node n) { return n == node::controller ? "controller" : "robot"; }

// One named value of an enumerated signal (DBC VAL_).
struct value_name {
  std::int32_t raw;  // the raw value
  const char* name;  // its name
};

// One signal, Intel byte order. physical = raw * factor_num / factor_den.
struct signal_def {
  const char* name = nullptr;  // signal name, as in the DBC
  std::uint8_t start_bit = 0;  // bit position of the LSB (byte * 8 + bit), 0..63
  std::uint8_t length = 0;     // bits, 1..16
  bool is_signed = false;      // two's complement
  std::int32_t factor_num = 1;  // scale numerator
  std::int32_t factor_den = 1;  // > 0
  std::int32_t raw_min = 0;     // the range a decoder accepts (inclusive)
  std::int32_t raw_max = 0;  // largest raw value accepted
  const char* unit = "";  // physical unit, "" if none
  const char* comment = "";  // what it means
  const value_name* values = nullptr;  // enumerated names, or nullptr
  std::uint8_t value_count = 0;  // entries in values
  // Index (in its message) of the 1-bit signal that says whether this one
  // carries a value, or -1. While that bit is 0 the signal's bits are
  // ignored: its range is checked only when the bit is 1.
  std::int8_t gate = -1;
};

// The sonar's physical range (the Pioneer 1's, sim/robots/pioneer1.toml):
// an echo outside it is impossible, so a frame claiming one is a bad value.
inline constexpr std::uint16_t sonar_min_mm = 200;
inline constexpr std::uint16_t sonar_max_mm = 5000;  // the farthest echo, mm

// One message of the set: id, layout, sender, period.
struct message_def {
  std::uint16_t id;  // 11-bit
  const char* name;  // message name, as in the DBC
  std::uint8_t dlc;  // exact payload length; any other DLC is rejected
  node sender;  // the node that sends it
  std::uint16_t period_ms;  // 0: on event
  const char* comment;  // what it is for
  const signal_def* signals;  // its signals, signal_count of them
  std::uint8_t signal_count;  // entries in signals
};

namespace id {
inline constexpr std::uint16_t stop = 0x010;  // controller -> robot: stop now
inline constexpr std::uint16_t motor_cmd = 0x100;  // controller -> robot: velocity or action
inline constexpr std::uint16_t sonar_a = 0x200;  // robot: discs 0..2
inline constexpr std::uint16_t sonar_b = 0x201;  // robot: discs 3..5
inline constexpr std::uint16_t sonar_c = 0x202;  // robot: disc 6
inline constexpr std::uint16_t bump = 0x210;  // robot: contact and stall flags
inline constexpr std::uint16_t robot_status = 0x300;  // robot heartbeat
inline constexpr std::uint16_t controller_status = 0x301;  // controller heartbeat
}  // namespace id

// Enumerations carried on the bus. Values are wire format: never renumber.
enum class stop_reason : std::uint8_t { commanded = 0, link_lost = 1, shutdown = 2 };
// motor_cmd.mode: a body velocity, or an action in the robot's profile.
enum class motor_mode : std::uint8_t { velocity = 0, action = 1 };
// robot_status.state
enum class robot_state : std::uint8_t { idle = 0, driving = 1, watchdog_stop = 2, stopped = 3 };
// controller_status.state
enum class controller_state : std::uint8_t { link_down = 0, link_up = 1 };

// The action value in a velocity-mode motor_cmd.
inline constexpr std::uint8_t no_action = 0xFF;

namespace detail {
inline constexpr value_name stop_reasons[] = {{0, "commanded"}, {1, "link_lost"}, {2, "shutdown"}};
inline constexpr value_name motor_modes[] = {{0, "velocity"}, {1, "action"}};
inline constexpr value_name actions[] = {
    {0, "forward"}, {1, "spin_right"}, {2, "spin_left"}, {3, "backward"}, {255, "none"}};
inline constexpr value_name robot_states[] = {
    {0, "idle"}, {1, "driving"}, {2, "watchdog_stop"}, {3, "stopped"}};
inline constexpr value_name controller_states[] = {{0, "link_down"}, {1, "link_up"}};

constexpr signal_def u8(const char* name, std::uint8_t start, const char* comment,
                        std::int32_t max = 255) {
  return {name, start, 8, false, 1, 1, 0, max, "", comment};
}
constexpr signal_def u16(const char* name, std::uint8_t start, const char* unit, const char* comment) {
  return {name, start, 16, false, 1, 1, 0, 65535, unit, comment};
}
// A disc's range, valid only while its valid bit (signal index `gate`) is 1.
constexpr signal_def sonar_range(const char* name, std::uint8_t start, const char* comment, std::int8_t gate) {
  return {name, start, 16, false, 1, 1, sonar_min_mm, sonar_max_mm, "mm", comment, nullptr, 0, gate};
}
constexpr signal_def bit(const char* name, std::uint8_t start, const char* comment) {
  return {name, start, 1, false, 1, 1, 0, 1, "", comment};
}
template <std::size_t N>
constexpr signal_def enumerated(const char* name, std::uint8_t start, std::int32_t max,
                                const char* comment, const value_name (&v)[N]) {
  return {name, start, 8, false, 1, 1, 0, max, "", comment, v, static_cast<std::uint8_t>(N)};
}

template <std::size_t N>
constexpr message_def msg(std::uint16_t can_id, const char* name, std::uint8_t dlc, node sender,
                          std::uint16_t period_ms, const char* comment, const signal_def (&s)[N]) {
  return {can_id, name, dlc, sender, period_ms, comment, s, static_cast<std::uint8_t>(N)};
}

inline constexpr signal_def stop_signals[] = {
    enumerated("reason", 0, 2, "why the controller stops the robot", stop_reasons),
};
inline constexpr signal_def motor_signals[] = {
    enumerated("mode", 0, 1, "velocity: drive v/omega; action: drive the robot's own profile for action",
               motor_modes),
    enumerated("action", 8, 255, "0..3 in action mode; 255 (none) in velocity mode", actions),
    {"v", 16, 16, true, 1, 1, -32768, 32767, "mm/s", "translational velocity, + forward; the robot clamps"},
    {"omega", 32, 16, true, 1, 100, -32768, 32767, "deg/s",
     "rotational velocity in 0.01 deg/s, + counter-clockwise; the robot clamps"},
    u8("cycle", 48, "cycle counter of the sensor set this command answers"),
};
// The cycle counter that makes sonar_a, sonar_b, sonar_c and bump one sensor
// set: the same signal, first in each of the four.
inline constexpr signal_def sensor_cycle = u8("cycle", 0, "robot cycle counter, shared by sonar_a/b/c and bump");
inline constexpr signal_def sonar_a_signals[] = {
    sensor_cycle,
    bit("valid0", 8, "disc 0 has an echo"),
    bit("valid1", 9, "disc 1 has an echo"),
    bit("valid2", 10, "disc 2 has an echo"),
    sonar_range("range0", 16, "disc 0 (left, +90 deg); read only while valid0 is 1", 1),
    sonar_range("range1", 32, "disc 1 (+30 deg); read only while valid1 is 1", 2),
    sonar_range("range2", 48, "disc 2 (+15 deg); read only while valid2 is 1", 3),
};
inline constexpr signal_def sonar_b_signals[] = {
    sensor_cycle,
    bit("valid3", 8, "disc 3 has an echo"),
    bit("valid4", 9, "disc 4 has an echo"),
    bit("valid5", 10, "disc 5 has an echo"),
    sonar_range("range3", 16, "disc 3 (0 deg); read only while valid3 is 1", 1),
    sonar_range("range4", 32, "disc 4 (-15 deg); read only while valid4 is 1", 2),
    sonar_range("range5", 48, "disc 5 (-30 deg); read only while valid5 is 1", 3),
};
inline constexpr signal_def sonar_c_signals[] = {
    sensor_cycle,
    bit("valid6", 8, "disc 6 has an echo"),
    sonar_range("range6", 16, "disc 6 (right, -90 deg); read only while valid6 is 1", 1),
};
inline constexpr signal_def bump_signals[] = {
    sensor_cycle,
    bit("bump_left", 8, "contact on the left"),
    bit("bump_right", 9, "contact on the right"),
    bit("stall_left", 10, "left wheel stalled"),
    bit("stall_right", 11, "right wheel stalled"),
};
inline constexpr signal_def robot_status_signals[] = {
    u8("seq", 0, "increments with every status frame"),
    enumerated("state", 8, 3, "what the robot is doing", robot_states),
    u16("rx_errors", 16, "frames", "frames dropped: wrong DLC, unknown id, bad value (wraps)"),
    u16("bus_errors", 32, "frames", "CAN error frames seen (wraps)"),
    u16("watchdog_stops", 48, "", "times the 500 ms motor watchdog stopped the robot (wraps)"),
};
inline constexpr signal_def controller_status_signals[] = {
    u8("seq", 0, "increments with every status frame"),
    enumerated("state", 8, 1, "sensor link as the controller sees it", controller_states),
    u16("rx_errors", 16, "frames", "frames dropped: wrong DLC, unknown id, bad value, stale (wraps)"),
    u16("bus_errors", 32, "frames", "CAN error frames seen (wraps)"),
    u16("link_losses", 48, "", "times no sensor set arrived for the link timeout (wraps)"),
};
}  // namespace detail

// The whole message set, in id order.
inline constexpr message_def messages[] = {
    detail::msg(id::stop, "stop", 1, node::controller, 0,
                "stop now; wins arbitration over everything", detail::stop_signals),
    detail::msg(id::motor_cmd, "motor_cmd", 7, node::controller, 100,
                "body velocity or action for the next period", detail::motor_signals),
    detail::msg(id::sonar_a, "sonar_a", 8, node::robot, 100, "sonar discs 0..2", detail::sonar_a_signals),
    detail::msg(id::sonar_b, "sonar_b", 8, node::robot, 100, "sonar discs 3..5", detail::sonar_b_signals),
    detail::msg(id::sonar_c, "sonar_c", 4, node::robot, 100, "sonar disc 6", detail::sonar_c_signals),
    detail::msg(id::bump, "bump", 2, node::robot, 100, "contact and stall flags", detail::bump_signals),
    detail::msg(id::robot_status, "robot_status", 8, node::robot, 100,
                "robot heartbeat and error counters", detail::robot_status_signals),
    detail::msg(id::controller_status, "controller_status", 8, node::controller, 100,
                "controller heartbeat and error counters", detail::controller_status_signals),
};
// Entries in messages.
inline constexpr std::size_t message_count = sizeof(messages) / sizeof(messages[0]);

// The index in `messages` of `can_id`, or -1 for an id not in the set.
constexpr int message_index(std::uint32_t can_id) {
  for (std::size_t i = 0; i < message_count; ++i) {
    if (messages[i].id == can_id) return static_cast<int>(i);
  }
  return -1;
}

// The definition of `can_id`, or nullptr for an id not in the set.
constexpr const message_def* find_message(std::uint32_t can_id) {
  const int i = message_index(can_id);
  return i < 0 ? nullptr : &messages[i];
}

// The index of signal `name` in `m`, or -1.
constexpr int find_signal(const message_def& m, const char* name) {
  for (int i = 0; i < m.signal_count; ++i) {
    const char* a = m.signals[i].name;
    const char* b = name;
    while (*a != '\0' && *a == *b) {
      ++a;
      ++b;
    }
    if (*a == *b) return i;
  }
  return -1;
}

namespace detail {
// The table is well formed: ids 11-bit, unique and ascending (so priority
// order is the table order), DLC <= 8, every signal inside its DLC, no two
// signals overlap, lengths 1..16, ranges representable.
constexpr bool well_formed() {
  for (std::size_t i = 0; i < message_count; ++i) {
    const message_def& m = messages[i];
    if (m.id > 0x7FF || m.dlc > 8 || m.signal_count == 0) return false;
    if (i > 0 && messages[i - 1].id >= m.id) return false;
    std::uint64_t used = 0;
    for (std::size_t s = 0; s < m.signal_count; ++s) {
      const signal_def& g = m.signals[s];
      if (g.length < 1 || g.length > 16 || g.start_bit + g.length > m.dlc * 8) return false;
      if (g.factor_den <= 0 || g.factor_num == 0 || g.raw_min > g.raw_max) return false;
      const std::int32_t lo = g.is_signed ? -(std::int32_t{1} << (g.length - 1)) : 0;
      const std::int32_t hi =
          g.is_signed ? (std::int32_t{1} << (g.length - 1)) - 1 : (std::int32_t{1} << g.length) - 1;
      if (g.raw_min < lo || g.raw_max > hi) return false;
      if (g.gate >= 0 && (g.gate >= m.signal_count || m.signals[g.gate].length != 1)) return false;
      const std::uint64_t mask = ((std::uint64_t{1} << g.length) - 1) << g.start_bit;
      if ((used & mask) != 0) return false;
      used |= mask;
    }
  }
  return true;
}
static_assert(well_formed(), "the CAN message table is inconsistent");
// (Indices, not pointers: GCC's UBSan cannot constant-fold pointer tests.)
static_assert(message_index(id::stop) == 0 && message_index(id::motor_cmd) == 1 && messages[1].id < id::sonar_a,
              "stop and motor frames must win arbitration over telemetry");
}  // namespace detail

}  // namespace rprime::can
