#include "rprime/core/interpolating_agent.hpp"

#include "agent_math.hpp"

namespace rprime::core {

namespace {

using detail::index_of;
constexpr bool valid_bit(const observation& obs, unsigned disc) { return ((obs.valid_mask >> disc) & 1u) != 0; }

// Q30 weight of "one".
constexpr std::int32_t w30_one = std::int32_t{1} << 30;

// V(s, a) = sum_j w_j Q(s_j, a), rounded to q16 (a weighted mean of int32
// values: it fits, the clamp only guards rounding at the extremes).
std::int32_t interp(const q16* table, const fuzzy_neighbour* n, std::uint8_t count, std::uint8_t a,
                    saturation_counter& sat) {
  std::int64_t sum = 0;
  for (std::uint8_t j = 0; j < count; ++j) {
    sum += std::int64_t{table[std::size_t{n[j].state} * action_count + a].raw} * n[j].weight.raw;
  }
  return detail::saturate_i32(detail::shift_round(sum, 16), sat);
}

// V(s, ·) for the four actions; returns the maximum.
std::int32_t interp_row(const q16* table, const fuzzy_neighbour* n, std::uint8_t count, std::int32_t v[action_count],
                        saturation_counter& sat) {
  std::int64_t sum[action_count]{};
  for (std::uint8_t j = 0; j < count; ++j) {
    const q16* row = table + std::size_t{n[j].state} * action_count;
    const std::int64_t w = n[j].weight.raw;
    // cppcheck-suppress constStatement ; false positive: sum[a] accumulates
    for (std::uint8_t a = 0; a < action_count; ++a) sum[a] += std::int64_t{row[a].raw} * w;
  }
  std::int32_t best = 0;
  for (std::uint8_t a = 0; a < action_count; ++a) {
    v[a] = detail::saturate_i32(detail::shift_round(sum[a], 16), sat);
    if (a == 0 || v[a] > best) best = v[a];
  }
  return best;
}

// Moves the weights (Q30 in weight.raw) to q16 summing to exactly one:
// round each, give the residue to the first heaviest, drop zeros.
std::uint8_t finish_weights(fuzzy_neighbour* out, std::uint8_t count, std::uint64_t inv) {
  std::int32_t sum = 0;
  std::uint8_t heaviest = 0;
  for (std::uint8_t j = 1; j < count; ++j) {
    if (out[j].weight.raw > out[heaviest].weight.raw) heaviest = j;
  }
  for (std::uint8_t j = 0; j < count; ++j) {
    const std::uint64_t w30 = static_cast<std::uint32_t>(out[j].weight.raw);
    // inv = 2^46 / S (renormalising) or 0 (weights already sum to 2^30).
    const auto w16 = inv == 0 ? static_cast<std::int32_t>((w30 + (1u << 13)) >> 14)
                              : static_cast<std::int32_t>((w30 * inv + (std::uint64_t{1} << 29)) >> 30);
    out[j].weight = q16::from_raw(w16);
    sum += w16;
  }
  out[heaviest].weight = q16::from_raw(out[heaviest].weight.raw + (q16::one_raw - sum));
  std::uint8_t kept = 0;
  for (std::uint8_t j = 0; j < count; ++j) {
    if (out[j].weight.raw > 0) out[kept++] = out[j];
  }
  return kept;
}

}  // namespace

std::uint8_t detail::expand_neighbours(const set_degrees* sig, std::uint8_t n, std::uint8_t keep,
                                       fuzzy_neighbour* out) {
  out[0] = fuzzy_neighbour{0, q16::from_raw(w30_one)};
  std::uint8_t count = 1;
  for (std::uint8_t i = 0; i < n; ++i) {
    const unsigned shift = 2u * static_cast<unsigned>(n - 1 - i);
    std::uint8_t lo = fuzzy_set_count;
    std::uint8_t hi = fuzzy_set_count;
    for (std::uint8_t s = 0; s < fuzzy_set_count; ++s) {
      if (sig[i].degree[s].raw <= 0) continue;
      if (lo == fuzzy_set_count) {
        lo = s;
      } else {
        hi = s;
      }
    }
    if (lo == fuzzy_set_count) lo = fuzzy_set_count - 1;  // no degree at all: farthest (cannot happen)
    if (hi == fuzzy_set_count) {
      for (std::uint8_t j = 0; j < count; ++j) out[j].state = static_cast<std::uint16_t>(out[j].state | (lo << shift));
      continue;
    }
    const auto dl = static_cast<std::uint64_t>(sig[i].degree[lo].raw);
    const auto dh = static_cast<std::uint64_t>(sig[i].degree[hi].raw);
    for (std::uint8_t j = 0; j < count; ++j) {
      const auto w = static_cast<std::uint64_t>(out[j].weight.raw);  // Q30, <= 2^30
      out[count + j].state = static_cast<std::uint16_t>(out[j].state | (hi << shift));
      out[count + j].weight = q16::from_raw(static_cast<std::int32_t>((w * dh + (1u << 15)) >> 16));
      out[j].state = static_cast<std::uint16_t>(out[j].state | (lo << shift));
      out[j].weight = q16::from_raw(static_cast<std::int32_t>((w * dl + (1u << 15)) >> 16));
    }
    count = static_cast<std::uint8_t>(count * 2u);
  }
  if (keep == 0 || keep >= count) return finish_weights(out, count, 0);
  // Top-K in place: out[0, keep) sorted by weight, descending; an equal
  // weight never displaces an earlier one (ties: enumeration order). Then
  // renormalise.
  for (std::uint8_t j = 1; j < count; ++j) {
    // Before K are kept: insertion sort. After: replace the lightest kept.
    std::uint8_t p = j < keep ? j : static_cast<std::uint8_t>(keep - 1);
    if (j >= keep && out[j].weight.raw <= out[p].weight.raw) continue;
    const fuzzy_neighbour t = out[j];
    while (p > 0 && out[p - 1].weight.raw < t.weight.raw) {
      out[p] = out[p - 1];
      --p;
    }
    out[p] = t;
  }
  std::uint64_t total = 0;
  for (std::uint8_t k = 0; k < keep; ++k) total += static_cast<std::uint32_t>(out[k].weight.raw);
  if (total == 0) total = 1;  // every kept weight rounded to 0: finish_weights gives the residue
  return finish_weights(out, keep, udiv64(std::uint64_t{1} << 46, total));
}

std::uint8_t fuzzy_neighbours(const three_signal_encoder& e, const observation& obs, std::uint8_t keep,
                              fuzzy_neighbour* out) {
  if (obs.bump) {
    out[0] = fuzzy_neighbour{three_signal_encoder::bump_state, q16::one()};
    return 1;
  }
  std::uint16_t front = 0xFFFF;  // the nearest valid disc of 1..5; none: farthest
  for (unsigned d = 1; d <= 5; ++d) {
    if (valid_bit(obs, d) && obs.range_mm[d] < front) front = obs.range_mm[d];
  }
  const set_degrees sig[3] = {e.fuzzy().degrees(obs.range_mm[0], valid_bit(obs, 0)),
                              e.fuzzy().degrees(front, front != 0xFFFF),
                              e.fuzzy().degrees(obs.range_mm[6], valid_bit(obs, 6))};
  return detail::expand_neighbours(sig, 3, keep, out);
}

std::uint8_t fuzzy_neighbours(const seven_signal_encoder& e, const observation& obs, std::uint8_t keep,
                              fuzzy_neighbour* out) {
  if (obs.bump) {
    out[0] = fuzzy_neighbour{seven_signal_encoder::bump_state, q16::one()};
    return 1;
  }
  set_degrees sig[sonar_count];
  for (unsigned d = 0; d < sonar_count; ++d) sig[d] = e.fuzzy().degrees(obs.range_mm[d], valid_bit(obs, d));
  return detail::expand_neighbours(sig, sonar_count, keep, out);
}

action agent::step_fuzzy(step_kind kind, std::uint16_t state, q16 phi, bool bump, action teacher,
                         const fuzzy_neighbour* next, std::uint8_t next_count, const fuzzy_neighbour* prev,
                         std::uint8_t prev_count) {
  constexpr std::uint8_t max_count = 128;
  if (state >= state_count_) panic("rprime::core::agent: encoded state out of range for this table");
  if (index_of(teacher) >= action_count) panic("rprime::core::agent::teach: not an action");
  if (next_count < 1 || next_count > max_count) panic("rprime::core::agent: fuzzy state size out of range");
  std::int32_t wsum = 0;
  for (std::uint8_t j = 0; j < next_count; ++j) {
    if (next[j].state >= state_count_) panic("rprime::core::agent: fuzzy neighbour out of range for this table");
    wsum += next[j].weight.raw;
  }
  if (wsum != q16::one_raw) panic("rprime::core::agent: fuzzy state weights do not sum to one");
  ++counters_.steps;
  if (bump) ++counters_.bumps;
  step_record& rec = last_;

  if (has_prev_ && kind != step_kind::eval) {
    if (prev_count < 1 || prev_count > max_count) panic("rprime::core::agent: previous fuzzy state size out of range");
    const q16 r = bump ? config_.rewards.bump : reward_of_[index_of(prev_action_)];
    q16 phi_used = q16::one();
    q16 rp = r;
    if (is_weighted(config_.algo)) {
      phi_used = config_.phi == phi_source::reached ? phi : prev_phi_;
      if (config_.phi_power > 1) phi_used = detail::phi_pow(phi_used, config_.phi_power);
      rp = mul(r, phi_used, sat_);
    }
    const std::uint8_t a = index_of(prev_action_);
    const std::int32_t v_sa = interp(table_, prev, prev_count, a, sat_);
    std::int32_t vn[action_count];
    const std::int32_t next_max = interp_row(table_, next, next_count, vn, sat_);
    const q16 rho16 = rho16_;
    std::int64_t delta = 0;
    if (is_q_learning(config_.algo)) {
      const std::int64_t discounted = detail::shift_round(std::int64_t{next_max} * config_.gamma.raw, 30);
      delta = std::int64_t{rp.raw} + discounted - v_sa;
    } else {
      delta = std::int64_t{rp.raw} - rho16.raw + next_max - v_sa;
    }
    // round(α δ), shared by membership: Q(s_i, a) += round(round(α δ)·w_i).
    const std::int64_t ad = detail::shift_round(delta * config_.alpha.raw, 30);
    for (std::uint8_t i = 0; i < prev_count; ++i) {
      q16& cell = table_[std::size_t{prev[i].state} * action_count + a];
      cell = q16{detail::saturate_i32(cell.raw + detail::shift_round(ad * prev[i].weight.raw, 16), sat_)};
    }
    bool rho_updated = false;
    if (is_differential(config_.algo)) {
      const q30 rate = detail::annealed(detail::eta_alpha(config_), config_.beta_anneal, counters_.updates);
      set_rho(detail::rho_add(rho_, detail::rho_step(delta, rate, sat_), sat_));
      rho_updated = true;
    } else if (!is_q_learning(config_.algo)) {
      std::int32_t vs[action_count];
      const std::int32_t cur_max = interp_row(table_, prev, prev_count, vs, sat_);
      if (vs[a] == cur_max) {
        const std::int32_t after = interp_row(table_, next, next_count, vn, sat_);
        const std::int64_t term = std::int64_t{rp.raw} - rho16.raw + after - cur_max;
        const q30 beta = detail::annealed(config_.beta, config_.beta_anneal, counters_.updates);
        set_rho(detail::rho_add(rho_, detail::rho_step(term, beta, sat_), sat_));
        rho_updated = true;
      }
    }
    if (rho_updated) ++counters_.rho_updates;
    ++counters_.updates;
    detail::record_update(rec, prev_state_, prev_action_, r, rp, phi_used, rho_updated);
  } else {
    detail::record_no_update(rec);
  }

  // Choice in s' on the interpolated values (after the update), with the
  // crisp step's draws and tie rule.
  const std::uint32_t u_explore = explore_rng_.next();
  const std::uint32_t u_action = action_rng_.next();
  const std::uint32_t u_tie = tie_rng_.next();
  std::int32_t v[action_count];
  const std::int32_t best = interp_row(table_, next, next_count, v, sat_);
  const unsigned tied = detail::tied_mask(v[0], v[1], v[2], v[3], best);
  const bool explore = detail::explores(kind, u_explore, config_.epsilon);
  const action act = detail::chosen(kind, explore, teacher, detail::greedy_of(tied, u_tie), u_action);
  if (explore) ++counters_.explorations;
  detail::record_choice(rec, kind, state, phi, bump, act, explore, tied, rho16_);

  prev_state_ = state;
  prev_action_ = act;
  prev_phi_ = phi;
  has_prev_ = true;
  return act;
}

}  // namespace rprime::core
