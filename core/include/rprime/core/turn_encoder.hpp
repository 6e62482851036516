// The roaming learner's state and shield: the paper's three signals plus a
// memory of the turn in progress, and the actions a sonar reading allows.
//
// State. s = 3·b + t, where b is three_signal_encoder's state (0..63, 64 on
// a bump) and t the turn memory: 0 when the last action driven was forward
// or backward (or none since forget()), 1 after spin_right, 2 after
// spin_left. 195 states; the collision states are 192..194. φ and the bump
// flag are the paper encoder's. The memory is what the scripted teacher
// keeps and the 65-state table cannot hold: which way the robot is turning.
//
// Shield (allowed(), bit a for action a), from the same three signals:
//   forward    forbidden when the front reads nearest, and, without a bump,
//              when a side reads nearest while the front reads near or nearest;
//   backward   allowed only on a bump (the robot has no rear sonar);
//   a spin     forbidden when it reverses the turn in progress (spin_left
//              after spin_right, and the other way round);
//   forward    also forbidden, without a bump, while recovering from a
//              contact: after a step whose observation had the bump flag,
//              until recovery_spins() spins have been driven since (the
//              scripted teacher's "back off, then turn"). A contact between
//              the sonar cones leaves every reading far, so without this the
//              robot drives back into the same corner. During the contact
//              itself the rules above apply, so a robot whose backward and
//              spins cannot clear the bump may still drive out forward.
// At least one spin is always allowed, so the mask is never empty.
//
// Learning steps use step_mask(): the rules against a collision (the two
// forward rules and the recovery) are lifted, so that the learner meets its
// collisions, and learns from their reward, while the robot is learning;
// the rules stay on for teacher and greedy steps. The other two rules never
// remove forward, so lifting the three is adding forward to the mask.
//
// Pure and integer-only except note()/forget(), which update the memory;
// the controller calls note() with every action it returns.
#pragma once

#include <cstddef>
#include <cstdint>

#include "rprime/core/action.hpp"
#include "rprime/core/agent.hpp"
#include "rprime/core/controller.hpp"
#include "rprime/core/fixed.hpp"
#include "rprime/core/fuzzy.hpp"
#include "rprime/core/policy_image.hpp"
#include "rprime/core/state_encoder.hpp"

namespace rprime::core {

// An encoded observation with the shield's verdict.
struct shielded_state {
  std::uint16_t state = 0;    // 0 .. turn_memory_encoder::state_count - 1
  q16 phi = q16::one();       // certainty, [0.5, 1]
  bool bump = false;          // a collision state
  std::uint8_t allowed = 0xF; // bit a: action a is allowed
};

// See above.
class turn_memory_encoder {
 public:
  static constexpr std::uint16_t state_count = 195;  // table rows
  static constexpr std::uint16_t bump_state = 192;  // the collision state with no turn in progress (192..194)
  static constexpr std::uint8_t signal_count = 3;  // left, front, right
  static constexpr std::uint8_t id = 3;  // encoder id in policy images
  static constexpr std::uint8_t turn_values = 3;  // none, right, left

  constexpr turn_memory_encoder() = default;
  // With the bands of `f`.
  explicit constexpr turn_memory_encoder(const fuzzy_encoder& f) : base_(f) {}

  // Returns: ok; invalid_argument (encoder unchanged).
  status configure(const band_config& c) { return base_.configure(c); }
  // The fuzzy encoder in use.
  [[nodiscard]] const fuzzy_encoder& fuzzy() const { return base_.fuzzy(); }

  // The state, φ, bump and shield of `obs` under the current memory.
  [[nodiscard]] shielded_state encode_shielded(const observation& obs) const;
  // encode_shielded's state, φ and bump.
  [[nodiscard]] state_phi encode_state(const observation& obs) const {
    const shielded_state e = encode_shielded(obs);
    return {e.state, e.phi, e.bump};
  }
  // The shield's mask for a paper-encoder reading `e`, turn memory `turn`
  // and `recovering` (a contact not yet followed by recovery_spins() spins).
  [[nodiscard]] static std::uint8_t allowed(const encoded_state& e, std::uint8_t turn, bool recovering = false);
  // The mask a step of `kind` uses, from allowed()'s `full` mask: for a
  // learning step forward is added (the collision rules lifted, see above);
  // teacher and greedy steps use `full`.
  [[nodiscard]] static constexpr std::uint8_t step_mask(step_kind kind, std::uint8_t full) {
    return kind == step_kind::learn ? static_cast<std::uint8_t>(full | (1u << static_cast<unsigned>(action::forward)))
                                    : full;
  }

  // Records the action `a` driven in a step whose observation had the bump
  // flag `bump`: the memory for the next step.
  void note(action a, bool bump) {
    const bool spin = a == action::spin_right || a == action::spin_left;
    turn_ = a == action::spin_right ? std::uint8_t{1} : a == action::spin_left ? std::uint8_t{2} : std::uint8_t{0};
    if (bump) {
      recover_ = recovery_spins_;
    } else if (spin && recover_ > 0) {
      --recover_;
    }
  }
  // Forgets the turn and any recovery (a new episode, a teleport, a stop).
  void forget() {
    turn_ = 0;
    recover_ = 0;
  }
  // The turn memory, 0..2.
  [[nodiscard]] std::uint8_t turn() const { return turn_; }
  // Spins still to drive before forward is allowed again (0: not recovering).
  [[nodiscard]] std::uint8_t recovery_left() const { return recover_; }
  // Spins a contact requires before forward (default 5: 30 degrees at the
  // Pioneer's 60 deg/s and 100 ms steps, the blind sector between a side
  // disc's cone and the front cones); 0 disables the rule. Takes effect at
  // the next contact.
  void set_recovery_spins(std::uint8_t n) { recovery_spins_ = n; }
  // The spins a contact requires.
  [[nodiscard]] std::uint8_t recovery_spins() const { return recovery_spins_; }

 private:
  three_signal_encoder base_{};
  std::uint8_t turn_ = 0;
  std::uint8_t recover_ = 0;
  std::uint8_t recovery_spins_ = 5;
};

// The roaming learner: an agent over turn_memory_encoder's 195 states whose
// every step is agent::step_shielded(encoder, ...) (the encoder's mask and
// turn memory). Table inside
// the object (195 x 4 q16 = 3120 B), no heap. Not ISR-safe.
class roaming_controller : private detail::encoder_storage<turn_memory_encoder>,
                           private detail::table_storage<turn_memory_encoder::state_count>,
                           public agent {
 public:
  using encoder_type = turn_memory_encoder;  // the state encoder
  static constexpr std::uint16_t state_count = turn_memory_encoder::state_count;  // table rows

  // Default bands and agent configuration; zero table and ρ.
  roaming_controller() : agent(this->table_storage_, state_count) {}
  roaming_controller(const roaming_controller&) = delete;
  roaming_controller& operator=(const roaming_controller&) = delete;
  roaming_controller(roaming_controller&&) = delete;
  roaming_controller& operator=(roaming_controller&&) = delete;
  ~roaming_controller() = default;

  // Reconfigures the fuzzy bands. Returns: ok; invalid_argument (unchanged).
  status configure_bands(const band_config& c) { return this->encoder_.configure(c); }
  // The encoder in use.
  [[nodiscard]] const turn_memory_encoder& encoder() const { return this->encoder_; }

  // The shielded step with learning (ε-greedy over the allowed actions,
  // the collision rules lifted: step_mask()).
  action learn_step(const observation& obs) { return run(step_kind::learn, obs, action::forward); }
  // Same update; the teacher's action is taken and returned.
  action teach_step(const observation& obs, action teacher) { return run(step_kind::teach, obs, teacher); }
  // Greedy over the allowed actions, no update, no exploration.
  action eval_step(const observation& obs) { return run(step_kind::eval, obs, action::forward); }
  // Forgets the previous state/action and the turn in progress.
  void reset_episode() {
    agent::reset_episode();
    this->encoder_.forget();
  }
  // Zeroes the table (agent::reset()) and forgets the turn.
  void reset() {
    agent::reset();
    this->encoder_.forget();
  }

 private:
  action run(step_kind kind, const observation& obs, action teacher) {
    return step_shielded(this->encoder_, kind, obs, teacher);
  }
};

// The recommended learner's configuration (docs/EXPERIMENTS.md, "A learner
// that roams"): Q' (r' = φ·r, γ 0.9), spins rewarded 0 instead of 50 (a
// safe spin must not pay for ever), ε falling from 0.1 to 0.01 over 20000
// learn steps; α, γ, the other rewards and the seed are the paper's. The
// host's `--variant default` and the roaming firmware both start from it.
constexpr agent_config roaming_config() {
  agent_config c{};
  c.algo = algorithm::qprime;
  c.rewards.spin_right = q16{};
  c.rewards.spin_left = q16{};
  c.epsilon_final = q_lit<30>(0.01);
  c.epsilon_decay = 20000;
  return c;
}

// Policy images of a roaming_controller (policy_image.hpp; encoder id 3).
// Returns: bytes written; out_of_range (capacity below image_size_for()).
inline result<std::size_t> save_image(const roaming_controller& c, std::uint32_t generation, std::uint8_t* out,
                                      std::size_t capacity) {
  return detail::save_image(c, c.encoder().fuzzy().config(), turn_memory_encoder::id, generation, out, capacity);
}
// The same bytes handed to `sink` in chunks (policy_image.hpp's
// save_image_stream). Returns: the total bytes; invalid_argument for a null
// sink; the sink's error.
inline result<std::size_t> save_image_stream(const roaming_controller& c, std::uint32_t generation, image_sink sink,
                                             void* ctx) {
  return detail::save_image_stream(c, c.encoder().fuzzy().config(), turn_memory_encoder::id, generation, sink, ctx);
}
// Validates, then replaces c's table and ρ. Returns: ok; truncated,
// corrupt, mismatch (c untouched).
inline status load_image(roaming_controller& c, const std::uint8_t* data, std::size_t len) {
  return detail::load_image(c, data, len, turn_memory_encoder::id);
}

}  // namespace rprime::core
