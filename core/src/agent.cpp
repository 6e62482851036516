#include "rprime/core/agent.hpp"

#include "agent_math.hpp"
#include "agent_step.hpp"
#include "rprime/core/crc32.hpp"

namespace rprime::core {

namespace {
constexpr bool in_unit(q30 v) { return v.raw >= 0 && v.raw <= q30::one_raw; }
constexpr std::int32_t abs_raw(q16 v) { return v.raw < 0 ? -v.raw : v.raw; }
}  // namespace

const char* describe_invalid(const agent_config& c) {
  const algorithm_info* info = find_algorithm(c.algo);
  if (info == nullptr) return "unknown algorithm";
  if (static_cast<std::uint8_t>(c.phi) > static_cast<std::uint8_t>(phi_source::acted)) return "unknown phi source";
  if (!in_unit(c.alpha) || c.alpha.raw == 0) return "alpha must be in (0, 1]";
  if (!in_unit(c.epsilon)) return "epsilon must be in [0, 1]";
  if (!in_unit(c.epsilon_final) || (c.epsilon_decay != 0 && c.epsilon_final.raw > c.epsilon.raw)) {
    return "final epsilon must be in [0, epsilon]";
  }
  if (c.phi_power < 1 || c.phi_power > 4) return "phi power must be in [1, 4]";
  if (c.rho_init.raw == std::numeric_limits<std::int32_t>::min() || abs_raw(c.rho_init) > max_abs_reward * q16::one_raw) {
    return "initial rho must be within [-1000, 1000]";
  }
  const q16 rewards[] = {c.rewards.forward, c.rewards.spin_right, c.rewards.spin_left, c.rewards.backward,
                         c.rewards.bump};
  for (const q16 r : rewards) {
    if (r.raw == std::numeric_limits<std::int32_t>::min() || abs_raw(r) > max_abs_reward * q16::one_raw) {
      return "every reward must be within [-1000, 1000]";
    }
  }
  return rules::all_rules::describe_invalid(c, info->rule);
}

status validate(const agent_config& c) {
  return describe_invalid(c) == nullptr ? status::ok : status::invalid_argument;
}

agent::agent(q16* table, std::uint16_t state_count) : table_(table), state_count_(state_count) { reset(); }

status agent::configure(const agent_config& c) {
  if (validate(c) != status::ok) return status::invalid_argument;
  config_ = c;
  rule_ = rule_of(c);
  if (counters_.updates == 0 && !rho_loaded_) set_rho(acc32::from_q32(c.rho_init));  // a fresh agent starts at ρ0
  reward_of_[index_of(action::forward)] = c.rewards.forward;
  reward_of_[index_of(action::spin_right)] = c.rewards.spin_right;
  reward_of_[index_of(action::spin_left)] = c.rewards.spin_left;
  reward_of_[index_of(action::backward)] = c.rewards.backward;
  restart_epsilon();
  reseed();
  return status::ok;
}

void agent::restart_epsilon() {
  epsilon_now_ = config_.epsilon.raw;
  epsilon_left_ = config_.epsilon_decay;
  // A division at configuration time, never in a step.
  epsilon_drop_ = config_.epsilon_decay == 0
                      ? 0
                      : static_cast<std::int32_t>(static_cast<std::uint32_t>(config_.epsilon.raw - config_.epsilon_final.raw) /
                                                  config_.epsilon_decay);
}

void agent::reseed() {
  explore_rng_ = rng_stream(config_.seed, 0);
  action_rng_ = rng_stream(config_.seed, 1);
  tie_rng_ = rng_stream(config_.seed, 2);
}

void agent::reset() {
  for (std::size_t i = 0; i < table_entries(); ++i) table_[i] = q16{};
  set_rho(acc32::from_q32(config_.rho_init));
  sat_ = saturation_counter{};
  counters_ = agent_counters{};
  last_ = step_record{};
  has_prev_ = false;
  rho_loaded_ = false;
  prev_allowed_ = 0xF;
  restart_epsilon();
  reseed();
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

// One instantiation per translation unit (agent_counters.cpp, agent_none.cpp):
// GCC -Os inlines the helpers a unit calls once, so each step compiles as
// it would alone.
template action agent::step_as<telemetry::full>(step_kind, std::uint16_t, q16, bool, action);

}  // namespace rprime::core
