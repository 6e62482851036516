#include "rprime/can/sensor_assembler.hpp"

namespace rprime::can {
namespace {

// How many cycles c is after p, modulo 256.
constexpr std::uint8_t ahead(std::uint8_t c, std::uint8_t p) { return static_cast<std::uint8_t>(c - p); }

void saturating_inc(std::uint32_t& c) {
  if (c != 0xFFFFFFFFu) ++c;
}

}  // namespace

bool sensor_assembler::admit(std::uint8_t c, std::uint8_t part, hal::millis now_ms, rx_counters& rx) {
  if (building_ && hal::elapsed_ms(partial_ms_, now_ms) > cfg_.period_ms) {  // too old to combine
    saturating_inc(rx.incomplete);
    building_ = false;
  }
  // A late or repeated frame of a cycle already used (or just before it).
  const bool late = have_last_ && ahead(last_cycle_, c) <= cfg_.stale_window;
  if (building_ && c != partial_.cycle) {
    if (late) {
      saturating_inc(rx.stale);
      return false;
    }
    saturating_inc(rx.incomplete);
    building_ = false;
  }
  if (!building_) {
    if (late) {
      saturating_inc(rx.stale);
      return false;
    }
    partial_ = sensor_set{};
    partial_.cycle = c;
    partial_ms_ = now_ms;
    parts_ = 0;
    building_ = true;
  }
  const auto bit = static_cast<std::uint8_t>(1u << part);
  if ((parts_ & bit) != 0) {  // the same frame twice in one cycle
    saturating_inc(rx.stale);
    return false;
  }
  parts_ = static_cast<std::uint8_t>(parts_ | bit);
  return true;
}

bool sensor_assembler::complete_if_done() {
  if (parts_ != all_parts) return false;
  const std::uint8_t step = ahead(partial_.cycle, last_cycle_);
  const bool advanced = have_last_ && step >= 1 && step <= cfg_.stale_window;
  run_ = advanced ? run_ + 1 : 1;
  latest_ = partial_;
  last_cycle_ = partial_.cycle;
  have_last_ = true;
  building_ = false;
  parts_ = 0;
  return true;
}

bool sensor_assembler::feed(const sonar_msg& m, hal::millis now_ms, rx_counters& rx) {
  if (m.part >= sonar_frame_count || !admit(m.cycle, m.part, now_ms, rx)) return false;
  const std::uint8_t first = m.first_disc();
  for (std::uint8_t i = 0; i < m.count(); ++i) {
    const auto disc = static_cast<std::uint8_t>(first + i);
    partial_.range_mm[disc] = m.range_mm[i];
    if (((m.valid_bits >> i) & 1u) != 0) {
      partial_.valid_mask = static_cast<std::uint8_t>(partial_.valid_mask | (1u << disc));
    }
  }
  return complete_if_done();
}

bool sensor_assembler::feed(const bump_msg& m, hal::millis now_ms, rx_counters& rx) {
  if (!admit(m.cycle, 3, now_ms, rx)) return false;
  partial_.bump = m;
  return complete_if_done();
}

void sensor_assembler::reset() {
  parts_ = 0;
  run_ = 0;
  have_last_ = false;
  building_ = false;
}

}  // namespace rprime::can
