// The embedded-Linux controller session: control::robot_loop (one step of
// the paper's 65-state R' controller per sensor cycle, the loop the
// Cortex-M firmware runs too) over either robot:
//   PSOS  a psos::robot on a hal::byte_stream (a serial device, a pty or
//         TCP): one step per SIP;
//   CAN   a can::robot on a hal::can_port (SocketCAN): one step per
//         complete sensor set.
// A link loss ends the episode (no update spans the outage).
// Non-blocking: run_once() does one pass; the caller paces idle passes.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "rprime/can/robot.hpp"
#include "rprime/control/loop.hpp"
#include "rprime/control/robot_loop.hpp"
#include "rprime/core/controller.hpp"
#include "rprime/core/table_encoder.hpp"
#include "rprime/hal/byte_stream.hpp"
#include "rprime/hal/can_port.hpp"
#include "rprime/hal/clock.hpp"
#include "rprime/posix/result.hpp"
#include "rprime/psos/backend.hpp"

namespace rprime::linux_target {

// rprime-linux's controller: the paper's 65-state R', with the per-mm
// table encoder (20 KB; same states, φ and policy images as the computing
// encoder the Cortex-M firmware keeps).
using controller_type = core::table_paper_controller;

// learn: ε-greedy R' steps; eval: greedy, no learning.
enum class run_mode : std::uint8_t { learn, eval };

// What a session has done.
struct session_stats {
  std::uint32_t steps = 0;          // controller steps (one per sensor cycle)
  std::uint32_t step_failures = 0;  // cycles whose tick failed (link down, unread or stale discs, drive error)
  std::uint32_t cycles = 0;         // sensor cycles seen (SIPs / sensor sets)
};

// One rprime-linux run: a PSOS or CAN link, the control loop, the
// controller. Not thread-safe.
class session {
 public:
  // PSOS over `stream`.
  session(hal::byte_stream& stream, const hal::clock& clock, run_mode mode);
  // CAN over `port`.
  session(hal::can_port& port, const hal::clock& clock, run_mode mode);
  session(const session&) = delete;
  session& operator=(const session&) = delete;
  ~session();

  // One pass: polls the link; on a new sensor cycle runs one step.
  // Returns: true if a step ran.
  bool run_once();
  // Stops the motors and, for PSOS, closes the connection (flushing what
  // it can). Returns: the motor's status.
  core::status shutdown();

  // The controller (its table).
  [[nodiscard]] controller_type& controller() { return *ctrl_; }
  // What the session has done.
  [[nodiscard]] session_stats stats() const;
  // The control loop (its counters).
  [[nodiscard]] const control::loop<controller_type>& loop() const { return loop_->control_loop(); }
  // true while the robot link is up.
  [[nodiscard]] bool link_up() const;
  // PSOS: the robot's SYNC2 subclass (when no profile covers it, so the
  // session stopped: psos::link_state::refused), else nullptr.
  [[nodiscard]] const char* refused_subclass() const;
  // "psos" or "can" link counters in one line, for logs.
  [[nodiscard]] std::string link_summary() const;

 private:
  run_mode mode_;
  std::unique_ptr<controller_type> ctrl_;  // ~1.2 KB: heap on Linux is fine
  std::unique_ptr<psos::robot> psos_;
  std::unique_ptr<can::robot> can_;
  std::unique_ptr<control::robot_loop<controller_type>> loop_;
};

// Policy files: the core policy image (core/policy_image.hpp), written
// crash-safe (posix::write_file_atomic: temporary file, fsync, rename,
// directory fsync).
// A policy file that could not be saved or loaded: why, and the status
// that tells the cases apart.
struct policy_error {
  std::string message;                         ///< names the file; errno's text for an OS failure
  core::status code = core::status::io_error;  ///< io_error, not_found, invalid_argument, truncated, corrupt, mismatch
};
// Fails with io_error (errno in the message), or the image's own status
// when it cannot be built.
posix::result<void, policy_error> save_policy(const std::string& path, const controller_type& c,
                                              std::uint32_t generation);
// Loads a policy file into c (c untouched on failure): not_found,
// invalid_argument (not a regular file), corrupt (too large), io_error, or
// the core's truncated/corrupt/mismatch.
posix::result<void, policy_error> load_policy(const std::string& path, controller_type& c);

}  // namespace rprime::linux_target
