// The controller step: observation -> encoded state -> reward of the
// previous action -> update -> next action. The table lives inside the
// object (no heap): on targets place it in static storage, e.g.
//   static rprime::core::paper_controller g_ctrl;   // table in .bss
//
// The update and choice rules, the random streams and the tie-breaking rule
// are documented in agent.hpp; the encoders in state_encoder.hpp.
#pragma once

#include <cstddef>
#include <cstdint>

#include "rprime/core/action.hpp"
#include "rprime/core/agent.hpp"
#include "rprime/core/state_encoder.hpp"

namespace rprime::core {

namespace detail {
template <std::uint16_t States>
struct table_storage {
  q16 table_storage_[std::size_t{States} * action_count]{};
};
// The encoder, first in a controller so that its fields sit at small
// offsets from the object's address (Thumb-1 loads encode up to 62 bytes).
template <class Encoder>
struct encoder_storage {
  Encoder encoder_{};
};
}  // namespace detail

// RAM budgets (bytes) for a whole controller object, checked at compile time.
template <class Encoder>
inline constexpr std::size_t controller_ram_budget = 0;
template <>
// The paper's 65-state controller: 1.5 KB.
inline constexpr std::size_t controller_ram_budget<three_signal_encoder> = 1536;
template <>
// The 16385-state controller: 264 KB (hosts and large targets).
inline constexpr std::size_t controller_ram_budget<seven_signal_encoder> = 264 * 1024;

template <state_encoder Encoder, telemetry Telemetry = telemetry::full>
// An agent with its Encoder and its table inside the object (see above).
// Telemetry (agent.hpp): what each step records besides learning; a build
// that never reads last() (firmware) uses telemetry::counters or ::none.
class controller : private detail::encoder_storage<Encoder>,
                   private detail::table_storage<Encoder::state_count>,
                   public agent {  // storage before the agent that zeroes it
 public:
  using encoder_type = Encoder;  // the state encoder
  static constexpr std::uint16_t state_count = Encoder::state_count;  // table rows
  static constexpr std::uint16_t bump_state = Encoder::bump_state;  // the collision state
  static constexpr telemetry telemetry_mode = Telemetry;  // what its steps record

  // Default encoder bands and agent configuration; zero table and ρ.
  controller() : agent(this->table_storage_, state_count) {}
  // Same, with encoder `e` (e.g. other bands).
  explicit controller(const Encoder& e)
      : detail::encoder_storage<Encoder>{e}, agent(this->table_storage_, state_count) {}
  controller(const controller&) = delete;  // would alias the table
  controller& operator=(const controller&) = delete;
  ~controller() = default;

  // Reconfigures the fuzzy bands. Returns: ok; invalid_argument (unchanged).
  status configure_bands(const band_config& c) { return this->encoder_.configure(c); }
  // The encoder in use.
  [[nodiscard]] const Encoder& encoder() const { return this->encoder_; }

  // The controller step with learning: encode, reward the previous action
  // (bump reward when the new state is the collision state), update, choose
  // ε-greedy. Returns the action to drive for the next period.
  action learn_step(const observation& obs) {
    const state_phi e = this->encoder_.encode_state(obs);
    return step_as<Telemetry>(step_kind::learn, e.state, e.phi, e.bump, action::forward);
  }
  // Same update, but the teacher's action is taken and returned.
  action teach_step(const observation& obs, action teacher) {
    check_teacher(teacher);
    const state_phi e = this->encoder_.encode_state(obs);
    return step_as<Telemetry>(step_kind::teach, e.state, e.phi, e.bump, teacher);
  }
  // Greedy, no update, no exploration.
  action eval_step(const observation& obs) {
    const state_phi e = this->encoder_.encode_state(obs);
    return step_as<Telemetry>(step_kind::eval, e.state, e.phi, e.bump, action::forward);
  }
};

// The paper's controller: 65 states x 4 actions.
using paper_controller = controller<three_signal_encoder>;
// All seven discs independent: 16385 states x 4 actions.
using seven_signal_controller = controller<seven_signal_encoder>;

template <class Encoder>
// true when controller<Encoder> fits controller_ram_budget<Encoder>.
constexpr bool fits_ram_budget() {
  return sizeof(controller<Encoder>) <= controller_ram_budget<Encoder>;
}
static_assert(fits_ram_budget<three_signal_encoder>(), "paper controller over its 1.5 KB RAM budget");
static_assert(fits_ram_budget<seven_signal_encoder>(), "7-signal controller over its RAM budget");

}  // namespace rprime::core
