#include "rprime/host/teacher.hpp"

#include <algorithm>

namespace rprime::host {
namespace {

std::uint16_t range_of(const observation& obs, int i) {
  return (obs.valid_mask >> i) & 1u ? obs.range_mm[i] : std::uint16_t{5000};
}

}  // namespace

void reactive_teacher::reset() {
  turning_ = 0;
  backing_off_ = 0;
}

action reactive_teacher::choose(const observation& obs) {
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
  }
  if (backing_off_ > 0) {
    --backing_off_;
    if (backing_off_ == 0) turning_ = away;
    return action::backward;
  }
  const bool side_close = range_of(obs, 0) < config_.side_mm || range_of(obs, 6) < config_.side_mm;
  if (turning_ != 0) {
    if (front > config_.clear_mm && !side_close) {
      turning_ = 0;
    } else {
      return turning_ > 0 ? action::spin_left : action::spin_right;
    }
  }
  if (front < config_.front_mm || side_close) {
    turning_ = away;
    return turning_ > 0 ? action::spin_left : action::spin_right;
  }
  return action::forward;
}

}  // namespace rprime::host
