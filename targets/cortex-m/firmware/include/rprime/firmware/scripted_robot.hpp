// A scripted Pioneer 1 on the far end of a hal::byte_stream: the UART
// stand-in the firmware talks to under QEMU (and in host tests). It speaks
// the PSOS server side (psos-protocol.md §6): echoes SYNC0/SYNC1, answers
// SYNC2 with "rprime-script / Pioneer / psos1m", sends a SIP every 100 ms
// of the injected clock after OPEN, executes VEL, RVEL and CLOSE and
// counts PULSEs. Its world is a 3000 x 2000 mm box: integer kinematics,
// sonar rays to the walls for discs at +90 +30 +15 0 -15 -30 -90 degrees,
// four new readings per SIP, a stall (both stall bits) while driving into a
// wall. Its packet parser is its own (not psos::parser, the code under
// test) and small, for the firmware's RAM budget: command packets up to 64
// bytes. No heap, no floating point.
#pragma once

#include <cstddef>
#include <cstdint>

#include "rprime/hal/byte_stream.hpp"
#include "rprime/hal/clock.hpp"
#include "rprime/psos/packet.hpp"

namespace rprime::firmware {

// What the scripted robot has done.
struct robot_script_stats {
  std::uint32_t sips = 0;            // SIPs sent
  std::uint32_t commands = 0;        // well-formed client packets
  std::uint32_t vel_commands = 0;    // VEL received
  std::uint32_t rvel_commands = 0;   // RVEL received
  std::uint32_t pulses = 0;          // PULSE while open
  std::uint32_t stall_sips = 0;      // SIPs with the stall bits set
  std::uint32_t rx_overflows = 0;    // SIP bytes dropped: the client did not read them
  std::uint32_t unknown_commands = 0;  // well-formed commands it does not implement
};

// What the robot's parser saw of the client's bytes.
struct robot_rx_stats {
  std::uint32_t packets = 0;       // well-formed packets
  std::uint32_t bad_checksum = 0;  // dropped: checksum mismatch
  std::uint32_t bad_count = 0;     // count byte < 3 or > 64 (longer than this robot takes)
  std::uint32_t junk_bytes = 0;    // bytes skipped while hunting for FA FB
  // Malformed packets dropped.
  [[nodiscard]] constexpr std::uint32_t rejected() const { return bad_checksum + bad_count; }
};

// A PSOS Pioneer 1 in a 3 x 2 m box, as the other end of a byte stream:
// handshake, SIPs every 100 ms with sonar readings, VEL/RVEL, stalls at
// walls. Freestanding; for the QEMU firmware image and tests.
class scripted_robot final : public hal::byte_stream {
 public:
  // Timed by `clock`, which must outlive it.
  explicit scripted_robot(const hal::clock& clock) : clock_(clock) {}

  // true once the client's OPEN arrived (until CLOSE).
  [[nodiscard]] bool open() const { return state_ == state::open; }
  // The last commanded velocities (0 before any command).
  [[nodiscard]] std::int16_t commanded_v() const { return cmd_v_; }
  [[nodiscard]] std::int16_t commanded_omega() const { return cmd_w_; }  // deg/s
  // What it has done.
  [[nodiscard]] const robot_script_stats& stats() const { return stats_; }
  // What its parser saw.
  [[nodiscard]] const robot_rx_stats& rx_stats() const { return rx_; }
  // Pose in mm / degrees [0, 360).
  [[nodiscard]] std::int32_t x_mm() const { return x_um_ / 1000; }
  [[nodiscard]] std::int32_t y_mm() const { return y_um_ / 1000; }  // mm
  [[nodiscard]] std::int32_t heading_deg() const { return heading_mdeg_ / 1000; }  // degrees

 private:
  enum class state : std::uint8_t { wait0, wait1, wait2, synced, open };
  enum class rx_state : std::uint8_t { hunt0, hunt1, count, body };
  static constexpr std::size_t max_packet = 64;  // count byte limit

  core::result<std::size_t> do_write(const std::uint8_t* data, std::size_t n) override;
  core::result<std::size_t> do_read(std::uint8_t* buf, std::size_t n) override;

  void feed(std::uint8_t b);
  void on_packet(const psos::packet_view& p);
  void reply(std::uint8_t type, const std::uint8_t* data, std::size_t n);
  void send(const psos::frame& f);  // queues f for the client (counted as an overflow when full)
  void advance_to(hal::millis now);
  void step_world(hal::millis dt_ms);
  void send_sip();
  [[nodiscard]] std::int32_t ray_mm(std::int32_t angle_deg) const;

  const hal::clock& clock_;
  rx_state rx_state_ = rx_state::hunt0;
  std::uint8_t rx_buf_[max_packet]{};  // type, data, checksum hi, lo
  std::size_t rx_count_ = 0;
  std::size_t rx_got_ = 0;
  robot_rx_stats rx_{};
  state state_ = state::wait0;
  std::uint8_t out_[128]{};
  std::size_t out_head_ = 0;
  std::size_t out_len_ = 0;
  hal::millis last_ms_ = 0;
  hal::millis next_sip_ms_ = 0;
  bool clock_started_ = false;
  std::int16_t cmd_v_ = 0;
  std::int16_t cmd_w_ = 0;
  std::int32_t x_um_ = 1500 * 1000;  // µm, so that slow speeds still move
  std::int32_t y_um_ = 1000 * 1000;
  std::int32_t heading_mdeg_ = 0;    // millidegrees
  bool stalled_ = false;
  std::uint8_t next_disc_ = 0;
  robot_script_stats stats_{};
};

}  // namespace rprime::firmware
