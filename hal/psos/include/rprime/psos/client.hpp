// The PSOS client connection: sync handshake, OPEN, keep-alive, SIP intake,
// link-loss detection, reconnect and CLOSE (psos-protocol.md §2). Poll-driven
// and non-blocking over a hal::byte_stream; every timeout runs on a
// hal::clock. No heap, no threads. Not ISR-safe: call from one context.
#pragma once

#include <cstddef>
#include <cstdint>

#include "rprime/core/status.hpp"
#include "rprime/hal/byte_stream.hpp"
#include "rprime/hal/clock.hpp"
#include "rprime/psos/commands.hpp"
#include "rprime/psos/packet.hpp"
#include "rprime/psos/parser.hpp"
#include "rprime/psos/sip.hpp"

namespace rprime::psos {

// Connection timing and decoding settings of a client.
struct client_config {
  // Factors to decode SIPs with, whatever the robot's SYNC2 subclass says
  // (a user's forced profile). nullptr: pick by the SYNC2 subclass
  // (find_profile); an unknown subclass is refused (link_state::refused),
  // never decoded with a guessed scale.
  const robot_profile* profile = nullptr;
  // Send ENABLE 1 where the protocol has it: after OPEN to a P2OS-only
  // model, and whenever a P2OS-layout SIP reports the motors disabled (at
  // most every enable_retry_ms). PSOS has no ENABLE and gets none.
  bool enable_motors = true;
  // Shortest time between two ENABLEs for motors that stay disabled.
  hal::millis enable_retry_ms = 1000;
  // Odometry stall: this many SIPs in a row with a non-zero motion command
  // in force, both wheel speeds 0 and x, y, heading unchanged count as a
  // stall (odometry_stalled()). PSOS has no motors flag; this is what shows
  // a robot that is driven but does not move. 0 turns it off.
  std::uint8_t stall_sips = 5;
  // Wait for each SYNC reply. ARIA waits up to 1000 ms, CARMEN 200 ms.
  hal::millis sync_timeout_ms = 500;
  // Resends of one SYNC after a timeout before restarting at SYNC0.
  std::uint8_t sync_retries = 2;
  // After CLOSE to a still-open robot: quiet time before SYNC0 again.
  hal::millis close_settle_ms = 300;
  // After OPEN: wait this long for the first SIP, else sync again.
  hal::millis open_timeout_ms = 1000;
  // Send PULSE when nothing else was sent for this long (ARIA: 500 ms).
  hal::millis pulse_idle_ms = 500;
  // Link lost when no valid SIP arrived for this long.
  hal::millis link_timeout_ms = 1000;
};

// Where the connection state machine is.
enum class link_state : std::uint8_t {
  idle,           // not started, or closed by close()
  syncing,        // SYNC0/1/2 in progress
  closing_stale,  // a still-open robot answered the sync: CLOSE sent, settling
  opening,        // OPEN sent, waiting for the first SIP
  connected,      // SIPs flowing
  refused,        // SYNC2 named a subclass no profile covers (and none was forced): stopped
};
// Name of a state, for logs. Never returns nullptr.
const char* to_string(link_state s);

// Running totals of a client since construction.
struct client_stats {
  std::uint32_t sync_attempts = 0;    // times SYNC0 was (re)started
  std::uint32_t sync_timeouts = 0;    // a SYNC reply did not come in time
  std::uint32_t sync_out_of_order = 0;  // a reply of the wrong type
  std::uint32_t still_open = 0;       // a SIP answered the sync: CLOSE sent
  std::uint32_t open_timeouts = 0;    // no SIP after OPEN
  std::uint32_t connects = 0;  // times the link came up
  std::uint32_t link_losses = 0;      // no SIP for link_timeout_ms, or stream down while connected
  std::uint32_t sips = 0;             // valid SIPs decoded
  std::uint32_t other_packets = 0;    // well-formed non-SIP packets while connected
  std::uint32_t stream_errors = 0;    // the stream went from working to failing
  std::uint32_t tx_overflows = 0;     // a frame did not fit the transmit buffer
  std::uint32_t pulses = 0;           // keep-alive PULSEs sent
  std::uint32_t motion_commands = 0;  // VEL/RVEL frames queued (including stops)
  std::uint32_t enables = 0;          // ENABLE 1 frames queued
  std::uint32_t reopens = 0;          // the stream was reopened (the robot ended the session)
  std::uint32_t odometry_stalls = 0;  // times odometry_stalled() became true
  sip_errors sip_rejects{};           // SIPs dropped by decode_sip
};

// What one poll() observed.
struct poll_events {
  bool sip = false;        // at least one new valid SIP (latest_sip() updated)
  bool connected = false;  // the link came up
  bool link_lost = false;  // the link went down (the stop was sent)
};

// The PSOS client: SYNC0/1/2 + OPEN handshake, keep-alive PULSEs, SIP
// decoding, motion commands, link-loss detection (one stop on loss). Drive
// it with poll(); not ISR-safe.
class client {
 public:
  // Transmit buffer bytes: the largest frame (max_wire) and a stop pair
  // behind it. A cycle queues one VEL + RVEL pair (18 bytes), which a
  // working link drains within the cycle.
  static constexpr std::size_t tx_capacity = 256;
  static constexpr std::size_t max_discs = 16;  // most sonar discs tracked
  static constexpr std::size_t name_capacity = 32;  // including the NUL

  // On `stream`, timed by `clock` (both must outlive it). Idle until start().
  client(hal::byte_stream& stream, const hal::clock& clock, const client_config& cfg = {});

  // Starts connecting (from idle). No-op in any other state.
  void start();

  // Reads what the stream has (bounded work), runs the timers and writes
  // what is queued. Never blocks. Call at least every ~20 ms.
  poll_events poll();

  // Commands a body velocity: VEL mm_s then RVEL deg_s, unclamped.
  // Returns: ok (queued); link_down when not connected (nothing queued);
  // would_block if the transmit buffer is full.
  core::status send_velocity(std::int16_t v_mm_s, std::int16_t omega_deg_s);

  // Best-effort VEL 0 + RVEL 0. Queued when connected. After a link loss
  // the stop has already been sent once, so nothing more is sent.
  // Returns: ok if queued; link_down otherwise.
  core::status send_stop();

  // Queues any frame (e.g. SAY, POLLING, SETO) when connected.
  // Returns: ok; link_down when not connected; would_block if it does not fit.
  core::status send(const frame& f);

  // Stops the motors and sends CLOSE (when the robot was open or opening),
  // then goes idle. Queued frames are dropped, except the rest of one the
  // stream has partly written (so the stop reaches the robot's parser
  // whole). Keep calling flush() until tx_pending() is 0 to get the bytes
  // out. Returns: ok.
  core::status close();

  // Writes queued bytes. Returns: ok; the stream's error otherwise.
  core::status flush();
  // Bytes queued but not yet written.
  [[nodiscard]] std::size_t tx_pending() const { return tx_len_ - tx_head_; }

  // The connection state.
  [[nodiscard]] link_state state() const { return state_; }
  // state() == link_state::connected.
  [[nodiscard]] bool connected() const { return state_ == link_state::connected; }
  // true after a link loss until the next connect.
  [[nodiscard]] bool lost() const { return lost_; }
  // true when the last link loss was the stream failing (a hang-up, the
  // peer closing), false when it was link_timeout_ms without a SIP.
  [[nodiscard]] bool lost_by_stream() const { return lost_by_stream_; }
  // false while connected to a robot whose latest SIP reports its motors
  // disabled (sip::motors_enabled(): P2OS Flags bit 0, or a 0x31 SIP);
  // true otherwise (also before the first SIP and over PSOS, which has no
  // such flag).
  [[nodiscard]] bool motors_enabled() const {
    return !connected() || stats_.sips == 0 || sip_.motors_enabled();
  }
  // true while the robot has been commanded to move for stall_sips SIPs
  // and its odometry has not moved (client_config::stall_sips).
  [[nodiscard]] bool odometry_stalled() const { return cfg_.stall_sips > 0 && still_sips_ >= cfg_.stall_sips; }

  // The latest valid SIP; meaningful once sip_seq() > 0.
  [[nodiscard]] const sip& latest_sip() const { return sip_; }
  // Valid SIPs decoded so far (increments with each new SIP).
  [[nodiscard]] std::uint32_t sip_seq() const { return stats_.sips; }
  // When the latest valid SIP arrived, by the clock.
  [[nodiscard]] hal::millis last_sip_ms() const { return last_sip_ms_; }

  // Latest range of disc `d` and when it arrived (by the clock).
  // Returns: false if d has had no reading since the last connect.
  bool disc(std::uint8_t d, std::uint16_t& range_mm, hal::millis& stamp_ms) const;

  // Robot identity from the SYNC2 reply (NUL-terminated, maybe empty).
  [[nodiscard]] const char* robot_name() const { return name_; }
  // Robot class from SYNC2 (NUL-terminated, maybe empty).
  [[nodiscard]] const char* robot_class() const { return class_; }
  // Robot subclass from SYNC2 (NUL-terminated, maybe empty).
  [[nodiscard]] const char* robot_subclass() const { return subclass_; }
  // The conversion factors in use (Pioneer 1 until SYNC2 picked one).
  [[nodiscard]] const robot_profile& profile() const { return *profile_; }

  // Connection totals.
  [[nodiscard]] const client_stats& stats() const { return stats_; }
  // Receive-side packet totals (malformed packets are counted here).
  [[nodiscard]] const parser_stats& rx_stats() const { return parser_.stats(); }
  // The clock the client times with.
  [[nodiscard]] const hal::clock& clock() const { return clock_; }

 private:
  void begin_sync(hal::millis now);
  void send_sync(hal::millis now);
  void on_packet(const packet_view& p, hal::millis now, poll_events& ev);
  void on_sip(const packet_view& p, hal::millis now, poll_events& ev);
  void read_identity(const packet_view& p);
  void lose_link(poll_events& ev, bool by_stream);
  void run_timers(hal::millis now, poll_events& ev);
  bool queue(const frame& f);
  void sent(std::size_t n);
  void queue_only_stop();
  void reopen_stream();
  void request_enable(hal::millis now);

  hal::byte_stream& stream_;
  const hal::clock& clock_;
  client_config cfg_;
  const robot_profile* profile_;
  parser parser_{};
  link_state state_ = link_state::idle;
  bool lost_ = false;
  bool lost_by_stream_ = false;
  bool loss_stop_sent_ = false;
  bool stream_up_ = true;
  std::uint8_t sync_step_ = 0;
  std::uint8_t sync_tries_ = 0;
  hal::millis deadline_ = 0;
  hal::millis last_tx_ms_ = 0;
  hal::millis last_sip_ms_ = 0;
  hal::millis last_enable_ms_ = 0;
  bool enable_sent_ = false;  // an ENABLE went out this session
  bool commanded_motion_ = false;  // the last VEL/RVEL pair was not 0, 0
  std::uint8_t still_sips_ = 0;    // SIPs in a row driven but not moving
  sip sip_{};
  std::uint16_t disc_mm_[max_discs]{};
  hal::millis disc_ms_[max_discs]{};
  std::uint16_t disc_valid_ = 0;
  char name_[name_capacity]{};
  char class_[name_capacity]{};
  char subclass_[name_capacity]{};
  static_assert(tx_capacity >= max_wire + 18, "the transmit buffer holds the largest frame and a stop pair");
  std::uint8_t tx_[tx_capacity]{};
  std::size_t tx_head_ = 0;
  std::size_t tx_len_ = 0;
  std::size_t tx_frame_left_ = 0;  // bytes of the frame at tx_head_ not yet written (0: tx_head_ starts a frame)
  client_stats stats_{};
};

}  // namespace rprime::psos
