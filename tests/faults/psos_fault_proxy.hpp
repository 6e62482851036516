// A fault-injecting PSOS proxy between a controller and a robot (or the
// simulator's psos_server), over any two hal::byte_streams: in-process
// pipes with a manual clock for the deterministic tests, real PTYs in
// rprime-fault-proxy. pump() moves bytes both ways without blocking.
//
// Robot -> controller: the byte stream is cut into packets (a psos::parser;
// the robot's own malformed bytes are counted, not forwarded) and each
// packet may be, by a seeded draw: dropped (SIPs only), given a flipped bit
// in its type/data/checksum bytes, given a wrong checksum, or preceded by
// a junk burst. Controller -> robot bytes pass unchanged. A stall discards
// every byte both ways for its duration; close() makes the controller's
// side fail with link_down (a closed PTY) until reopen().
//
// The proxy counts what it injected (fault_counts) and is an oracle for the
// controller: every VEL/RVEL with a non-zero argument the controller sends
// is checked against what the proxy actually delivered, i.e. a SIP intact
// within motion_silence_ms, and each disc's latest delivered reading (since
// the last OPEN) no older than motion_disc_age_ms. Breaches are counted.
// Every time comes from the hal::clock given. Host test code; not ISR-safe.
#pragma once

#include <cstdint>
#include <vector>

#include "rprime/hal/byte_stream.hpp"
#include "rprime/hal/clock.hpp"
#include "rprime/psos/parser.hpp"
#include "rprime/sim/rng.hpp"

namespace rprime::faults {

// Per-packet fault probabilities, [0, 1], robot -> controller direction.
struct psos_fault_config {
  std::uint64_t seed = 1;        // of the fault draws
  double drop_sip = 0.0;         // a SIP is not forwarded
  double flip_bit = 0.0;         // one bit flipped in type, data or checksum
  double bad_checksum = 0.0;     // the checksum's low byte XORed with 1..255
  double junk_burst = 0.0;       // a burst of junk bytes goes out before the packet
  std::uint8_t junk_min = 1;     // burst length, bytes (junk_min <= junk_max)
  std::uint8_t junk_max = 24;    // longest burst
  // false: junk never contains 0xFA (so the client's junk_bytes counter must
  // equal the injected count); true: each burst starts with a fake FA FB
  // header and a random count byte (a fake packet the parser must reject).
  bool junk_headers = false;
  // Oracle limits for the controller's motion commands (see above).
  hal::millis motion_silence_ms = 200;
  hal::millis motion_disc_age_ms = 300;
};

// What the proxy did and saw.
struct fault_counts {
  std::uint32_t packets = 0;          // well-formed packets from the robot
  std::uint32_t sips = 0;             // of those, SIPs
  std::uint32_t robot_rejects = 0;    // malformed packets from the robot itself (not forwarded)
  std::uint32_t forwarded_intact = 0;  // packets delivered unchanged
  std::uint32_t sips_intact = 0;      // SIPs delivered unchanged
  std::uint32_t dropped_sips = 0;     // SIPs not forwarded
  std::uint32_t flipped = 0;          // packets with one bit flipped
  std::uint32_t bad_checksums = 0;    // packets with a wrong checksum
  std::uint32_t junk_bursts = 0;      // bursts sent
  std::uint32_t junk_bytes = 0;       // bytes in them
  std::uint32_t stalls = 0;           // stalls started
  std::uint32_t stall_bytes = 0;      // bytes discarded by stalls (both ways)
  std::uint32_t closes = 0;           // close() calls
  std::uint32_t closed_bytes = 0;     // bytes lost while closed (robot -> controller)
  // Controller -> robot, as parsed by the oracle:
  std::uint32_t motion_commands = 0;  // VEL/RVEL with a non-zero argument
  std::uint32_t stop_commands = 0;    // VEL 0 / RVEL 0
  std::uint32_t motion_without_sip = 0;  // motion with no intact SIP within motion_silence_ms
  std::uint32_t motion_with_stale_disc = 0;  // motion while a disc's reading was older than motion_disc_age_ms
  // Total faults injected into the robot -> controller stream.
  [[nodiscard]] std::uint32_t injected() const { return dropped_sips + flipped + bad_checksums + junk_bursts; }
  // Both oracle breaches.
  [[nodiscard]] std::uint32_t violations() const { return motion_without_sip + motion_with_stale_disc; }
};

// The proxy between a robot stream and a controller stream.
class psos_fault_proxy {
 public:
  // Between `robot` and `controller` (e.g. two PTYs); both and `clock` must
  // outlive it.
  psos_fault_proxy(hal::byte_stream& robot, hal::byte_stream& controller, const hal::clock& clock,
                   const psos_fault_config& cfg = {});
  // In-process: the controller reads and writes controller_end().
  psos_fault_proxy(hal::byte_stream& robot, const hal::clock& clock, const psos_fault_config& cfg = {});

  // Moves what both sides have, applying the faults. Never blocks.
  // Returns: ok; the first stream error (the other direction still ran).
  core::status pump();

  // Discards every byte both ways for `duration_ms` from now.
  void stall(hal::millis duration_ms);
  // true while a stall runs.
  [[nodiscard]] bool stalled() const;
  // The controller's side is gone until reopen(): in-process, its reads and
  // writes fail with link_down; between two streams, bytes both ways are
  // discarded (the PTY tool also closes the device). Robot bytes are lost.
  void close();
  // Ends close().
  void reopen() { closed_ = false; }
  // Ends close() on a new controller stream (between-streams constructor
  // only; e.g. a new PTY). `controller` must outlive the proxy.
  void reopen(hal::byte_stream& controller) {
    controller_ = &controller;
    closed_ = false;
  }
  // Changes the fault probabilities from now on (counts are kept).
  void set_config(const psos_fault_config& cfg) { cfg_ = cfg; }

  // Counts so far.
  [[nodiscard]] const fault_counts& counts() const { return counts_; }
  // In-process constructor only: the controller's byte stream (it reads
  // what the proxy delivers; what it writes goes on to the robot).
  hal::byte_stream& controller_end() { return end_; }

 private:
  class end final : public hal::byte_stream {
   public:
    explicit end(psos_fault_proxy& p) : p_(&p) {}
    std::vector<std::uint8_t> to_controller{};  // delivered, not yet read
    std::vector<std::uint8_t> from_controller{};  // written, not yet forwarded

   private:
    core::result<std::size_t> do_write(const std::uint8_t* data, std::size_t n) override;
    core::result<std::size_t> do_read(std::uint8_t* buf, std::size_t n) override;
    psos_fault_proxy* p_;
  };

  core::status robot_to_controller(hal::millis now);
  core::status controller_to_robot(hal::millis now);
  void forward_packet(const psos::packet_view& p, hal::millis now);
  void deliver(const std::uint8_t* data, std::size_t n);
  void take_from_controller(const std::uint8_t* data, std::size_t n, hal::millis now);
  static core::status drain(hal::byte_stream& s, std::vector<std::uint8_t>& q);
  void note_delivered_sip(const psos::packet_view& p, hal::millis now);
  void watch_command(const psos::packet_view& p, hal::millis now);
  bool draw(double p) { return p > 0.0 && rng_.uniform() < p; }

  hal::byte_stream& robot_;
  hal::byte_stream* controller_;  // nullptr: in-process (end_)
  const hal::clock& clock_;
  psos_fault_config cfg_;
  sim::rng rng_;
  psos::parser from_robot_{};
  psos::parser from_controller_{};
  fault_counts counts_{};
  end end_{*this};
  std::vector<std::uint8_t> to_controller_;  // bytes the controller's stream did not take yet
  std::vector<std::uint8_t> to_robot_;       // bytes the robot's stream did not take yet
  hal::millis stall_until_ = 0;
  bool stalling_ = false;
  bool closed_ = false;
  bool any_sip_ = false;
  hal::millis last_sip_ms_ = 0;
  static constexpr std::uint8_t discs = 16;
  hal::millis disc_ms_[discs]{};
  std::uint16_t disc_seen_ = 0;  // bit d: disc d delivered since the last OPEN
};

}  // namespace rprime::faults
