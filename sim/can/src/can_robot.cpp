#include "rprime/sim/can_robot.hpp"

namespace rprime::sim {
namespace {

void inc(std::uint32_t& c) {
  if (c != 0xFFFFFFFFu) ++c;
}

std::uint16_t low16(std::uint32_t v) { return static_cast<std::uint16_t>(v & 0xFFFFu); }

// 0.01 deg/s to deg/s, rounded half away from zero.
std::int16_t cdeg_to_deg(std::int16_t c) {
  const int r = (c >= 0 ? c + 50 : c - 50) / 100;
  return static_cast<std::int16_t>(r);
}

}  // namespace

can_robot::can_robot(simulator& sim, hal::can_port& port, const hal::clock& clock, const can_robot_config& cfg)
    : sim_(&sim),
      port_(&port),
      clock_(&clock),
      cfg_(cfg),
      dt_ms_(cfg.sim_dt_ms != 0 ? cfg.sim_dt_ms : sim.robot().control_period_ms) {
  if (cfg_.period_ms == 0) cfg_.period_ms = 1;
}

core::status can_robot::start() {
  const hal::millis now = clock_->now_ms();
  scan_ = sim_->sense();
  last_motor_ms_ = now;
  next_cycle_ms_ = now + cfg_.period_ms;
  answered_ = false;
  return publish();
}

core::status can_robot::send(const core::result<hal::can_frame>& f) {
  if (!f.ok()) return f.error();
  const core::status s = port_->send(f.value());
  if (s != core::status::ok) inc(stats_.tx_failures);
  return s;
}

core::status can_robot::publish() {
  core::status first = core::status::ok;
  auto keep = [&first](core::status s) {
    if (first == core::status::ok) first = s;
  };
  for (std::uint8_t part = 0; part < can::sonar_frame_count; ++part) {
    can::sonar_msg m;
    m.part = part;
    m.cycle = cycle_;
    for (std::uint8_t i = 0; i < m.count(); ++i) {
      const auto disc = static_cast<std::uint8_t>(m.first_disc() + i);
      const bool present = disc < scan_.count;
      m.range_mm[i] = present ? scan_.range_mm[disc] : 0;
      if (present && scan_.valid(disc)) {
        // The wire carries the DBC's physical range; a world's sonar model may reach further.
        if (m.range_mm[i] < can::sonar_min_mm) m.range_mm[i] = can::sonar_min_mm;
        if (m.range_mm[i] > can::sonar_max_mm) m.range_mm[i] = can::sonar_max_mm;
        m.valid_bits = static_cast<std::uint8_t>(m.valid_bits | (1u << i));
      }
    }
    keep(send(can::encode(m)));
  }
  can::bump_msg b;
  b.cycle = cycle_;
  const hal::bump_state contact = sim_->bump_state();
  b.bump_left = contact.left;
  b.bump_right = contact.right;
  keep(send(can::encode(b)));

  can::status_msg s;
  s.seq = status_seq_++;
  s.state = static_cast<std::uint8_t>(state_);
  s.rx_errors = low16(stats_.rx.rejected());
  s.bus_errors = low16(stats_.rx.error_frames);
  s.events = low16(stats_.watchdog_stops);
  keep(send(can::encode_robot_status(s)));
  inc(stats_.cycles);
  return first;
}

void can_robot::handle(const hal::can_frame& f, hal::millis now) {
  inc(stats_.rx.frames);
  const core::result<can::message> r = can::decode(f);
  if (!r.ok()) {
    stats_.rx.count_error(r.error(), f);
    return;
  }
  const can::message& m = r.value();
  switch (m.k) {
    case can::kind::motor_cmd:
      if (m.motor.mode == can::motor_mode::action) {
        sim_->command(static_cast<core::action>(m.motor.action));
      } else {
        sim_->command(hal::velocity{m.motor.v_mm_s, cdeg_to_deg(m.motor.omega_cdeg_s)});
      }
      last_motor_ms_ = now;
      state_ = can::robot_state::driving;
      inc(stats_.motor_frames);
      if (m.motor.cycle == cycle_) answered_ = true;
      break;
    case can::kind::stop:
      sim_->command(hal::velocity{0, 0});
      state_ = can::robot_state::stopped;
      inc(stats_.stop_frames);
      break;
    case can::kind::controller_status:
      controller_status_ = m.status;
      inc(stats_.controller_status);
      break;
    default:  // a robot's frame (another robot on the bus?): not for us
      inc(stats_.rx.unknown_id);
      break;
  }
}

void can_robot::watchdog(hal::millis now) {
  if (state_ == can::robot_state::driving && hal::elapsed_ms(last_motor_ms_, now) >= cfg_.watchdog_ms) {
    sim_->command(hal::velocity{0, 0});
    state_ = can::robot_state::watchdog_stop;
    inc(stats_.watchdog_stops);
  }
}

core::status can_robot::poll(hal::millis timeout_ms) {
  core::status out = core::status::ok;
  const core::result<std::size_t> got = port_->poll(rx_, timeout_ms);
  if (!got.ok()) {
    inc(stats_.port_errors);
    out = got.error();
  }
  const hal::millis now = clock_->now_ms();
  hal::can_frame f;
  while (rx_.pop(f)) handle(f, now);
  watchdog(now);
  return out;
}

bool can_robot::cycle_due() const {
  if (cfg_.pacing == can_pacing::lockstep && answered_) return true;
  return hal::reached(clock_->now_ms(), next_cycle_ms_);
}

core::status can_robot::step_and_publish() {
  const step_info info = sim_->advance(dt_ms_);
  if (info.blocked) inc(stats_.collisions);
  scan_ = sim_->sense();
  ++cycle_;
  answered_ = false;
  const hal::millis now = clock_->now_ms();
  if (cfg_.pacing == can_pacing::lockstep) {
    next_cycle_ms_ = now + cfg_.period_ms;
  } else {
    next_cycle_ms_ += cfg_.period_ms;
    if (hal::reached(now, next_cycle_ms_)) next_cycle_ms_ = now + cfg_.period_ms;  // fell behind: resync
  }
  return publish();
}

core::status can_robot::run(hal::millis max_wait_ms) {
  const hal::millis start = clock_->now_ms();
  for (;;) {
    if (cycle_due()) {
      const core::status rx = poll(0);  // execute what came in up to the cycle edge first
      const core::status tx = step_and_publish();
      return rx != core::status::ok ? rx : tx;
    }
    const hal::millis now = clock_->now_ms();
    const hal::millis waited = hal::elapsed_ms(start, now);
    if (waited >= max_wait_ms) return core::status::timeout;
    hal::millis wait = max_wait_ms - waited;
    const hal::millis to_cycle = hal::elapsed_ms(now, next_cycle_ms_);  // not yet reached: < 2^31
    if (to_cycle < wait) wait = to_cycle;
    if (state_ == can::robot_state::driving) {
      const hal::millis since = hal::elapsed_ms(last_motor_ms_, now);
      const hal::millis to_dog = since >= cfg_.watchdog_ms ? 0 : cfg_.watchdog_ms - since;
      if (to_dog < wait) wait = to_dog;
    }
    const std::uint32_t frames = stats_.rx.frames;
    const core::status s = poll(wait);
    if (s != core::status::ok) return s;
    // A port that cannot wait (a fake) with a clock that did not move: the
    // answer cannot change by looping.
    if (stats_.rx.frames == frames && clock_->now_ms() == now && !cycle_due()) return core::status::timeout;
  }
}

}  // namespace rprime::sim
