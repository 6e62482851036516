#include "rprime/control/safety_reflex.hpp"

namespace rprime::control {

safety_reflex::safety_reflex(hal::sonar& s, hal::bump& b, hal::motor& m, const hal::clock& clk, reflex_config cfg)
    : real_sonar_(&s),
      real_bump_(&b),
      real_motor_(&m),
      clock_(&clk),
      config_(cfg) {}

std::uint16_t safety_reflex::front_mm() const { return nearest_mm(config_.front_mask); }

std::uint16_t safety_reflex::nearest_mm(std::uint16_t mask) const {
  std::uint16_t best = 0xFFFF;
  const hal::millis now = clock_->now_ms();
  for (std::uint8_t d = 0; d < max_channels; ++d) {
    if ((mask & (1u << d)) == 0 || !usable_[d]) continue;
    if (hal::elapsed_ms(read_at_[d], now) > config_.max_age_ms) continue;
    if (range_mm_[d] < best) best = range_mm_[d];
  }
  return best;
}

bool safety_reflex::blocking() const {
  if (!bump_seen_) return false;
  if (hal::elapsed_ms(bump_at_, clock_->now_ms()) > config_.hold_ms) return false;
  return front_mm() < config_.nearest_mm;
}

std::uint8_t safety_reflex::sonar_channel_count() const { return real_sonar_->channel_count(); }

core::result<hal::sonar_reading> safety_reflex::sonar_read(std::uint8_t channel) {
  const core::result<hal::sonar_reading> rd = real_sonar_->read(channel);
  if (rd.ok() && channel < max_channels) {
    const hal::sonar_reading& v = rd.value();
    // The reading was taken age_ms before now: remember when, so front_mm() ages it.
    usable_[channel] = v.valid && v.age_ms <= config_.max_age_ms;
    range_mm_[channel] = v.range_mm;
    read_at_[channel] = static_cast<hal::millis>(clock_->now_ms() - v.age_ms);
  }
  return rd;
}

core::result<hal::bump_state> safety_reflex::bump_read() {
  const core::result<hal::bump_state> b = real_bump_->read();
  if (!b.ok()) return b;
  if (b.value().any()) {
    bump_seen_ = true;
    bump_at_ = clock_->now_ms();
    ++counters_.bump_reads;
    if (override_pending_) {
      ++failed_in_row_;
      ++counters_.failed_overrides;
    }
  } else {
    // Contact ended: armed again, backward first.
    failed_in_row_ = 0;
    escape_ = 0;
  }
  override_pending_ = false;
  return b;
}

core::status safety_reflex::motor_set_velocity(hal::velocity cmd) {
  ++counters_.commands;
  if (cmd.v_mm_s > 0 && blocking()) {
    if (failed_in_row_ >= config_.max_failed_overrides) {
      ++counters_.released;  // every override failed: never hold the robot
    } else if (failed_in_row_ > 0) {
      // Away from the nearer side (left on a tie), kept until contact ends.
      if (escape_ == 0) escape_ = nearest_mm(config_.left_mask) < nearest_mm(config_.right_mask) ? -1 : 1;
      ++counters_.overrides;
      ++counters_.escape_spins;
      override_pending_ = true;
      cmd = escape_ > 0 ? config_.actions.spin_left : config_.actions.spin_right;
    } else {
      ++counters_.overrides;
      override_pending_ = true;
      cmd = config_.replace_with_backward ? config_.actions.backward : config_.replacement;
    }
  }
  return real_motor_->set_velocity(cmd);
}

core::status safety_reflex::motor_stop() { return real_motor_->stop(); }

}  // namespace rprime::control
