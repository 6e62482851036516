#include "rprime/sim/sim_hal.hpp"

namespace rprime::sim {

sim_hal::sim_hal(simulator& sim) : sim_(&sim), clock_(sim) { rescan(); }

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
  return motor_stop();
}

core::result<hal::sonar_reading> sim_hal::sonar_read(std::uint8_t channel) {
  if (link_down_) return core::status::link_down;
  return hal::sonar_reading{scan_.range_mm[channel], scan_.valid(channel),
                            hal::elapsed_ms(scan_.taken_ms, sim_->clock_ms())};
}

core::status sim_hal::motor_set_velocity(hal::velocity cmd) {
  if (link_down_) return core::status::link_down;
  sim_->command(cmd);
  ++commands_;
  return core::status::ok;
}

core::status sim_hal::motor_stop() {
  sim_->command(hal::velocity{});
  ++stops_;
  return link_down_ ? core::status::link_down : core::status::ok;
}

core::result<hal::bump_state> sim_hal::bump_read() {
  if (link_down_) return core::status::link_down;
  return sim_->bump_state();
}

}  // namespace rprime::sim
