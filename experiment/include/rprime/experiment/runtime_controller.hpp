// The host's learner, configured at run time: one core::agent whose
// encoder (the paper's three signals, seven independent discs, or the three
// with turn memory and shield) is chosen at run time and which steps crisp
// (core::controller<Encoder>), interpolated (fuzzy_controller<Encoder>) or
// shielded (roaming_controller) as the encoder and agent_config::interpolate
// say, through core's own front ends (agent::step, agent::step_interpolated,
// agent::step_shielded), so `rprime train|run|eval` and the experiment
// runner run every learning variant through one type. The table is on the
// heap (host only). Stepping is bit-identical to the core type it stands
// for: a paper configuration reproduces core::paper_controller's table CRC,
// an interpolating one core::fuzzy_paper_controller's, a turn-encoder one
// core::roaming_controller's. The paper's encoder is the per-mm table form
// (core/table_encoder.hpp, 20 KB, bit for bit the computing encoder the
// Cortex-M builds use).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "rprime/core/action.hpp"
#include "rprime/core/agent.hpp"
#include "rprime/core/fuzzy.hpp"
#include "rprime/core/interpolating_agent.hpp"
#include "rprime/core/policy_image.hpp"
#include "rprime/core/state_encoder.hpp"
#include "rprime/core/table_encoder.hpp"
#include "rprime/core/turn_encoder.hpp"
#include "rprime/experiment/enum_from.hpp"

namespace rprime::experiment {

// The state encoder of a runtime_controller; values are the core encoder ids
// stored in policy images.
enum class encoder_kind : std::uint8_t {
  three = core::three_signal_encoder::id,  // the paper's: left, front, right (65 states)
  seven = core::seven_signal_encoder::id,  // seven independent discs (16385 states)
  turn = core::turn_memory_encoder::id,    // the paper's three + turn memory, shielded steps (195 states)
};
// "three", "seven" or "turn". Never nullptr.
const char* to_string(encoder_kind e);
// Parses "three" / "seven" / "turn". Returns false (out unchanged) otherwise.
bool parse_encoder(const std::string& s, encoder_kind& out);
// The encoder with core id `id`. Returns false (out unchanged) for other ids.
bool encoder_of_id(std::uint8_t id, encoder_kind& out);
// Table rows of encoder `e` (65, 16385 or 195).
std::uint16_t state_count_of(encoder_kind e);

// Which of the turn encoder's shield rules (core/turn_encoder.hpp) a phase
// applies: bit flags of shield_rule. The product's learner applies all of
// them to teacher and greedy steps, and lifts the collision rules (front,
// side, recovery) while learning (core::turn_memory_encoder::step_mask); the
// research arms of `rprime experiment` choose others (docs/EXPERIMENTS.md,
// "Learning through the shield").
enum shield_rule : std::uint8_t {
  shield_front = 1,     // no forward when the front reads nearest
  shield_side = 2,      // no forward beside a nearest side (front near or nearest), without a bump
  shield_backward = 4,  // backward only on a bump
  shield_reversal = 8,  // no spin reversing the turn in progress
  shield_recovery = 16, // no forward, without a bump, until recovery_spins() spins after a contact
  shield_all = 31,      // core::turn_memory_encoder::allowed()
  shield_learning = shield_backward | shield_reversal,  // the product's learning steps: no rule against a collision
};

// The shield rules of each step kind, and whether the recovery in progress
// is part of the state. Only the turn encoder reads it.
struct shield_plan {
  std::uint8_t teach = shield_all;  // teacher steps (the mask bounds the update's max over s')
  std::uint8_t learn = shield_learning;  // learning steps (the choice and the max)
  std::uint8_t eval = shield_all;   // greedy evaluation steps
  // How the recovery in progress (a contact not yet followed by
  // recovery_spins() spins) enters the state. Host only: a table of another
  // mode than none has no policy-image encoder of its own.
  enum class recovery : std::uint8_t {
    hidden,   // not in the state (the product's): 195 rows
    doubled,  // a second copy of the 192 non-contact rows used while recovering: 390 rows, 387 reachable
    merged,   // the memory is none / spinning / recovering (the spin's direction is left to the mask): 195 rows
  };
  recovery recovery_state = recovery::hidden;  // see above
  // The product's plan (core::roaming_controller's): every rule but while
  // learning, 195 states.
  [[nodiscard]] bool is_default() const {
    return teach == shield_all && learn == shield_learning && eval == shield_all && recovery_state == recovery::hidden;
  }
};

// The mask of the rules in `rules` for the paper encoder's reading `e`, turn
// memory `turn` (0 none, 1 right, 2 left) and `recovering`. With shield_all
// it equals core::turn_memory_encoder::allowed(e, turn, recovering).
std::uint8_t shield_mask(const core::encoded_state& e, std::uint8_t turn, bool recovering, std::uint8_t rules);

namespace detail {
// The table, constructed before the agent base that points into it.
struct heap_table {
  explicit heap_table(std::size_t entries) : heap_values(entries) {}
  std::vector<core::q16> heap_values;  // state_count × action_count values
};
}  // namespace detail

// See above. Not copyable (the agent points into its own table).
class runtime_controller : private detail::heap_table, public core::agent {
 public:
  // Zero table and ρ, default configuration and bands, encoder `e`.
  explicit runtime_controller(encoder_kind e = encoder_kind::three);
  // Encoder `e` with the shield plan `p` (turn encoder only; its
  // recovery_state doubles the non-contact rows).
  runtime_controller(encoder_kind e, const shield_plan& p);
  runtime_controller(const runtime_controller&) = delete;
  runtime_controller& operator=(const runtime_controller&) = delete;
  runtime_controller(runtime_controller&&) = delete;
  runtime_controller& operator=(runtime_controller&&) = delete;
  ~runtime_controller() = default;

  // The encoder in use and its policy-image id.
  [[nodiscard]] encoder_kind encoder() const { return enc_; }
  // Its policy-image id (Encoder::id).
  [[nodiscard]] std::uint8_t encoder_id() const { return static_cast<std::uint8_t>(enc_); }
  // The collision state (64, 16384, or 192 for turn: 192..194).
  [[nodiscard]] std::uint16_t bump_state() const;

  // Reconfigures the fuzzy bands. Returns: ok; invalid_argument (unchanged).
  core::status configure_bands(const core::band_config& c);
  // The bands in use.
  [[nodiscard]] const core::band_config& bands() const { return three_.fuzzy().config(); }

  // One step with learning (ε-greedy), crisp or interpolated per config().
  core::action learn_step(const core::observation& obs) { return run(core::step_kind::learn, obs, core::action::forward); }
  // Same update; the teacher's action is taken and returned.
  core::action teach_step(const core::observation& obs, core::action teacher) { return run(core::step_kind::teach, obs, teacher); }
  // Greedy, no update, no exploration.
  core::action eval_step(const core::observation& obs) { return run(core::step_kind::eval, obs, core::action::forward); }

  // Forgets the previous state/action (agent::reset_episode) and the turn memory.
  void reset_episode() {
    core::agent::reset_episode();
    turn_.forget();
  }
  // Zeroes the table, ρ and counters (agent::reset) and forgets the turn memory.
  void reset() {
    core::agent::reset();
    turn_.forget();
  }

  // Interpolated steps: the last step's fuzzy state (count 0 after a crisp step).
  [[nodiscard]] const core::fuzzy_neighbour* neighbours() const { return buffers_.last(); }
  // Its size (0 after a crisp step).
  [[nodiscard]] std::uint8_t neighbour_count() const { return buffers_.last_count(); }

  // Bytes of the policy image save_image writes for the configuration in force.
  [[nodiscard]] std::size_t image_bytes() const;

 private:
  core::action run(core::step_kind kind, const core::observation& obs, core::action teacher);

  // The turn encoder's step under a plan other than the product's.
  core::action run_planned(core::step_kind kind, const core::observation& obs, core::action teacher);

  encoder_kind enc_;
  shield_plan plan_{};
  core::three_signal_table_encoder three_{};
  core::seven_signal_encoder seven_{};
  core::turn_memory_encoder turn_{};
  core::fuzzy_buffers<128> buffers_{};
  bool stepped_fuzzy_ = false;  // the previous step was interpolated
};

// The policy image of `c` (core/policy_image.hpp) into out[0, c.image_bytes()).
// Returns: bytes written; out_of_range when capacity is too small.
inline core::result<std::size_t> save_image(const runtime_controller& c, std::uint32_t generation, std::uint8_t* out,
                                      std::size_t capacity) {
  return core::detail::save_image(c, c.bands(), c.encoder_id(), generation, out, capacity);
}
// Validates an image for c's encoder, then replaces c's table and ρ.
// Returns: ok; truncated, corrupt, mismatch (c untouched).
inline core::status load_image(runtime_controller& c, const std::uint8_t* data, std::size_t len) {
  return core::detail::load_image(c, data, len, c.encoder_id());
}

// ---- implementation (header-only: the host library needs no new source)

inline const char* to_string(encoder_kind e) {
  switch (e) {
    case encoder_kind::three: return "three";
    case encoder_kind::seven: return "seven";
    case encoder_kind::turn: return "turn";
  }
  return "?";
}

inline bool parse_encoder(const std::string& s, encoder_kind& out) {
  return enum_from(s, {encoder_kind::three, encoder_kind::seven, encoder_kind::turn}, out);
}

inline bool encoder_of_id(std::uint8_t id, encoder_kind& out) {
  if (id == core::three_signal_encoder::id) {
    out = encoder_kind::three;
    return true;
  }
  if (id == core::seven_signal_encoder::id) {
    out = encoder_kind::seven;
    return true;
  }
  if (id == core::turn_memory_encoder::id) {
    out = encoder_kind::turn;
    return true;
  }
  return false;
}

inline std::uint16_t state_count_of(encoder_kind e) {
  switch (e) {
    case encoder_kind::three: break;
    case encoder_kind::seven: return core::seven_signal_encoder::state_count;
    case encoder_kind::turn: return core::turn_memory_encoder::state_count;
  }
  return core::three_signal_encoder::state_count;
}

inline std::uint8_t shield_mask(const core::encoded_state& e, std::uint8_t turn, bool recovering, std::uint8_t rules) {
  constexpr unsigned fwd = 1u << static_cast<unsigned>(core::action::forward);
  constexpr unsigned right = 1u << static_cast<unsigned>(core::action::spin_right);
  constexpr unsigned left = 1u << static_cast<unsigned>(core::action::spin_left);
  constexpr unsigned back = 1u << static_cast<unsigned>(core::action::backward);
  unsigned mask = fwd | right | left | back;
  const core::fuzzy_set l = e.set[0];
  const core::fuzzy_set f = e.set[1];
  const core::fuzzy_set r = e.set[2];
  const bool side_nearest = l == core::fuzzy_set::nearest || r == core::fuzzy_set::nearest;
  if ((rules & shield_front) != 0 && f == core::fuzzy_set::nearest) mask &= ~fwd;
  if ((rules & shield_side) != 0 && !e.bump && side_nearest && f <= core::fuzzy_set::near) mask &= ~fwd;
  if ((rules & shield_backward) != 0 && !e.bump) mask &= ~back;
  if ((rules & shield_recovery) != 0 && recovering && !e.bump) mask &= ~fwd;
  if ((rules & shield_reversal) != 0 && turn == 1) mask &= ~left;
  if ((rules & shield_reversal) != 0 && turn == 2) mask &= ~right;
  return static_cast<std::uint8_t>(mask);
}

inline runtime_controller::runtime_controller(encoder_kind e)
    : heap_table(std::size_t{state_count_of(e)} * core::action_count), agent(heap_values.data(), state_count_of(e)), enc_(e) {}

inline runtime_controller::runtime_controller(encoder_kind e, const shield_plan& p)
    : heap_table(std::size_t{state_count_of(e)} * (e == encoder_kind::turn && p.recovery_state == shield_plan::recovery::doubled ? 2 : 1) *
                 core::action_count),
      agent(heap_values.data(), static_cast<std::uint16_t>(heap_values.size() / core::action_count)), enc_(e), plan_(p) {}

inline std::uint16_t runtime_controller::bump_state() const {
  switch (enc_) {
    case encoder_kind::three: break;
    case encoder_kind::seven: return core::seven_signal_encoder::bump_state;
    case encoder_kind::turn: return core::turn_memory_encoder::bump_state;
  }
  return core::three_signal_encoder::bump_state;
}

inline core::status runtime_controller::configure_bands(const core::band_config& c) {
  if (three_.configure(c) != core::status::ok) return core::status::invalid_argument;
  (void)turn_.configure(c);  // the same rules: cannot fail after three_ accepted c
  return seven_.configure(c);
}

inline std::size_t runtime_controller::image_bytes() const { return core::image_size_for(config(), state_count()); }

inline core::action runtime_controller::run(core::step_kind kind, const core::observation& obs, core::action teacher) {
  if (enc_ == encoder_kind::turn && !plan_.is_default()) return run_planned(kind, obs, teacher);
  if (enc_ == encoder_kind::turn) {  // core::roaming_controller's step (interpolation is not offered)
    const core::action a = step_shielded(turn_, kind, obs, teacher);
    buffers_.clear();
    return a;
  }
  const bool fuzzy = config().interpolate;
  if (fuzzy != stepped_fuzzy_) {  // the previous state was stored the other way: no update spans the switch
    reset_episode();
    stepped_fuzzy_ = fuzzy;
  }
  if (fuzzy) {
    return enc_ == encoder_kind::seven ? step_interpolated(seven_, buffers_, kind, obs, teacher)
                                       : step_interpolated(three_, buffers_, kind, obs, teacher);
  }
  const core::state_phi e = enc_ == encoder_kind::seven ? seven_.encode_state(obs) : three_.encode_state(obs);
  buffers_.clear();
  return step(kind, e.state, e.phi, e.bump, teacher);
}

inline core::action runtime_controller::run_planned(core::step_kind kind, const core::observation& obs, core::action teacher) {
  const core::encoded_state base = three_.encode(obs);
  const bool recovering = turn_.recovery_left() > 0;
  const std::uint8_t rules = kind == core::step_kind::teach ? plan_.teach
                             : kind == core::step_kind::learn ? plan_.learn
                                                              : plan_.eval;
  const std::uint8_t allowed = shield_mask(base, turn_.turn(), recovering, rules);
  constexpr std::uint16_t turns = core::turn_memory_encoder::turn_values;
  std::uint16_t state = static_cast<std::uint16_t>(base.state * turns + turn_.turn());
  const bool flag = recovering && !base.bump;
  switch (plan_.recovery_state) {
    case shield_plan::recovery::hidden: break;
    case shield_plan::recovery::doubled:
      if (flag) state = static_cast<std::uint16_t>(state + core::turn_memory_encoder::state_count);
      break;
    case shield_plan::recovery::merged:
      state = static_cast<std::uint16_t>(base.state * turns + (flag ? 2 : turn_.turn() != 0 ? 1 : 0));
      break;
  }
  const core::action a = step_shielded(kind, state, base.phi, base.bump, teacher, allowed);
  turn_.note(a, base.bump);
  buffers_.clear();
  return a;
}

}  // namespace rprime::experiment
