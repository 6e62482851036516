#include "rprime/experiment/teacher.hpp"

#include <algorithm>

namespace rprime::experiment {
namespace {

std::uint16_t range_of(const core::observation& obs, int i) {
  return (obs.valid_mask >> i) & 1u ? obs.range_mm[i] : std::uint16_t{5000};
}

}  // namespace

void reactive_teacher::reset() {
  turning_ = 0;
  backing_off_ = 0;
  turned_ = 0;
  best_front_ = 0;
  escaping_ = 0;
}

void reactive_teacher::start_turn(std::int8_t direction) {
  turning_ = direction;
  turned_ = 0;
  best_front_ = 0;
}

core::action reactive_teacher::choose(const core::observation& obs) {
  std::uint16_t front = 5000;
  for (int i = 1; i <= 5; ++i) front = std::min(front, range_of(obs, i));
  // Openness of each side: the nearest of the side disc and its two front
  // neighbours, so a wall seen obliquely counts.
  const std::uint16_t left = std::min({range_of(obs, 0), range_of(obs, 1), range_of(obs, 2)});
  const std::uint16_t right = std::min({range_of(obs, 6), range_of(obs, 5), range_of(obs, 4)});
  const std::int8_t away = left < right ? std::int8_t{-1} : std::int8_t{+1};

  if (obs.bump) {
    backing_off_ = config_.backoff_steps;
    turning_ = 0;
    escaping_ = 0;
  }
  if (backing_off_ > 0) {
    --backing_off_;
    if (backing_off_ == 0) start_turn(away);
    return core::action::backward;
  }
  const bool escaping = escaping_ > 0;
  if (escaping) --escaping_;
  const std::uint16_t front_limit = escaping ? config_.escape_front_mm : config_.front_mm;
  const std::uint16_t side_limit = escaping ? config_.escape_side_mm : config_.side_mm;
  const bool side_close = range_of(obs, 0) < side_limit || range_of(obs, 6) < side_limit;
  if (turning_ != 0) {
    ++turned_;
    const bool clear = front > config_.clear_mm && !side_close;
    const bool best_after_full_turn = turned_ > config_.full_turn_steps && front + 30 + best_front_ / 16 >= best_front_;
    if (clear || best_after_full_turn) {
      if (!clear) escaping_ = config_.escape_steps;
      turning_ = 0;
      return core::action::forward;
    }
    best_front_ = std::max(best_front_, front);
    return turning_ > 0 ? core::action::spin_left : core::action::spin_right;
  }
  if (front < front_limit || side_close) {
    start_turn(away);
    best_front_ = front;
    return turning_ > 0 ? core::action::spin_left : core::action::spin_right;
  }
  return core::action::forward;
}

}  // namespace rprime::experiment
