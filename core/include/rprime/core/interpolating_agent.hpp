// Fuzzy state interpolation (Glorennec / Jouffe-style fuzzy Q and R
// learning) over the same agent and table as controller<Encoder>.
//
// Fuzzy state. Each signal's reading belongs to one set (degree 1) or to
// two neighbouring sets (degrees d and 1 − d, fuzzy_encoder::degrees()).
// The fuzzy state is the up to 2^n discrete states formed from every
// combination of those sets (n = Encoder::signal_count: 8 for the paper's
// three signals, 128 for seven), each weighted by its joint membership, the
// product of its per-signal degrees. Weights are rounded to q16 and the
// rounding residue goes to the heaviest, so they sum to exactly one;
// combinations that round to 0 are dropped. With `keep` = K > 0 only the K
// heaviest are kept (ties: the earlier in enumeration order), in
// descending weight order, renormalised to sum to one. A bump makes the
// fuzzy state the crisp collision state (weight 1).
//
// Enumeration order: signal 0 is the most significant digit; a signal with
// two sets contributes its lower set first. State numbers are the
// encoder's: three signals (L << 4) | (F << 2) | R, seven sum(set_i << 2(6−i)).
//
// The interpolated step (agent::step_fuzzy). With the fuzzy state
// s' = {(s_j, w_j)} and V(s', b) = sum_j w_j Q(s_j, b) rounded to q16:
//   δ   R/R', DiffQ: r' − ρ + max_b V(s', b) − V(s, a)
//       Q/Q':        r' + γ max_b V(s', b) − V(s, a)
//   each state s_i of the previous fuzzy state: Q(s_i, a) += round(α δ)·w_i
//   ρ   R/R': after the update, if V(s, a) = max_b V(s, b):
//             ρ += β (r' − ρ + max V(s') − max V(s)), all read after the update
//       DiffQ: ρ += η α δ on every update
//   choice in s': as agent.hpp (same three draws), on V(s', ·).
// r' (φ, φ^k, φ source), annealing and ρ0 are as in the crisp step; φ is the
// encoder's φ. When every reading lies outside the bands the fuzzy state is
// the crisp state with weight 1 and the step is bit-identical to the crisp
// one. No heap, no floating point; fuzzy_neighbours() divides only when it
// renormalises a pruned state (shift-subtract on 32-bit Arm).
#pragma once

#include <cstddef>
#include <cstdint>

#include "rprime/core/action.hpp"
#include "rprime/core/agent.hpp"
#include "rprime/core/controller.hpp"
#include "rprime/core/fuzzy.hpp"
#include "rprime/core/policy_image.hpp"
#include "rprime/core/state_encoder.hpp"

namespace rprime::core {

template <class Encoder>
// Most discrete states one fuzzy state of Encoder touches: 2^signal_count.
inline constexpr std::uint8_t max_neighbours =  // NOLINT(bugprone-dynamic-static-initializers): constexpr
    static_cast<std::uint8_t>(1u << Encoder::signal_count);

// The fuzzy state of `obs` under encoder `e` (see above): writes
// out[0, count) and returns count, 1..max_neighbours<Encoder>. keep: 0
// (all) or the K heaviest. Pure, integer-only. e.neighbours() does it.
template <state_encoder Encoder>
std::uint8_t fuzzy_neighbours(const Encoder& e, const observation& obs, std::uint8_t keep, fuzzy_neighbour* out) {
  return e.neighbours(obs, keep, out);
}

template <state_encoder Encoder>
// An agent that learns on interpolated fuzzy states: controller<Encoder>'s
// interface and table layout (policy images are interchangeable), with the
// step above. The agent_config's `prune` is the `keep` of
// fuzzy_neighbours(); its `interpolate` flag is not consulted (this type
// always interpolates). Holds two neighbour buffers (this and the previous
// step). Not ISR-safe.
class fuzzy_controller : private detail::table_storage<Encoder::state_count>, public agent {
 public:
  using encoder_type = Encoder;  // the state encoder
  // Table rows, the collision state and neighbours per buffer (constexpr:
  // NOLINTs below are for clang-tidy's dynamic-initialisation false positive).
  static constexpr std::uint16_t state_count = Encoder::state_count;  // NOLINT(bugprone-dynamic-static-initializers)
  static constexpr std::uint16_t bump_state = Encoder::bump_state;  // NOLINT(bugprone-dynamic-static-initializers)
  static constexpr std::uint8_t capacity = max_neighbours<Encoder>;  // NOLINT(bugprone-dynamic-static-initializers)

  // Default encoder and configuration; zero table and ρ.
  fuzzy_controller() : agent(this->table_storage_, state_count) {}
  // Same, with encoder `e`.
  explicit fuzzy_controller(const Encoder& e) : agent(this->table_storage_, state_count), encoder_(e) {}
  fuzzy_controller(const fuzzy_controller&) = delete;
  fuzzy_controller& operator=(const fuzzy_controller&) = delete;
  fuzzy_controller(fuzzy_controller&&) = delete;
  fuzzy_controller& operator=(fuzzy_controller&&) = delete;
  ~fuzzy_controller() = default;

  // Reconfigures the fuzzy bands. Returns: ok; invalid_argument (unchanged).
  status configure_bands(const band_config& c) { return encoder_.configure(c); }
  // The encoder in use.
  [[nodiscard]] const Encoder& encoder() const { return encoder_; }

  // The interpolated step with learning (ε-greedy). Returns the action.
  action learn_step(const observation& obs) { return run(step_kind::learn, obs, action::forward); }
  // Same update; the teacher's action is taken and returned.
  action teach_step(const observation& obs, action teacher) { return run(step_kind::teach, obs, teacher); }
  // Greedy on the interpolated values, no update, no exploration.
  action eval_step(const observation& obs) { return run(step_kind::eval, obs, action::forward); }

  // The fuzzy state of the last step: neighbours()[0, neighbour_count()).
  [[nodiscard]] const fuzzy_neighbour* neighbours() const { return buffers_.last(); }
  // Its size, 1..capacity (0 before the first step).
  [[nodiscard]] std::uint8_t neighbour_count() const { return buffers_.last_count(); }

 private:
  action run(step_kind kind, const observation& obs, action teacher) {
    return step_interpolated(encoder_, buffers_, kind, obs, teacher);
  }

  Encoder encoder_{};
  fuzzy_buffers<capacity> buffers_{};
};

// Policy images of a fuzzy_controller (policy_image.hpp; the same format and
// table layout as controller<Encoder>'s, so either loads the other's).
// Returns: bytes written; out_of_range (capacity below image_size_for()).
template <class Encoder>
result<std::size_t> save_image(const fuzzy_controller<Encoder>& c, std::uint32_t generation, std::uint8_t* out,
                               std::size_t capacity) {
  return detail::save_image(c, c.encoder().fuzzy().config(), Encoder::id, generation, out, capacity);
}
// Validates, then replaces c's table and ρ. Returns: ok; truncated,
// corrupt, mismatch (c untouched).
template <class Encoder>
status load_image(fuzzy_controller<Encoder>& c, const std::uint8_t* data, std::size_t len) {
  return detail::load_image(c, data, len, Encoder::id);
}

// The paper's encoder, interpolated: 65 states, up to 8 per step.
using fuzzy_paper_controller = fuzzy_controller<three_signal_encoder>;
// Seven independent discs, interpolated: 16385 states, up to 128 per step (hosts).
using fuzzy_seven_controller = fuzzy_controller<seven_signal_encoder>;

}  // namespace rprime::core
