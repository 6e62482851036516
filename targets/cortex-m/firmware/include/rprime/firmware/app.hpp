// The firmware's main loop, independent of the board: a PSOS link over a
// hal::byte_stream (the Pioneer's serial port), a learner (the paper's
// 65-state R', or the recommended 195-state roaming Q') driven by
// control::robot_loop over a psos::robot, one controller step per SIP, and
// the learned table persisted in two NOR-flash slots (store::policy_store).
//
// boot(): loads the best valid slot (a table trained on the host and
// written by `tools/export-table`, or the last save); else starts from a
// zero table. Then starts the PSOS handshake.
// run_once(): one robot_loop pass: polls the link; for each new SIP runs
// one learning step and commands its action; a link loss (the client has
// sent its stop) halts the loop: the episode ends, so no update spans the
// outage. Every save_every_steps steps it saves the table (the motors are
// stopped and the stop flushed out before the erase, which stalls the CPU).
// No heap; everything lives in the app object (place it in static storage).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "rprime/control/loop.hpp"
#include "rprime/control/robot_loop.hpp"
#include "rprime/core/controller.hpp"
#include "rprime/core/turn_encoder.hpp"
#include "rprime/hal/byte_stream.hpp"
#include "rprime/hal/clock.hpp"
#include "rprime/psos/backend.hpp"
#include "rprime/psos/commands.hpp"
#include "rprime/store/nor_flash.hpp"
#include "rprime/store/policy_store.hpp"

namespace rprime::firmware {

// The learners a firmware image can run, chosen when the image is built
// (the rprime_firmware and rprime_firmware_roaming images). Each names its
// controller and the configuration it starts from; a slot image of another
// learner's table is refused at boot (mismatch: encoder and state count).
//
// The paper's 65-state R', keeping its counters (steps, updates,
// explorations, ρ updates, bumps) but no per-step record
// (telemetry::counters: nothing here reads last(), so loop().last().step
// stays default). It learns bit for bit as core::paper_controller does.
struct paper_learner {
  using controller_type = core::controller<core::three_signal_encoder, core::telemetry::counters>;  // its controller
  static constexpr const char* name = "paper R' (65 states)";  // for the console
  // The configuration it starts from: the paper's.
  static constexpr core::agent_config config() { return {}; }
};
// The recommended learner (`rprime train`'s default): Q' over the three
// signals and the turn in progress (195 states), every step shielded,
// configured as core::roaming_config().
struct roaming_learner {
  using controller_type = core::roaming_controller;  // its controller
  static constexpr const char* name = "roaming Q' (195 states, shielded)";  // for the console
  // The configuration it starts from: core::roaming_config().
  static constexpr core::agent_config config() { return core::roaming_config(); }
};

// The paper image's controller (the default learner of firmware::app).
using controller_type = paper_learner::controller_type;
// The paper image's two-slot flash store.
using store_type = store::policy_store<controller_type::encoder_type>;
// The unit flash slots are sized in (a NOR program page), bytes.
inline constexpr std::size_t slot_page_bytes = store::slot_page_bytes;
// Bytes of one flash slot of the paper image (store::slot_bytes_for: 1280).
inline constexpr std::size_t slot_bytes = store::slot_bytes<controller_type::encoder_type>;

// Save cadence, flash slots and flush timing of the app.
struct app_config {
  std::uint32_t save_every_steps = 600;  // ~1 minute of SIPs; 0: never
  std::size_t slot_a_sector = 0;         // flash sectors of the two slots
  std::size_t slot_b_sector = 1;  // (distinct from slot_a_sector)
  hal::millis flush_timeout_ms = 50;     // draining the stop before an erase
};

// What the app has done since boot.
struct app_stats {
  core::status boot_status = core::status::not_found;  // ok: the table came from flash
  std::uint32_t boot_generation = 0;  // generation of the slot booted from
  std::uint32_t steps = 0;             // controller steps (one per SIP)
  std::uint32_t step_failures = 0;     // ticks the loop could not complete
  std::uint32_t saves = 0;  // completed and verified saves
  std::uint32_t failed_saves = 0;  // saves that failed (the previous table is kept)
  std::uint32_t last_generation = 0;   // of the newest image in flash
  std::uint32_t stops_before_erase = 0;  // motor stops sent before an erase
  std::uint32_t unflushed_stops = 0;   // stop not fully written when the erase began
};

template <class Learner>
// The firmware main loop (see above) running Learner (paper_learner or
// roaming_learner). Not ISR-safe: call run_once() from main.
class basic_app {
 public:
  using learner_type = Learner;  // what it runs
  using controller_type = typename Learner::controller_type;  // its controller
  using encoder_type = typename controller_type::encoder_type;  // its state encoder
  using store_type = store::policy_store<encoder_type>;  // its two-slot flash store
  // Bytes of one flash slot for this learner (store::slot_bytes_for).
  static constexpr std::size_t slot_bytes = store::slot_bytes<encoder_type>;

  // Over the robot's serial link, the clock and the table flash (all must
  // outlive it). The controller starts from Learner::config().
  basic_app(hal::byte_stream& link, const hal::clock& clock, store::nor_flash& flash, const app_config& cfg = {});
  basic_app(const basic_app&) = delete;
  basic_app& operator=(const basic_app&) = delete;
  ~basic_app() = default;

  // Returns: ok; invalid_argument if the flash cannot hold the two slots.
  core::status boot();
  // One pass of the main loop (non-blocking except during a save).
  // Returns: true if a controller step ran.
  bool run_once();
  // Stops the motors, flushes, saves. Returns: the new generation or the error.
  core::result<std::uint32_t> save_now();
  // The end of a run (both images' shutdown): save_now() (the motors are
  // stopped first), then CLOSE, flushed for up to `flush_ms` by the clock.
  // Returns: save_now()'s result.
  core::result<std::uint32_t> shut_down(hal::millis flush_ms = 200);

  // What the app has done since boot.
  [[nodiscard]] const app_stats& stats() const { return stats_; }
  // The controller (its table).
  [[nodiscard]] controller_type& controller() { return ctrl_; }
  // The PSOS link and its HAL faces.
  [[nodiscard]] psos::robot& robot() { return robot_; }
  // The control loop (its counters).
  [[nodiscard]] const control::loop<controller_type>& loop() const { return loop_.control_loop(); }
  // The flash store (its slots and totals).
  [[nodiscard]] const store_type& store() const { return store_; }

 private:
  static void before_erase(void* self);

  app_config cfg_;
  controller_type ctrl_{};
  psos::robot robot_;
  control::robot_loop<controller_type> loop_;
  store_type store_;
  app_stats stats_{};
};

// The paper image's app.
using app = basic_app<paper_learner>;
// The roaming image's app.
using roaming_app = basic_app<roaming_learner>;
extern template class basic_app<paper_learner>;
extern template class basic_app<roaming_learner>;

// VEL 0 then RVEL 0 as PSOS frames (the bytes of psos::vel(0) and
// psos::rvel(0), from psos::int_frame_bytes).
constexpr std::array<std::uint8_t, 2 * psos::int_frame_size> make_panic_stop_frames() {
  const auto vel0 = psos::int_frame_bytes(psos::command::vel, 0);
  const auto rvel0 = psos::int_frame_bytes(psos::command::rvel, 0);
  std::array<std::uint8_t, 2 * psos::int_frame_size> f{};
  for (std::size_t i = 0; i < psos::int_frame_size; ++i) {
    f[i] = vel0[i];
    f[psos::int_frame_size + i] = rvel0[i];
  }
  return f;
}
// make_panic_stop_frames(), prebuilt for a panic handler.
inline constexpr std::array<std::uint8_t, 2 * psos::int_frame_size> panic_stop_frames = make_panic_stop_frames();

// For a panic or fault handler: writes panic_stop_frames to `link` twice,
// every byte, busy-waiting while the transmitter is full (a UART takes one
// byte per write). Twice because a frame the client had half sent when the
// panic came swallows the start of the first copy at the robot's parser.
// Uses no client state and no stack beyond a few words.
// Returns: ok; the stream's error; timeout after max_idle_writes
// consecutive writes that took nothing.
core::status send_panic_stop(hal::byte_stream& link, std::uint32_t max_idle_writes = 1u << 20);

}  // namespace rprime::firmware
