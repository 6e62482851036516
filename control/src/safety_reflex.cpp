#include "rprime/control/safety_reflex.hpp"

namespace rprime::control {

safety_reflex::safety_reflex(hal::sonar& s, hal::bump& b, hal::motor& m, const hal::clock& clk, reflex_config cfg)
    : real_sonar_(&s),
      real_bump_(&b),
      real_motor_(&m),
      clock_(&clk),
      config_(cfg),
      sonar_(*this),
      bump_(*this),
      motor_(*this) {}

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

std::uint8_t safety_reflex::sonar_tap::do_channel_count() const { return r_->real_sonar_->channel_count(); }

core::result<hal::sonar_reading> safety_reflex::sonar_tap::do_read(std::uint8_t channel) {
  const core::result<hal::sonar_reading> rd = r_->real_sonar_->read(channel);
  if (rd.ok() && channel < max_channels) {
    const hal::sonar_reading& v = rd.value();
    // The reading was taken age_ms before now: remember when, so front_mm() ages it.
    r_->usable_[channel] = v.valid && v.age_ms <= r_->config_.max_age_ms;
    r_->range_mm_[channel] = v.range_mm;
    r_->read_at_[channel] = static_cast<hal::millis>(r_->clock_->now_ms() - v.age_ms);
  }
  return rd;
}

core::result<hal::bump_state> safety_reflex::bump_tap::do_read() {
  const core::result<hal::bump_state> b = r_->real_bump_->read();
  if (!b.ok()) return b;
  if (b.value().any()) {
    r_->bump_seen_ = true;
    r_->bump_at_ = r_->clock_->now_ms();
    ++r_->counters_.bump_reads;
    if (r_->override_pending_) {
      ++r_->failed_in_row_;
      ++r_->counters_.failed_overrides;
    }
  } else {
    // Contact ended: armed again, backward first.
    r_->failed_in_row_ = 0;
    r_->escape_ = 0;
  }
  r_->override_pending_ = false;
  return b;
}

core::status safety_reflex::motor_gate::do_set_velocity(hal::velocity cmd) {
  safety_reflex& r = *r_;
  ++r.counters_.commands;
  if (cmd.v_mm_s > 0 && r.blocking()) {
    if (r.failed_in_row_ >= r.config_.max_failed_overrides) {
      ++r.counters_.released;  // every override failed: never hold the robot
    } else if (r.failed_in_row_ > 0) {
      // Away from the nearer side (left on a tie), kept until contact ends.
      if (r.escape_ == 0) r.escape_ = r.nearest_mm(r.config_.left_mask) < r.nearest_mm(r.config_.right_mask) ? -1 : 1;
      ++r.counters_.overrides;
      ++r.counters_.escape_spins;
      r.override_pending_ = true;
      cmd = r.escape_ > 0 ? r.config_.actions.spin_left : r.config_.actions.spin_right;
    } else {
      ++r.counters_.overrides;
      r.override_pending_ = true;
      cmd = r.config_.replace_with_backward ? r.config_.actions.backward : r.config_.replacement;
    }
  }
  return r.real_motor_->set_velocity(cmd);
}

core::status safety_reflex::motor_gate::do_stop() { return r_->real_motor_->stop(); }

}  // namespace rprime::control
