#include "rprime/core/agent.hpp"

#include "rprime/core/crc32.hpp"

namespace rprime::core {

namespace {
constexpr std::int64_t rho_max_raw = std::int64_t{std::numeric_limits<std::int32_t>::max()} << 16;
constexpr std::int64_t rho_min_raw = std::int64_t{std::numeric_limits<std::int32_t>::min()} << 16;

constexpr bool in_unit(q30 v) { return v.raw >= 0 && v.raw <= q30::one_raw; }
constexpr std::int32_t abs_raw(q16 v) { return v.raw < 0 ? -v.raw : v.raw; }

constexpr std::uint8_t index_of(action a) { return static_cast<std::uint8_t>(a); }
}  // namespace

const char* describe_invalid(const agent_config& c) {
  if (static_cast<std::uint8_t>(c.algo) > static_cast<std::uint8_t>(algorithm::qprime)) return "unknown algorithm";
  if (static_cast<std::uint8_t>(c.phi) > static_cast<std::uint8_t>(phi_source::acted)) return "unknown phi source";
  if (!in_unit(c.alpha) || c.alpha.raw == 0) return "alpha must be in (0, 1]";
  if (!in_unit(c.beta) || c.beta.raw == 0) return "beta must be in (0, 1]";
  if (!in_unit(c.epsilon)) return "epsilon must be in [0, 1]";
  const q16 rewards[] = {c.rewards.forward, c.rewards.spin_right, c.rewards.spin_left, c.rewards.backward,
                         c.rewards.bump};
  std::int32_t max_abs = 0;
  for (const q16 r : rewards) {
    if (r.raw == std::numeric_limits<std::int32_t>::min() || abs_raw(r) > max_abs_reward * q16::one_raw) {
      return "every reward must be within [-1000, 1000]";
    }
    if (abs_raw(r) > max_abs) max_abs = abs_raw(r);
  }
  if (is_q_learning(c.algo)) {
    if (c.gamma.raw < 0 || c.gamma > max_gamma) return "gamma must be in [0, 0.95] for Q-learning";
    // max|r| / (1 - gamma) <= max_abs_q, in integers: q16 * 2^30 vs q16 * q30.
    const std::int64_t lhs = std::int64_t{max_abs} << 30;
    const std::int64_t rhs = std::int64_t{max_abs_q} * q16::one_raw * (q30::one_raw - c.gamma.raw);
    if (lhs > rhs) return "max |reward| / (1 - gamma) exceeds 30000: Q values would not fit";
  }
  return nullptr;
}

status validate(const agent_config& c) {
  return describe_invalid(c) == nullptr ? status::ok : status::invalid_argument;
}

agent::agent(q16* table, std::uint16_t state_count) : table_(table), state_count_(state_count) { reset(); }

status agent::configure(const agent_config& c) {
  if (validate(c) != status::ok) return status::invalid_argument;
  config_ = c;
  reseed();
  return status::ok;
}

void agent::reseed() {
  explore_rng_ = rng_stream(config_.seed, 0);
  action_rng_ = rng_stream(config_.seed, 1);
  tie_rng_ = rng_stream(config_.seed, 2);
}

void agent::reset() {
  for (std::size_t i = 0; i < table_entries(); ++i) table_[i] = q16{};
  rho_ = acc32{};
  sat_ = saturation_counter{};
  counters_ = agent_counters{};
  last_ = step_record{};
  has_prev_ = false;
  reseed();
}

q16 agent::rho() const {
  saturation_counter unused;  // rho_ is kept within the q16 range
  return rho_.to_q32<16>(unused);
}

q16 agent::max_value(std::uint16_t state) const {
  const q16* row = table_ + std::size_t{state} * action_count;
  q16 best = row[0];
  for (std::uint8_t a = 1; a < action_count; ++a) {
    if (row[a] > best) best = row[a];
  }
  return best;
}

std::uint32_t agent::table_crc() const {
  std::uint32_t crc = crc32_init;
  for (std::size_t i = 0; i < table_entries(); ++i) {
    const auto v = static_cast<std::uint32_t>(table_[i].raw);
    const std::uint8_t le[4] = {static_cast<std::uint8_t>(v), static_cast<std::uint8_t>(v >> 8),
                                static_cast<std::uint8_t>(v >> 16), static_cast<std::uint8_t>(v >> 24)};
    crc = crc32_update(crc, le, 4);
  }
  return crc32_final(crc);
}

void agent::update_previous(const encoded_state& s) {
  const q16 r = s.bump ? config_.rewards.bump : config_.rewards.of(prev_action_);
  q16 phi_used = q16::one();
  q16 rp = r;
  if (is_weighted(config_.algo)) {
    phi_used = config_.phi == phi_source::reached ? s.phi : prev_phi_;
    rp = mul(r, phi_used, sat_);
  }
  q16& cell = table_[std::size_t{prev_state_} * action_count + index_of(prev_action_)];
  const q16 next_max = max_value(s.state);
  const std::int64_t alpha = config_.alpha.raw;

  if (is_q_learning(config_.algo)) {
    // Q(s,a) += α (r' + γ max Q(s') − Q(s,a)); |delta| < 2^33, so delta·α < 2^63.
    const std::int64_t discounted = detail::shift_round(std::int64_t{next_max.raw} * config_.gamma.raw, 30);
    const std::int64_t delta = std::int64_t{rp.raw} + discounted - cell.raw;
    cell = q16{detail::saturate_i32(cell.raw + detail::shift_round(delta * alpha, 30), sat_)};
  } else {
    // R(s,a) += α (r' − ρ + max R(s') − R(s,a)).
    const q16 rho16 = rho_.to_q32<16>(sat_);
    const std::int64_t delta = std::int64_t{rp.raw} - rho16.raw + next_max.raw - cell.raw;
    cell = q16{detail::saturate_i32(cell.raw + detail::shift_round(delta * alpha, 30), sat_)};
    // Greedy test after the update (Fig. 2): a is greedy iff R(s,a) = max_b R(s,b).
    const q16 cur_max = max_value(prev_state_);
    if (cell == cur_max) {
      // ρ += β (r' − ρ + max R(s') − max R(s)), both maxima read after the
      // R update as in Fig. 2 (they differ from before only when s' = s).
      // Q16 term × Q30 β -> Q32.
      const q16 next_max_now = max_value(s.state);
      const std::int64_t term = std::int64_t{rp.raw} - rho16.raw + next_max_now.raw - cur_max.raw;
      const std::int64_t bounded = detail::saturate_i32(term, sat_);
      std::int64_t next = rho_.raw + detail::shift_round(bounded * config_.beta.raw, 14);
      if (next > rho_max_raw) {
        sat_.hit();
        next = rho_max_raw;
      } else if (next < rho_min_raw) {
        sat_.hit();
        next = rho_min_raw;
      }
      rho_.raw = next;
      last_.rho_updated = true;
      ++counters_.rho_updates;
    }
  }
  ++counters_.updates;
  last_.updated = true;
  last_.prev_state = prev_state_;
  last_.prev_action = prev_action_;
  last_.reward = r;
  last_.weighted_reward = rp;
  last_.phi_used = phi_used;
}

action agent::choose(std::uint16_t state, bool allow_explore, action forced, bool use_forced) {
  // Exactly one draw per stream per step, whatever happens below.
  const std::uint32_t u_explore = explore_rng_.next();
  const std::uint32_t u_action = action_rng_.next();
  const std::uint32_t u_tie = tie_rng_.next();

  const q16* row = table_ + std::size_t{state} * action_count;
  const q16 best = max_value(state);
  action ties[action_count]{};
  std::uint32_t n = 0;
  for (std::uint8_t a = 0; a < action_count; ++a) {
    if (row[a] == best) ties[n++] = static_cast<action>(a);
  }
  const action greedy = ties[(std::uint64_t{u_tie} * n) >> 32];
  const bool explore =
      allow_explore && std::uint64_t{u_explore} < (static_cast<std::uint64_t>(config_.epsilon.raw) << 2);

  action act = greedy;
  if (use_forced) {
    act = forced;
  } else if (explore) {
    act = static_cast<action>(u_action >> 30);
    ++counters_.explorations;
  }
  last_.explored = explore && !use_forced;
  last_.act = act;
  last_.greedy = row[index_of(act)] == best;
  return act;
}

action agent::step(step_kind kind, const encoded_state& s, action teacher) {
  if (s.state >= state_count_) panic("rprime::core::agent: encoded state out of range for this table");
  if (index_of(teacher) >= action_count) panic("rprime::core::agent::teach: not an action");
  last_ = step_record{};
  last_.kind = kind;
  last_.state = s.state;
  last_.phi = s.phi;
  last_.bump = s.bump;
  ++counters_.steps;
  if (s.bump) ++counters_.bumps;
  if (has_prev_ && kind != step_kind::eval) update_previous(s);
  const action act = choose(s.state, kind == step_kind::learn, teacher, kind == step_kind::teach);
  prev_state_ = s.state;
  prev_action_ = act;
  prev_phi_ = s.phi;
  has_prev_ = true;
  last_.rho = rho();
  return act;
}

}  // namespace rprime::core
