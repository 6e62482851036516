// A fault-injecting hal::can_port for the controller's side: it wraps the
// real (or fake) port and, on the robot -> controller path, drops,
// duplicates, reorders and re-sizes (wrong DLC) the robot's sensor-set
// frames (sonar_a/b/c, bump) by seeded draws, inserts error frames, and can
// take the interface "down" for a while (poll and send return bus_error and
// frames meanwhile are lost, as on a downed SocketCAN interface).
//
// It is also an oracle: every motor_cmd the controller sends that would
// move the robot is checked against the sensor sets actually delivered
// (assembled here with can::sensor_assembler): a complete set within
// motion_silence_ms, else a breach is counted. Every time comes from the
// hal::clock. Host test code; not ISR-safe.
#pragma once

#include <cstdint>
#include <deque>

#include "rprime/can/messages.hpp"
#include "rprime/can/sensor_assembler.hpp"
#include "rprime/hal/can_port.hpp"
#include "rprime/hal/clock.hpp"
#include "rprime/sim/rng.hpp"

namespace rprime::faults {

// Per-frame fault probabilities [0, 1] for the robot's sensor-set frames.
struct can_fault_config {
  std::uint64_t seed = 1;         // of the fault draws
  double drop = 0.0;              // not delivered
  double duplicate = 0.0;         // delivered twice in a row
  double reorder = 0.0;           // held back and delivered after the next frame
  double wrong_dlc = 0.0;         // DLC changed (+1, or -1 at 8), payload past it zeroed
  double error_frame = 0.0;       // an error frame is delivered before it
  double bus_off_share = 0.25;    // of the error frames, the share with the bus-off class bit
  hal::millis motion_silence_ms = 200;  // oracle: a complete set at most this old for motion
};

// What the port did and saw.
struct can_fault_counts {
  std::uint32_t frames = 0;          // frames from the robot (while up)
  std::uint32_t sensor_frames = 0;   // of those, sensor-set frames
  std::uint32_t dropped = 0;         // sensor frames not delivered
  std::uint32_t duplicated = 0;      // sensor frames delivered twice
  std::uint32_t reordered = 0;       // sensor frames delivered after their successor
  std::uint32_t wrong_dlc = 0;       // sensor frames delivered with a wrong DLC
  std::uint32_t error_frames = 0;    // error frames inserted
  std::uint32_t bus_off_frames = 0;  // of those, with the bus-off bit
  std::uint32_t damaged_cycles = 0;  // sensor cycles that lost a frame (drop or wrong DLC)
  std::uint32_t downs = 0;           // interface-down periods started
  std::uint32_t down_frames = 0;     // frames lost while down (both ways)
  std::uint32_t sets_delivered = 0;  // complete sets the oracle assembled from what was delivered
  std::uint32_t motion_frames = 0;   // motor_cmds that move the robot
  std::uint32_t stop_frames = 0;     // stop frames and zero motor_cmds
  std::uint32_t motion_without_set = 0;  // motion with no complete set within motion_silence_ms
};

// The port. `inner` and `clock` must outlive it.
class can_fault_port final : public hal::can_port {
 public:
  can_fault_port(hal::can_port& inner, const hal::clock& clock, const can_fault_config& cfg = {});

  // The interface is down for `duration_ms` from now.
  void take_down(hal::millis duration_ms);
  // true while down.
  [[nodiscard]] bool down() const;
  // Changes the probabilities from now on (counts are kept).
  void set_config(const can_fault_config& cfg) { cfg_ = cfg; }
  // Counts so far.
  [[nodiscard]] const can_fault_counts& counts() const { return counts_; }

 private:
  core::status do_send(const hal::can_frame& f) override;
  core::result<std::size_t> do_poll(core::ring<hal::can_frame>& rx, hal::millis timeout_ms) override;
  void inject(const hal::can_frame& f);
  void deliver(const hal::can_frame& f);
  void damage(std::uint8_t cycle);
  bool draw(double p) { return p > 0.0 && rng_.uniform() < p; }

  hal::can_port& inner_;
  const hal::clock& clock_;
  can_fault_config cfg_;
  sim::rng rng_;
  core::fixed_ring<hal::can_frame, 64> in_{};
  std::deque<hal::can_frame> out_;  // ready for the controller
  bool holding_ = false;            // a reordered frame waits for its successor
  hal::can_frame held_{};
  can::sensor_assembler oracle_{};
  can::rx_counters oracle_rx_{};
  bool any_set_ = false;
  hal::millis last_set_ms_ = 0;
  bool damaged_any_ = false;
  std::uint8_t damaged_cycle_ = 0;
  bool down_ = false;
  hal::millis up_at_ = 0;
  can_fault_counts counts_{};
};

}  // namespace rprime::faults
