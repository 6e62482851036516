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
      motor_(*this) {
  motor_.set_profile(m.profile());
}

std::uint16_t safety_reflex::front_mm() const {
  std::uint16_t best = 0xFFFF;
  const hal::millis now = clock_->now_ms();
  for (std::uint8_t d = 0; d < max_channels; ++d) {
    if ((config_.front_mask & (1u << d)) == 0 || !usable_[d]) continue;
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

result<hal::sonar_reading> safety_reflex::sonar_tap::do_read(std::uint8_t channel) {
  const result<hal::sonar_reading> rd = r_->real_sonar_->read(channel);
  if (rd.ok() && channel < max_channels) {
    const hal::sonar_reading& v = rd.value();
    // The reading was taken age_ms before now: remember when, so front_mm() ages it.
    r_->usable_[channel] = v.valid && v.age_ms <= r_->config_.max_age_ms;
    r_->range_mm_[channel] = v.range_mm;
    r_->read_at_[channel] = static_cast<hal::millis>(r_->clock_->now_ms() - v.age_ms);
  }
  return rd;
}

result<hal::bump_state> safety_reflex::bump_tap::do_read() {
  const result<hal::bump_state> b = r_->real_bump_->read();
  if (b.ok() && b.value().any()) {
    r_->bump_seen_ = true;
    r_->bump_at_ = r_->clock_->now_ms();
    ++r_->counters_.bump_reads;
  }
  return b;
}

status safety_reflex::motor_gate::do_set_velocity(hal::velocity cmd) {
  ++r_->counters_.commands;
  if (cmd.v_mm_s > 0 && r_->blocking()) {
    ++r_->counters_.overrides;
    cmd = r_->config_.replace_with_backward ? profile().backward : r_->config_.replacement;
  }
  return r_->real_motor_->set_velocity(cmd);
}

status safety_reflex::motor_gate::do_stop() { return r_->real_motor_->stop(); }

}  // namespace rprime::control
