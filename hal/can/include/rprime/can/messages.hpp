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

// Most discs one sonar frame carries.
inline constexpr std::uint8_t discs_per_sonar_frame = 3;
inline constexpr std::uint8_t sonar_frame_count = 3;  // sonar_a, sonar_b, sonar_c

// The stop message.
struct stop_msg {
  stop_reason reason = stop_reason::commanded;  // why
};

// The motor command for the next period.
struct motor_cmd_msg {
  motor_mode mode = motor_mode::velocity;  // velocity or action
  std::uint8_t action = no_action;  // 0..3 (rprime::core::action) in action mode, else no_action
  std::int16_t v_mm_s = 0;          // + forward
  std::int16_t omega_cdeg_s = 0;    // 0.01 deg/s, + counter-clockwise
  std::uint8_t cycle = 0;           // the sensor cycle this answers
};

// One of sonar_a/b/c: discs first_disc .. first_disc + count - 1.
struct sonar_msg {
  std::uint8_t part = 0;  // 0 = sonar_a, 1 = sonar_b, 2 = sonar_c
  std::uint8_t cycle = 0;  // sensor cycle counter
  std::uint8_t valid_bits = 0;  // bit i: disc first_disc() + i has an echo
  std::uint16_t range_mm[discs_per_sonar_frame]{};  // ranges, mm, first count() used
  // The first disc this frame carries.
  [[nodiscard]] constexpr std::uint8_t first_disc() const {
    return static_cast<std::uint8_t>(part * discs_per_sonar_frame);
  }
  // Discs this frame carries.
  [[nodiscard]] constexpr std::uint8_t count() const { return part < 2 ? 3 : 1; }
};

// Contact and stall flags of one sensor cycle.
struct bump_msg {
  std::uint8_t cycle = 0;  // sensor cycle counter
  bool bump_left = false;  // left bumper pressed
  bool bump_right = false;  // right bumper pressed
  bool stall_left = false;  // left wheel stalled
  bool stall_right = false;  // right wheel stalled
};

// robot_status and controller_status share one layout.
struct status_msg {
  std::uint8_t seq = 0;  // heartbeat counter (wraps)
  std::uint8_t state = 0;        // robot_state or controller_state
  std::uint16_t rx_errors = 0;   // wraps
  std::uint16_t bus_errors = 0;  // wraps
  std::uint16_t events = 0;      // robot: watchdog_stops; controller: link_losses (wraps)
};

// Which message a decoded frame is.
enum class kind : std::uint8_t { stop, motor_cmd, sonar, bump, robot_status, controller_status };

// A decoded frame: `k` says which member is meaningful.
struct message {
  kind k = kind::stop;  // which member below is meaningful
  stop_msg stop{};  // k == kind::stop
  motor_cmd_msg motor{};  // k == kind::motor_cmd
  sonar_msg sonar{};  // k == kind::sonar
  bump_msg bump{};  // k == kind::bump
  status_msg status{};  // k == robot_status or controller_status
};

// Encoders. Returns: the frame; invalid_argument if a field is outside its
// signal's range (e.g. an action > 3 in action mode, a sonar part > 2).
[[nodiscard]] core::result<hal::can_frame> encode(const stop_msg& m);
// Encodes a motor_cmd frame.
[[nodiscard]] core::result<hal::can_frame> encode(const motor_cmd_msg& m);
// Encodes a sonar_a/b/c frame (by m.part).
[[nodiscard]] core::result<hal::can_frame> encode(const sonar_msg& m);
// Encodes a bump frame.
[[nodiscard]] core::result<hal::can_frame> encode(const bump_msg& m);
// Encodes a robot_status frame.
[[nodiscard]] core::result<hal::can_frame> encode_robot_status(const status_msg& m);
// Encodes a controller_status frame.
[[nodiscard]] core::result<hal::can_frame> encode_controller_status(const status_msg& m);

// Convenience: a velocity-mode command (omega converted from deg/s) and an
// action-mode one.
[[nodiscard]] motor_cmd_msg velocity_command(std::int16_t v_mm_s, std::int16_t omega_deg_s, std::uint8_t cycle);
// An action-mode command for `a`.
[[nodiscard]] motor_cmd_msg action_command(core::action a, std::uint8_t cycle);

// Decodes any frame of the set.
// Returns: the message; bus_error for an error frame; not_found for an
// extended id or an id not in the set; truncated for a DLC other than the
// message's; out_of_range when a signal is outside its range (e.g. mode 7,
// action 9 in action mode) or reserved bits are set.
[[nodiscard]] core::result<message> decode(const hal::can_frame& f);

// Raw signal access (Intel order). get_raw sign-extends signed signals.
// pre: the signal lies within f.data (start_bit + length <= 64).
[[nodiscard]] std::int32_t get_raw(const hal::can_frame& f, const signal_def& s);
// Writes the low s.length bits of raw into s's bits of f.
void set_raw(hal::can_frame& f, const signal_def& s, std::int32_t raw);

// What a receiver dropped, by reason. Counters saturate at 2^32 - 1.
struct rx_counters {
  std::uint32_t frames = 0;        // every frame handed to count()/the receiver
  std::uint32_t unknown_id = 0;    // not in the set, extended, or not meant for this node
  std::uint32_t wrong_dlc = 0;  // DLC not the message's
  std::uint32_t bad_value = 0;  // a signal out of range or reserved bits set
  std::uint32_t error_frames = 0;  // CAN error frames (bus errors)
  std::uint32_t bus_off = 0;       // error frames with the bus-off class bit
  std::uint32_t stale = 0;         // sensor frames of an old or repeated cycle
  std::uint32_t incomplete = 0;    // sensor sets abandoned with a frame missing

  // Frames dropped for being malformed or not ours (not stale/incomplete).
  [[nodiscard]] std::uint32_t rejected() const { return unknown_id + wrong_dlc + bad_value; }
  // Records a decode failure `s` (one of decode()'s errors).
  void count_error(core::status s, const hal::can_frame& f);
};

// Linux SocketCAN error-class bits (linux/can/error.h), as they appear in
// can_frame::id of an error frame. Restated here so the portable code needs
// no OS header; socketcan_port_linux.cpp static_asserts they agree.
namespace error_class {
inline constexpr std::uint32_t tx_timeout = 0x001;  // CAN_ERR_TX_TIMEOUT
inline constexpr std::uint32_t lost_arbitration = 0x002;  // CAN_ERR_LOSTARB
inline constexpr std::uint32_t controller = 0x004;  // CAN_ERR_CRTL
inline constexpr std::uint32_t protocol = 0x008;  // CAN_ERR_PROT
inline constexpr std::uint32_t transceiver = 0x010;  // CAN_ERR_TRX
inline constexpr std::uint32_t no_ack = 0x020;  // CAN_ERR_ACK
inline constexpr std::uint32_t bus_off = 0x040;  // CAN_ERR_BUSOFF
inline constexpr std::uint32_t bus_error = 0x080;  // CAN_ERR_BUSERROR
inline constexpr std::uint32_t restarted = 0x100;  // CAN_ERR_RESTARTED
}  // namespace error_class

}  // namespace rprime::can
