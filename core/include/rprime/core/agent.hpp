// The learning agents: R, R' (Faria & Romero Fig. 2 / Fig. 6), Q and Q',
// with ε-greedy exploration from seeded, per-purpose random streams.
//
// The agent works on encoded states; controller<Encoder> (controller.hpp)
// adds the encoder and the table storage. `agent` never owns memory: it is
// the capacity-erased base (like rprime::core::ring) over a table of
// state_count x action_count q16 values, row-major [state][action].
//
// One step, given the newly encoded state s' (with certainty φ'):
//  1. Reward of the previous action a taken in s (skipped after
//     reset_episode()): r = rewards.bump if s' is the collision state, else
//     rewards.of(a). For R'/Q', r' = φ·r, where φ is φ' (phi_source::reached,
//     the paper's Fig. 6, default) or the φ of s (phi_source::acted);
//     for R/Q, r' = r.
//  2. Update.
//     R/R': R(s,a) += α·(r' − ρ + max R(s') − R(s,a)); then, testing greedy
//           AFTER the update as Fig. 2 does, if R(s,a) == max_b R(s,b):
//           ρ += β·(r' − ρ + max R(s') − max R(s)), both maxima read after
//           the R update (Fig. 2's order). ρ changes on no other step.
//     Q/Q': Q(s,a) += α·(r' + γ·max Q(s') − Q(s,a)). ρ is not used.
//     DiffQ/DiffQ' (Wan, Naik & Sutton 2021): δ = r' − ρ + max Q(s') − Q(s,a);
//           Q(s,a) += α·δ; ρ += η·α·δ on every update.
//   Beyond the paper (agent_config; defaults reproduce it exactly): φ^k
//   instead of φ (phi_power), ρ starting at rho_init, the ρ rate divided
//   by 1 + t/τ (beta_anneal).
//  3. Choice in s' (learn): three streams each draw exactly one 32-bit value
//     per step, in every mode and whatever the outcome:
//       explore draw u_e: explore iff u_e < ε·2^32;
//       action draw u_a:  the exploring action is action(u_a >> 30), uniform
//                         over all four (it may equal the greedy one);
//       tie draw u_t:     among the n actions whose value equals the row
//                         maximum exactly, pick index (u_t·n) >> 32 in action
//                         order (forward, spin_right, spin_left, backward).
//     So two arms sharing a seed see the same random numbers whatever they
//     learn. teach takes the teacher's action; evaluate takes the greedy
//     action and never explores or updates.
//
// Arithmetic: table values q16; α, β, ε, γ q30; ρ kept in acc32 (Q31.32,
// int64) and rounded to q16 where it enters a table update. Products round
// to nearest (ties toward +infinity); every saturation is counted
// (saturations()). No heap, no floating point, no division in a step.
#pragma once

#include <concepts>
#include <cstddef>
#include <cstdint>

#include "rprime/core/action.hpp"
#include "rprime/core/fixed.hpp"
#include "rprime/core/state_encoder.hpp"
#include "rprime/core/status.hpp"

namespace rprime::core {

// The learning algorithm: R, R' (φ-weighted R), Q, Q' (φ-weighted Q), and
// Differential Q-learning (Wan, Naik & Sutton 2021) plain and φ-weighted.
// Values are stored in policy images: never reorder or reuse.
enum class algorithm : std::uint8_t { r = 0, rprime = 1, q = 2, qprime = 3, diffq = 4, diffqprime = 5 };
// Which state's certainty φ weights the reward in R'/Q' (see above).
enum class phi_source : std::uint8_t {
  reached = 0,  // φ of the state the action led to (paper Fig. 6, default)
  acted = 1,    // φ of the state the action was taken in
};

// The update rules, one per family (core/src/learning_rules.hpp): R, Q and
// DiffQ. An algorithm is a rule, plain or φ-weighted.
enum class rule_kind : std::uint8_t { r = 0, q = 1, diffq = 2 };

// One registered algorithm: its stored value, its name (CLI, CSV, JSON),
// its rule and whether r is weighted by φ^k.
struct algorithm_info {
  algorithm algo;       // the value stored in policy images
  const char* name;     // "r", "rprime", ...: never nullptr
  rule_kind rule;       // the update rule
  bool weighted;        // the primed form: r' = φ^k·r
  bool paper;           // one of the paper's four (version-1 policy images hold only these)
  const char* summary;  // one line for help texts
};

// The registry: every algorithm the agent runs, in `algorithm` order.
// Adding a learner adds its rows here (docs/CORE.md, "Adding a learner").
inline constexpr algorithm_info algorithms[] = {
    {algorithm::r, "r", rule_kind::r, false, true, "R-learning (average reward)"},
    {algorithm::rprime, "rprime", rule_kind::r, true, true, "R'-learning: R with the reward weighted by phi"},
    {algorithm::q, "q", rule_kind::q, false, true, "Q-learning (discounted)"},
    {algorithm::qprime, "qprime", rule_kind::q, true, true, "Q'-learning: Q with the reward weighted by phi"},
    {algorithm::diffq, "diffq", rule_kind::diffq, false, false, "Differential Q-learning (average reward)"},
    {algorithm::diffqprime, "diffqprime", rule_kind::diffq, true, false,
     "Differential Q-learning with the reward weighted by phi"},
};

// The registry row of `a`, or nullptr for a value no row has.
constexpr const algorithm_info* find_algorithm(algorithm a) {
  for (const algorithm_info& i : algorithms) {
    if (i.algo == a) return &i;
  }
  return nullptr;
}
// The registry row named `name` (exact, case-sensitive), or nullptr.
constexpr const algorithm_info* find_algorithm(const char* name) {
  for (const algorithm_info& i : algorithms) {
    const char* a = i.name;
    const char* b = name;
    while (*a != '\0' && *a == *b) {
      ++a;
      ++b;
    }
    if (*a == *b) return &i;
  }
  return nullptr;
}

// Name of an algorithm ("r", "rprime", ...; "?" for an unregistered value).
constexpr const char* to_string(algorithm a) {
  const algorithm_info* i = find_algorithm(a);
  return i != nullptr ? i->name : "?";
}
// Name of a φ source ("reached", "acted"). Never nullptr.
constexpr const char* to_string(phi_source p) {
  switch (p) {
    case phi_source::reached: return "reached";
    case phi_source::acted: return "acted";
  }
  return "?";
}
// true for the φ-weighted rules (R', Q', DiffQ').
constexpr bool is_weighted(algorithm a) {
  const algorithm_info* i = find_algorithm(a);
  return i != nullptr && i->weighted;
}
// true for the discounted rules (Q, Q').
constexpr bool is_q_learning(algorithm a) {
  const algorithm_info* i = find_algorithm(a);
  return i != nullptr && i->rule == rule_kind::q;
}
// true for Differential Q-learning (DiffQ, DiffQ').
constexpr bool is_differential(algorithm a) {
  const algorithm_info* i = find_algorithm(a);
  return i != nullptr && i->rule == rule_kind::diffq;
}

// Immediate rewards, q16 (reward units). Defaults are the paper's.
struct reward_table {
  q16 forward = q16::from_int(100);  // reward of forward
  q16 spin_right = q16::from_int(50);  // reward of spin_right
  q16 spin_left = q16::from_int(50);  // reward of spin_left
  q16 backward = q16::from_int(-50);  // reward of backward
  q16 bump = q16::from_int(-700);  // reward of any action that ends in the collision state

  // The reward of `a` when it does not end in a collision.
  [[nodiscard]] constexpr q16 of(action a) const {
    switch (a) {
      case action::forward: return forward;
      case action::spin_right: return spin_right;
      case action::spin_left: return spin_left;
      case action::backward: return backward;
    }
    return q16{};
  }
  // The largest |reward| of the five (pre: none is q16::min()).
  [[nodiscard]] constexpr q16 max_abs() const {
    const q16 all[] = {forward, spin_right, spin_left, backward, bump};
    std::int32_t m = 0;
    for (const q16 r : all) m = r.raw < 0 ? (-r.raw > m ? -r.raw : m) : (r.raw > m ? r.raw : m);
    return q16::from_raw(m);
  }
  // Field-wise equality.
  friend constexpr bool operator==(const reward_table&, const reward_table&) = default;
};

// Limits enforced by validate(): |reward| <= max_abs_reward; for Q/Q'
// gamma <= max_gamma and max|reward| / (1 − γ) <= max_abs_q so |Q| fits q16.
inline constexpr std::int32_t max_abs_reward = 1000;
// Largest γ validate() accepts.
inline constexpr q30 max_gamma = q_lit<30>(0.95);
// Largest |Q| validate() lets the rewards and γ imply.
inline constexpr std::int32_t max_abs_q = 30000;

// The R rule's own parameter (R, R').
struct r_params {
  q30 beta = q_lit<30>(0.001);  // ρ learning rate, (0, 1]
  // Field-wise equality.
  friend constexpr bool operator==(const r_params&, const r_params&) = default;
};
// The Q rule's own parameter (Q, Q').
struct q_params {
  q30 gamma = q_lit<30>(0.9);  // discount, [0, 0.95]
  // Field-wise equality.
  friend constexpr bool operator==(const q_params&, const q_params&) = default;
};
// The DiffQ rule's own parameter (DiffQ, DiffQ').
struct diffq_params {
  q30 eta = q_lit<30>(0.125);  // ρ += η·α·δ, (0, 1]
  // Field-wise equality.
  friend constexpr bool operator==(const diffq_params&, const diffq_params&) = default;
};

// Hyperparameters, rewards and seed of an agent; defaults are the paper's R'.
// The fields every rule reads, then each rule's own (r, q, diffq: the
// others' are kept but not read). Checked by validate() and
// agent::configure().
struct agent_config {
  algorithm algo = algorithm::rprime;  // learning rule
  q30 alpha = q_lit<30>(0.2);     // table learning rate, (0, 1]
  q30 epsilon = q_lit<30>(0.1);   // exploration probability, [0, 1]
  std::uint32_t seed = 1;         // seeds the three random streams
  reward_table rewards{};  // immediate rewards
  phi_source phi = phi_source::reached;  // R'/Q'/DiffQ': whose φ weights r
  // Beyond the paper; the defaults are the paper's behaviour.
  std::uint8_t phi_power = 1;     // weighted rules: r' = φ^k·r, k in [1, 4]
  q16 rho_init{};                 // ρ after reset() (R/R'/DiffQ), |ρ0| <= 1000
  // ρ step annealing: the ρ rate (β for R/R', η·α for DiffQ) is divided by
  // 1 + t/τ, t = table updates since reset(), τ = beta_anneal; 0 = constant.
  std::uint32_t beta_anneal = 0;
  r_params r{};          // R, R'
  q_params q{};          // Q, Q'
  diffq_params diffq{};  // DiffQ, DiffQ'
  // Fuzzy state interpolation (fuzzy_controller, interpolating_agent.hpp).
  // controller<E> steps crisp whatever this says; it is recorded in policy
  // images so a host rebuilds the controller type that learned the table.
  bool interpolate = false;
  std::uint8_t prune = 0;         // interpolation: keep the K heaviest neighbours, 0 = all
  // Decaying exploration, read by the shielded step only (step_shielded,
  // roaming_controller): ε falls linearly from `epsilon` towards
  // `epsilon_final` over the first `epsilon_decay` learn steps since reset()
  // or configure(),
  // by floor((ε − ε_final) / epsilon_decay) per learn step, then stays;
  // 0 = constant ε. Not recorded in policy images (only learning reads it).
  q30 epsilon_final{};
  std::uint32_t epsilon_decay = 0;  // learn steps over which ε falls to epsilon_final; 0 = constant
  // Field-wise equality.
  friend constexpr bool operator==(const agent_config&, const agent_config&) = default;
};

// nullptr when valid, else a constant string naming the problem.
const char* describe_invalid(const agent_config& c);
// Returns: ok; invalid_argument when describe_invalid(c) != nullptr.
status validate(const agent_config& c);

// A counter-based 32-bit generator (Weyl sequence through a 32-bit
// avalanche mix). 4 bytes of state; multiplies, shifts and xors only.
class rng_stream {
 public:
  constexpr rng_stream() = default;
  // Stream `stream` of seed `seed`: distinct streams are decorrelated.
  constexpr rng_stream(std::uint32_t seed, std::uint32_t stream)
      : state_(mix(seed ^ mix(stream + 0x632BE5ABu))) {}
  // The next 32-bit value of the stream.
  [[gnu::always_inline]] constexpr std::uint32_t next() {
    state_ += 0x9E3779B9u;
    return mix(state_);
  }
  // The avalanche mix (a bijection on 32-bit values).
  [[gnu::always_inline]] static constexpr std::uint32_t mix(std::uint32_t z) {
    z = (z ^ (z >> 16)) * 0x85EBCA6Bu;
    z = (z ^ (z >> 13)) * 0xC2B2AE35u;
    return z ^ (z >> 16);
  }

 private:
  std::uint32_t state_ = 0;
};

// What a step did: learn (ε-greedy), teach (the teacher's action), eval (greedy).
enum class step_kind : std::uint8_t { learn = 0, teach = 1, eval = 2 };

// What the last step did. Valid after the first step.
struct step_record {
  step_kind kind = step_kind::learn;  // learn, teach or eval
  std::uint16_t state = 0;       // state encoded this step (s')
  q16 phi = q16::one();          // its certainty φ'
  bool bump = false;             // s' is the collision state
  bool updated = false;          // the previous (s, a) was updated (false after reset_episode or in eval)
  std::uint16_t prev_state = 0;  // s (meaningful when updated)
  action prev_action = action::forward;  // a (meaningful when updated)
  q16 reward{};                  // r given to a (0 when !updated)
  q16 weighted_reward{};         // r' used in the update (= r for R/Q)
  q16 phi_used{};                // the φ that weighted r (R'/Q'), else 1
  bool rho_updated = false;      // R/R': the greedy test passed and ρ moved; DiffQ: every update
  action act = action::forward;  // action chosen in s' and returned
  bool explored = false;         // learn: the exploration draw fired
  bool greedy = true;            // act has the maximum value in s'
  q16 rho{};                     // ρ after the step, rounded to q16
};

// What a step records besides the learning itself, chosen at compile time
// (controller<Encoder, Telemetry>). The table, ρ, the random draws, the
// actions and the saturation count are bit-identical in every mode.
enum class telemetry : std::uint8_t {
  full = 0,      // last() and every counter, every step (the default)
  counters = 1,  // every counter; last() is not written (stays as after reset())
  none = 2,      // last() not written; of the counters only `updates` (the annealing clock)
};

// Running totals since reset().
struct agent_counters {
  std::uint32_t steps = 0;        // learn + teach + eval calls
  std::uint32_t updates = 0;      // table updates
  std::uint32_t explorations = 0; // learn steps whose exploration draw fired
  std::uint32_t rho_updates = 0;  // R/R' steps that moved ρ (DiffQ: every update)
  std::uint32_t bumps = 0;        // steps that encoded the collision state
};

template <std::uint8_t Capacity>
// The two fuzzy states an interpolated step reads: this step's (s') and
// the previous one's (s), Capacity neighbours each (2^signal_count).
struct fuzzy_buffers {
  fuzzy_neighbour buf[2][Capacity]{};  // the two fuzzy states
  std::uint8_t count[2]{};             // their sizes (0: none yet)
  std::uint8_t cur = 0;                // buf[cur] is the last step's
  // The last step's fuzzy state, last()[0, last_count()).
  [[nodiscard]] const fuzzy_neighbour* last() const { return buf[cur]; }
  // Its size (0 before the first interpolated step and after clear()).
  [[nodiscard]] std::uint8_t last_count() const { return count[cur]; }
  // Forgets the last fuzzy state (its size becomes 0).
  void clear() { count[cur] = 0; }
};

namespace detail {
struct image_access;
}

// The R/R'/Q/Q' learner over a caller-provided table (see above); use it
// through controller<Encoder>. Not ISR-safe: one context steps it.
class agent {
 public:
  agent(const agent&) = delete;
  agent& operator=(const agent&) = delete;

  // Applies a configuration: the hyperparameters and rewards take effect
  // from the next step and the random streams are reseeded from c.seed. The
  // table and ρ are kept; only an agent that has neither updated nor loaded
  // an image since reset() sets ρ to c.rho_init. Returns: ok;
  // invalid_argument (nothing changed).
  status configure(const agent_config& c);
  // The configuration in force.
  [[nodiscard]] const agent_config& config() const { return config_; }

  // Zeroes the table, ρ, the counters and the saturation count, reseeds the
  // streams and forgets the previous state/action.
  void reset();
  // Forgets the previous state/action (after a teleport, a link outage or
  // an episode end): the next step updates nothing.
  void reset_episode() { has_prev_ = false; }

  // One learning step from the encoded state s'. Returns the ε-greedy action.
  // pre (all three): s.state < state_count(), else panic().
  action learn(const encoded_state& s) { return step(step_kind::learn, s.state, s.phi, s.bump, action::forward); }
  // Same update; the teacher's action is taken (the paper's keyboard steps).
  // pre: teacher is one of the four actions, else panic().
  action teach(const encoded_state& s, action teacher) { return step(step_kind::teach, s.state, s.phi, s.bump, teacher); }
  // Greedy action for s', no update, no exploration (draws still consumed).
  action evaluate(const encoded_state& s) { return step(step_kind::eval, s.state, s.phi, s.bump, action::forward); }

  // What the last step did (telemetry::full steps only; the steps of a lean
  // controller leave it as reset() made it).
  [[nodiscard]] const step_record& last() const { return last_; }
  // Totals since reset() (telemetry::none steps count `updates` only).
  [[nodiscard]] const agent_counters& counters() const { return counters_; }
  // Saturated fixed-point operations since reset() (0 in a healthy run).
  [[nodiscard]] std::uint32_t saturations() const { return sat_.count; }

  // The average reward ρ (R/R'), rounded to q16; 0 for Q/Q'.
  [[nodiscard]] q16 rho() const { return rho16_; }
  // ρ at full accumulator precision.
  [[nodiscard]] acc32 rho_raw() const { return rho_; }
  // pre: state < state_count().
  [[nodiscard]] q16 value(std::uint16_t state, action a) const {
    return table_[std::size_t{state} * action_count + static_cast<std::uint8_t>(a)];
  }
  // max over the actions of value(state, a). pre: state < state_count().
  [[nodiscard]] q16 max_value(std::uint16_t state) const;
  // Rows of the table.
  [[nodiscard]] std::uint16_t state_count() const { return state_count_; }
  // The whole table, row-major, table_entries() values.
  [[nodiscard]] const q16* table() const { return table_; }
  // state_count() * action_count.
  [[nodiscard]] std::size_t table_entries() const { return std::size_t{state_count_} * action_count; }
  // CRC-32 of the table's raw values, little-endian (the golden-CRC tests).
  [[nodiscard]] std::uint32_t table_crc() const;

  // Host conveniences (do not call from target code paths).
  [[nodiscard]] double rho_double() const { return rho_.to_double(); }
  // value(state, a) as a double (host only).
  [[nodiscard]] double value_double(std::uint16_t state, action a) const { return value(state, a).to_double(); }

 protected:
  // `table` must hold state_count * action_count values and outlive the
  // agent. The table is zeroed; the default configuration is applied.
  agent(q16* table, std::uint16_t state_count);
  ~agent() = default;

  // The step of learn/teach/evaluate from the fields of an encoded_state
  // that it reads (s'.state, s'.phi, s'.bump): controller<Encoder> calls it
  // with an inlined encode, so the rest of encoded_state is never stored.
  action step(step_kind kind, std::uint16_t state, q16 phi, bool bump, action teacher) {
    check_teacher(teacher);
    return step_as<telemetry::full>(kind, state, phi, bump, teacher);
  }
  // panic() unless `teacher` is one of the four actions (inline: a constant
  // teacher, as learn and evaluate pass, costs nothing).
  static void check_teacher(action teacher) {
    if (static_cast<std::uint8_t>(teacher) >= action_count) panic("rprime::core::agent::teach: not an action");
  }
  // The same step keeping telemetry T (agent.cpp, agent_counters.cpp,
  // agent_none.cpp). pre: `teacher` passed check_teacher().
  template <telemetry T>
  action step_as(step_kind kind, std::uint16_t state, q16 phi, bool bump, action teacher);
  // The interpolated step (interpolating_agent.hpp; defined in
  // interpolating_agent.cpp): s' is next[0, next_count) and the previous
  // fuzzy state is prev[0, prev_count) (read only when an update is due).
  // `state` is the crisp state recorded in last(). pre: 1 <= counts <= 128,
  // every neighbour state < state_count(), weights sum to one, else panic().
  action step_fuzzy(step_kind kind, std::uint16_t state, q16 phi, bool bump, action teacher,
                    const fuzzy_neighbour* next, std::uint8_t next_count, const fuzzy_neighbour* prev,
                    std::uint8_t prev_count);
  // The interpolated step of an observation: encodes it with `e`, expands
  // its fuzzy state into b (keeping config().prune neighbours) and steps
  // step_fuzzy() from b's previous fuzzy state. The one front end of
  // fuzzy_controller and experiment::runtime_controller.
  template <state_encoder Encoder, std::uint8_t N>
  action step_interpolated(const Encoder& e, fuzzy_buffers<N>& b, step_kind kind, const observation& obs,
                           action teacher) {
    static_assert(N >= (1u << Encoder::signal_count), "buffers smaller than the encoder's fuzzy states");
    const state_phi s = e.encode_state(obs);
    const auto next = static_cast<std::uint8_t>(b.cur ^ 1u);
    b.count[next] = e.neighbours(obs, config_.prune, b.buf[next]);
    const action a = step_fuzzy(kind, s.state, s.phi, s.bump, teacher, b.buf[next], b.count[next], b.buf[b.cur],
                                b.count[b.cur]);
    b.cur = next;
    return a;
  }
  // The shielded step (agent_shielded.cpp): the crisp step's rules, rewards,
  // draws and tie rule, restricted to the actions whose bit is set in
  // `allowed` (bit a for action a) in s': the update's max over s' and the
  // greedy choice range over them only, and an exploring draw of a
  // forbidden action takes the greedy one instead. A teach step takes the
  // teacher's action whatever the mask. ε decays as agent_config says.
  // pre: state < state_count(), allowed & 0xF != 0, else panic().
  action step_shielded(step_kind kind, std::uint16_t state, q16 phi, bool bump, action teacher, std::uint8_t allowed);
  // The shielded step of an observation: encodes it with `e`
  // (e.encode_shielded: s'.state, s'.phi, s'.bump and the shield's mask,
  // bit a for action a), steps step_shielded() with the mask of a step of
  // `kind` (Encoder::step_mask(kind, mask)), then records the action
  // returned in e (e.note(action, s'.bump): the encoder's memory for the
  // next step). The one front end of roaming_controller and
  // experiment::runtime_controller's turn encoder.
  template <class Encoder>
    requires requires(Encoder& e, const observation& obs, step_kind kind, std::uint8_t mask) {
      { e.encode_shielded(obs).allowed } -> std::convertible_to<std::uint8_t>;
      { Encoder::step_mask(kind, mask) } -> std::same_as<std::uint8_t>;
      e.note(action::forward, false);
    }
  action step_shielded(Encoder& e, step_kind kind, const observation& obs, action teacher) {
    const auto s = e.encode_shielded(obs);
    const action a = step_shielded(kind, s.state, s.phi, s.bump, teacher, Encoder::step_mask(kind, s.allowed));
    e.note(a, s.bump);
    return a;
  }

 private:
  friend struct detail::image_access;

  void reseed();
  // ε back to config().epsilon, its decay restarted (reset, configure).
  void restart_epsilon();
  // Every write of ρ: keeps rho16_ its rounding to q16 (what rho() returns).
  void set_rho(acc32 r) {
    rho_ = r;
    rho16_ = q16::from_raw(static_cast<std::int32_t>(detail::shift_round(r.raw, 16)));
  }
  // The two halves of every step's update of the previous (s, a)
  // (core/src/agent_update.hpp). weighted(): r' for the previous action's
  // reward r, weighted by φ^k as dispatch bits `rule` (rule_) say for s' of
  // certainty phi; phi_used is the φ^k that weighted it (1 for R/Q/DiffQ).
  // apply_update(): the rule on the view v of the table, ρ, the update
  // counters (rho_updates too when Count) and the update fields of last()
  // when Record.
  [[gnu::always_inline]] q16 weighted(unsigned rule, q16 r, q16 phi, q16& phi_used);
  template <bool Count, bool Record, class View>
  [[gnu::always_inline]] void apply_update(View& v, unsigned rule, q16 r, q16 rp, q16 phi_used);
  // The previous action's reward, or the bump's when the step bumped.
  [[nodiscard]] q16 reward_of_previous(bool bump) const {
    return bump ? config_.rewards.bump : reward_of_[static_cast<std::uint8_t>(prev_action_)];
  }

  // Ordered for the step: the fields it reads every time come first, at
  // offsets that Thumb-1 loads and stores encode directly (bytes < 32,
  // halfwords < 64, words < 128).
  q16* table_;
  bool has_prev_ = false;
  action prev_action_ = action::forward;
  std::uint16_t prev_state_ = 0;
  std::uint16_t state_count_;
  std::uint8_t rule_ = 1;  // the step's dispatch bits for config_ (agent.cpp, set by configure())
  q16 prev_phi_ = q16::one();
  rng_stream explore_rng_{};
  rng_stream action_rng_{};
  rng_stream tie_rng_{};
  acc32 rho_{};
  q16 rho16_{};  // rho_ rounded to q16: the step reads it with one load (set_rho)
  saturation_counter sat_{};
  q16 reward_of_[action_count]{reward_table{}.forward, reward_table{}.spin_right, reward_table{}.spin_left,
                               reward_table{}.backward};  // config_.rewards.of(a), indexed by a
  agent_counters counters_{};
  agent_config config_{};
  step_record last_{};
  bool rho_loaded_ = false;  // ρ came from a policy image since reset(): configure() keeps it
  // The shielded step's state: the previous step's mask, ε now (q30 raw),
  // its per-learn-step decrement and the learn steps it still falls for.
  std::uint8_t prev_allowed_ = 0xF;
  std::int32_t epsilon_now_ = 0;
  std::int32_t epsilon_drop_ = 0;
  std::uint32_t epsilon_left_ = 0;
};

}  // namespace rprime::core
