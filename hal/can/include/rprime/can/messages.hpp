// Typed encoders and decoders for the rprime CAN message set
// (message_set.hpp). Every field is packed and unpacked through the table,
// so the codec cannot disagree with the DBC generated from it.
// Freestanding: no heap, no OS headers; every function is reentrant.
#pragma once

#include <cstddef>
#include <cstdint>

#include "rprime/can/message_set.hpp"
#include "rprime/core/action.hpp"
#include "rprime/core/status.hpp"
#include "rprime/hal/can_port.hpp"

namespace rprime::can {

inline constexpr std::uint8_t discs_per_sonar_frame = 3;
inline constexpr std::uint8_t sonar_frame_count = 3;  // sonar_a, sonar_b, sonar_c

struct stop_msg {
  stop_reason reason = stop_reason::commanded;
};

struct motor_cmd_msg {
  motor_mode mode = motor_mode::velocity;
  std::uint8_t action = no_action;  // 0..3 (rprime::action) in action mode, else no_action
  std::int16_t v_mm_s = 0;          // + forward
  std::int16_t omega_cdeg_s = 0;    // 0.01 deg/s, + counter-clockwise
  std::uint8_t cycle = 0;           // the sensor cycle this answers
};

// One of sonar_a/b/c: discs first_disc .. first_disc + count - 1.
struct sonar_msg {
  std::uint8_t part = 0;  // 0 = sonar_a, 1 = sonar_b, 2 = sonar_c
  std::uint8_t cycle = 0;
  std::uint8_t valid_bits = 0;  // bit i: disc first_disc() + i has an echo
  std::uint16_t range_mm[discs_per_sonar_frame]{};
  [[nodiscard]] constexpr std::uint8_t first_disc() const {
    return static_cast<std::uint8_t>(part * discs_per_sonar_frame);
  }
  [[nodiscard]] constexpr std::uint8_t count() const { return part < 2 ? 3 : 1; }
};

struct bump_msg {
  std::uint8_t cycle = 0;
  bool bump_left = false;
  bool bump_right = false;
  bool stall_left = false;
  bool stall_right = false;
};

// robot_status and controller_status share one layout.
struct status_msg {
  std::uint8_t seq = 0;
  std::uint8_t state = 0;        // robot_state or controller_state
  std::uint16_t rx_errors = 0;   // wraps
  std::uint16_t bus_errors = 0;  // wraps
  std::uint16_t events = 0;      // robot: watchdog_stops; controller: link_losses (wraps)
};

enum class kind : std::uint8_t { stop, motor_cmd, sonar, bump, robot_status, controller_status };

// A decoded frame: `k` says which member is meaningful.
struct message {
  kind k = kind::stop;
  stop_msg stop{};
  motor_cmd_msg motor{};
  sonar_msg sonar{};
  bump_msg bump{};
  status_msg status{};
};

// Encoders. Returns: the frame; invalid_argument if a field is outside its
// signal's range (e.g. an action > 3 in action mode, a sonar part > 2).
[[nodiscard]] result<hal::can_frame> encode(const stop_msg& m);
[[nodiscard]] result<hal::can_frame> encode(const motor_cmd_msg& m);
[[nodiscard]] result<hal::can_frame> encode(const sonar_msg& m);
[[nodiscard]] result<hal::can_frame> encode(const bump_msg& m);
[[nodiscard]] result<hal::can_frame> encode_robot_status(const status_msg& m);
[[nodiscard]] result<hal::can_frame> encode_controller_status(const status_msg& m);

// Convenience: a velocity-mode command (omega converted from deg/s) and an
// action-mode one.
[[nodiscard]] motor_cmd_msg velocity_command(std::int16_t v_mm_s, std::int16_t omega_deg_s, std::uint8_t cycle);
[[nodiscard]] motor_cmd_msg action_command(action a, std::uint8_t cycle);

// Decodes any frame of the set.
// Returns: the message; bus_error for an error frame; not_found for an
// extended id or an id not in the set; truncated for a DLC other than the
// message's; out_of_range when a signal is outside its range (e.g. mode 7,
// action 9 in action mode) or reserved bits are set.
[[nodiscard]] result<message> decode(const hal::can_frame& f);

// Raw signal access (Intel order). get_raw sign-extends signed signals.
// pre: the signal lies within f.data (start_bit + length <= 64).
[[nodiscard]] std::int32_t get_raw(const hal::can_frame& f, const signal_def& s);
void set_raw(hal::can_frame& f, const signal_def& s, std::int32_t raw);

// What a receiver dropped, by reason. Counters saturate at 2^32 - 1.
struct rx_counters {
  std::uint32_t frames = 0;        // every frame handed to count()/the receiver
  std::uint32_t unknown_id = 0;    // not in the set, extended, or not meant for this node
  std::uint32_t wrong_dlc = 0;
  std::uint32_t bad_value = 0;
  std::uint32_t error_frames = 0;  // CAN error frames (bus errors)
  std::uint32_t bus_off = 0;       // error frames with the bus-off class bit
  std::uint32_t stale = 0;         // sensor frames of an old or repeated cycle
  std::uint32_t incomplete = 0;    // sensor sets abandoned with a frame missing

  // Frames dropped for being malformed or not ours (not stale/incomplete).
  [[nodiscard]] std::uint32_t rejected() const { return unknown_id + wrong_dlc + bad_value; }
  // Records a decode failure `s` (one of decode()'s errors).
  void count_error(status s, const hal::can_frame& f);
};

// Linux SocketCAN error-class bits (linux/can/error.h), as they appear in
// can_frame::id of an error frame. Restated here so the portable code needs
// no OS header; socketcan_port_linux.cpp static_asserts they agree.
namespace error_class {
inline constexpr std::uint32_t tx_timeout = 0x001;
inline constexpr std::uint32_t lost_arbitration = 0x002;
inline constexpr std::uint32_t controller = 0x004;
inline constexpr std::uint32_t protocol = 0x008;
inline constexpr std::uint32_t transceiver = 0x010;
inline constexpr std::uint32_t no_ack = 0x020;
inline constexpr std::uint32_t bus_off = 0x040;
inline constexpr std::uint32_t bus_error = 0x080;
inline constexpr std::uint32_t restarted = 0x100;
}  // namespace error_class

}  // namespace rprime::can
