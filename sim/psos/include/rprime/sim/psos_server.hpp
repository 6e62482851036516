// The simulator as a Pioneer PSOS robot on any hal::byte_stream (a pty,
// a TCP connection, an in-memory pipe), per psos-protocol.md §6 and §8.
// With a P2OS-family profile (e.g. psos::p3dx, rprime-sim --model p3dx) it
// serves that model instead: SYNC2 subclass and factors of the profile, the
// P2OS SIP layout (Flags word, fields after Digout), every disc in every
// SIP, motors off until ENABLE 1, and CLOSE ending the connection as
// MobileSim does (hangup_requested()). The Pioneer 1 default:
//   wait state: echo SYNC0/SYNC1, answer SYNC2 with name / "Pioneer" /
//     "psos1m", restart at SYNC0 on an out-of-order SYNC; OPEN (with or
//     without an argument) opens;
//   open: a SIP every sip_period_ms of clock time with only new sonar
//     readings (readings_per_sip discs, in POLLING order); executes VEL,
//     RVEL, HEAD, DHEAD, SETO, SETV, SETRV, VEL2, POLLING; accepts and
//     ignores everything else (ENABLE, CONFIG, 62 BATTERYINFO/ENDSIM, ...);
//     CLOSE stops and returns to the wait state;
//   watchdog: watchdog_ms without any packet stops the motors; after such a
//     stop only a new motion command moves the robot again (so a
//     reconnecting client sees 0x32 and can close the old session);
//   limits: 400 mm/s and 100 deg/s (SETV/SETRV may lower them).
// Time: `clock` drives everything. Pass a scaled clock to run F times
// faster than real time (SIP period and watchdog scale with it). In
// lock-step mode the simulator advances one SIP period per client motion
// command instead (or after lockstep_idle_ms with none), as fast as the
// client answers. The contract: a cycle's command ends with RVEL, VEL2,
// HEAD or DHEAD; a VEL waits for the RVEL that follows it (psos::robot's
// motor sends the pair), so a link that delivers the pair in two reads (a UART,
// byte by byte) still gets one period per pair. Host-only; nothing in poll() allocates.
#pragma once

#include <array>
#include <cstdint>
#include <string>

#include "rprime/hal/byte_stream.hpp"
#include "rprime/hal/clock.hpp"
#include "rprime/psos/parser.hpp"
#include "rprime/psos/sip.hpp"
#include "rprime/sim/simulator.hpp"

namespace rprime::sim {

// Identity, timing and stepping settings of a psos_server.
struct psos_server_config {
  std::string name = "rprime-sim";      // SYNC2 robot name
  std::string robot_class = "Pioneer";  // SYNC2 class (ARIA checks it)
  std::string subclass = "psos1m";      // UNCONFIRMED: the strings a real PSOS sends (§2)
  // The model served: its factors, limits and SIP layout. A profile whose
  // layouts are P2OS only gets the P2OS behaviour above.
  const psos::robot_profile* profile = &psos::pioneer1;
  // The motor power is off (P2OS: the motor button or e-stop; ENABLE is
  // executed but the motors stay disabled, Flags bit 0 clear). PSOS has no
  // flag: motion commands are accepted and the robot does not move.
  bool motors_locked_off = false;
  hal::millis sip_period_ms = 100;      // clock time between SIPs
  hal::millis watchdog_ms = 2000;       // UNCONFIRMED: PSOS's value; P2OS's default is 2 s
  std::uint8_t readings_per_sip = 3;    // discs fired per cycle. UNCONFIRMED: the real firing rate (ARCOS: 1 disc / 40 ms)
  std::uint8_t battery_dv = 130;        // reported battery, 0.1 V
  bool lockstep = false;  // step the simulator per motion command instead of by the clock
  hal::millis lockstep_idle_ms = 100;   // lock-step: step anyway after this long with no motion command
  hal::millis max_substep_ms = 20;      // simulator integration step
};

// wait: handshake not done; open: serving SIPs.
enum class psos_server_state : std::uint8_t { wait, open };

// Running totals of a psos_server since construction.
struct psos_server_stats {
  std::uint32_t packets = 0;        // well-formed packets received
  std::uint32_t sips = 0;           // SIPs sent
  std::uint32_t syncs = 0;          // sync packets answered
  std::uint32_t sync_restarts = 0;  // out-of-order SYNCs
  std::uint32_t opens = 0;  // OPEN commands executed
  std::uint32_t closes = 0;  // CLOSE commands executed
  std::uint32_t motion_commands = 0;  // VEL/RVEL/VEL2/HEAD/DHEAD executed
  std::uint32_t ignored = 0;          // accepted and ignored commands
  std::uint32_t bad_args = 0;         // a command's argument was malformed (dropped)
  std::uint32_t watchdog_stops = 0;  // stops for want of a command
  std::uint32_t tx_dropped = 0;       // frames dropped: the stream would not take them
  std::uint32_t steps = 0;            // lock-step advances
  std::uint32_t idle_steps = 0;       // of those, after lockstep_idle_ms without a motion command
  std::uint32_t client_gone_stops = 0;  // sessions ended (robot stopped) because the client went away (TCP EOF)
  std::uint32_t hangups = 0;          // P2OS model: connections ended on CLOSE
  std::uint32_t enables = 0;          // ENABLE commands executed (P2OS model)
  // Command latency: from a SIP being queued to the client's command that
  // answers it (the RVEL/VEL2/HEAD/DHEAD ending its cycle), by the clock.
  std::uint32_t answered_sips = 0;    // SIPs answered by a command
  std::uint64_t latency_ms_sum = 0;   // sum of their latencies, ms
  std::uint32_t latency_ms_max = 0;   // the largest, ms
};

// The simulator as a Pioneer 1 PSOS robot on a byte stream: answers the
// handshake, executes motion commands, sends SIPs. Never blocks.
class psos_server {
 public:
  // `stream`, `sim` and `clock` must outlive the server.
  psos_server(hal::byte_stream& stream, simulator& sim, const hal::clock& clock, psos_server_config cfg = {});

  // Reads and executes what arrived, advances the simulator to the clock
  // (real-time mode) or by a lock-step, sends the SIP when due. Never blocks.
  void poll();

  // Back to the wait state with the motors stopped (e.g. a new TCP client).
  void reset_session();
  // The client went away (a TCP EOF): stop at once, back to the wait state,
  // counted in client_gone_stops. A PTY has no EOF: its watchdog stays.
  void client_gone();
  // true once after a CLOSE to a P2OS model (MobileSim ends the
  // connection): the caller closes the connection. Clears the request.
  bool take_hangup();
  // Clock time of the last well-formed packet (for an idle-session drop).
  [[nodiscard]] hal::millis last_packet_ms() const { return last_rx_ms_; }
  // false while a P2OS model's motors are off (until ENABLE 1).
  [[nodiscard]] bool motors_enabled() const { return motors_enabled_; }
  // true when serving the P2OS layout.
  [[nodiscard]] bool p2os() const { return p2os_; }

  // Where the session is.
  [[nodiscard]] psos_server_state state() const { return state_; }
  // true while stopped by the watchdog (until a new motion command).
  [[nodiscard]] bool watchdog_stopped() const { return watchdog_stopped_; }
  // The velocity last commanded by the client.
  [[nodiscard]] hal::velocity setpoint() const { return {v_, w_}; }
  // Totals since construction.
  [[nodiscard]] const psos_server_stats& stats() const { return stats_; }
  // Receive-side packet totals.
  [[nodiscard]] const psos::parser_stats& rx_stats() const { return parser_.stats(); }
  // The settings in use.
  [[nodiscard]] const psos_server_config& config() const { return cfg_; }

 private:
  void on_packet(const psos::packet_view& p, hal::millis now);
  void on_wait_packet(const psos::packet_view& p, hal::millis now);
  void on_open_packet(const psos::packet_view& p, hal::millis now);
  void open_session(hal::millis now);
  void stop_motion();
  void apply_command();
  void advance(hal::millis dt);
  void send_sip();
  void send(const psos::frame& f);
  void flush();
  void set_origin();
  double odo_heading_deg() const;

  hal::byte_stream& stream_;
  simulator& sim_;
  const hal::clock& clock_;
  psos_server_config cfg_;
  psos::parser parser_{};
  psos_server_state state_ = psos_server_state::wait;
  std::uint8_t expect_sync_ = 0;  // 0, 1, 2; 3 = synced, waiting for OPEN
  bool watchdog_stopped_ = false;
  bool motion_since_sip_ = false;
  bool first_sip_ = false;  // lock-step: the SIP right after OPEN
  bool sip_unanswered_ = false;  // a SIP went out and no command has answered it
  hal::millis sip_sent_ms_ = 0;  // when that SIP was queued
  std::int16_t v_ = 0;            // setpoints, mm/s and deg/s
  std::int16_t w_ = 0;
  std::int16_t max_v_ = 400;
  std::int16_t max_w_ = 100;
  bool heading_mode_ = false;
  bool p2os_ = false;
  bool motors_enabled_ = true;
  bool hangup_ = false;
  double heading_target_deg_ = 0.0;
  pose origin_{};
  hal::millis last_rx_ms_ = 0;
  hal::millis last_advance_ms_ = 0;
  hal::millis next_sip_ms_ = 0;
  hal::millis last_step_ms_ = 0;
  std::array<std::uint8_t, 32> order_{0, 1, 2, 3, 4, 5, 6};
  std::uint8_t order_len_ = 7;
  std::uint8_t order_pos_ = 0;
  std::array<std::uint8_t, 4096> tx_{};
  std::size_t tx_head_ = 0;
  std::size_t tx_len_ = 0;
  psos_server_stats stats_{};
};

}  // namespace rprime::sim
