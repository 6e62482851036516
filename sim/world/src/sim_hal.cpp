#include "rprime/sim/sim_hal.hpp"

namespace rprime::sim {

sim_hal::sim_hal(simulator& sim) : sim_(&sim) { rescan(); }

step_info sim_hal::tick() { return tick(sim_->robot().control_period_ms); }

step_info sim_hal::tick(hal::millis dt) {
  const step_info info = sim_->advance(dt);
  rescan();
  return info;
}

void sim_hal::rescan() { scan_ = sim_->sense(); }

hal::poll_result sim_hal::do_poll() {
  hal::poll_result r;
  r.link_lost = link_down_ && !reported_down_;
  r.connected = !link_down_ && reported_down_;
  reported_down_ = link_down_;
  (void)tick();
  r.new_cycle = true;
  return r;
}

core::status sim_hal::do_close(hal::millis flush_ms) {
  (void)flush_ms;  // nothing is queued in-process
  return motor_.stop();
}

std::uint8_t sim_hal::sonar_impl::do_channel_count() const { return h_->scan_.count; }

core::result<hal::sonar_reading> sim_hal::sonar_impl::do_read(std::uint8_t channel) {
  if (h_->link_down_) return core::status::link_down;
  const sonar_scan& s = h_->scan_;
  return hal::sonar_reading{s.range_mm[channel], s.valid(channel),
                            hal::elapsed_ms(s.taken_ms, h_->sim_->clock_ms())};
}

core::status sim_hal::motor_impl::do_set_velocity(hal::velocity cmd) {
  if (h_->link_down_) return core::status::link_down;
  h_->sim_->command(cmd);
  ++h_->commands_;
  return core::status::ok;
}

core::status sim_hal::motor_impl::do_stop() {
  h_->sim_->command(hal::velocity{});
  ++h_->stops_;
  return h_->link_down_ ? core::status::link_down : core::status::ok;
}

core::result<hal::bump_state> sim_hal::bump_impl::do_read() {
  if (h_->link_down_) return core::status::link_down;
  return h_->sim_->bump_state();
}

hal::millis sim_hal::clock_impl::do_now_ms() const { return h_->sim_->clock_ms(); }

}  // namespace rprime::sim
