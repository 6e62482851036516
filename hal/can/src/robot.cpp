#include "rprime/can/robot.hpp"

namespace rprime::can {
namespace {

void inc(std::uint32_t& c) {
  if (c != 0xFFFFFFFFu) ++c;
}

std::int16_t clamp16(std::int16_t v, std::int16_t limit) {
  if (v > limit) return limit;
  if (v < -limit) return static_cast<std::int16_t>(-limit);
  return v;
}

std::uint16_t low16(std::uint32_t v) { return static_cast<std::uint16_t>(v & 0xFFFFu); }

}  // namespace

robot::robot(hal::can_port& port, const hal::clock& clock, const link_config& cfg)
    : port_(port),
      clock_(clock),
      cfg_(cfg),
      asm_(assembler_config{cfg.sensor_period_ms, assembler_config{}.stale_window}),
      next_status_ms_(clock.now_ms()) {}

void robot::handle(const hal::can_frame& f, hal::millis now) {
  inc(stats_.rx.frames);
  const core::result<message> r = decode(f);
  if (!r.ok()) {
    stats_.rx.count_error(r.error(), f);
    return;
  }
  const message& m = r.value();
  bool completed = false;
  switch (m.k) {
    case kind::sonar: completed = asm_.feed(m.sonar, now, stats_.rx); break;
    case kind::bump: completed = asm_.feed(m.bump, now, stats_.rx); break;
    case kind::robot_status:
      robot_status_ = m.status;
      inc(stats_.robot_status);
      break;
    default:  // a controller's frame (ours, or another controller's): not for us
      inc(stats_.rx.unknown_id);
      break;
  }
  if (completed) {
    inc(stats_.sensor_sets);
    set_ms_ = now;
    // The first set brings the link up; after a loss, only a run of fresh,
    // advancing cycles does.
    const std::uint32_t needed = stats_.link_losses == 0 ? 1u : cfg_.recover_sets;
    if (!up_ && asm_.run() >= needed) {
      up_ = true;
      inc(stats_.link_ups);
    }
  }
}

void robot::supervise(hal::millis now) {
  if (up_ && hal::elapsed_ms(set_ms_, now) >= cfg_.link_timeout_ms) {
    up_ = false;
    inc(stats_.link_losses);
    asm_.reset();
    (void)send_stop(stop_reason::link_lost);
    (void)send_frame(encode(velocity_command(0, 0, 0)));
  }
  if (hal::reached(now, next_status_ms_)) {
    // On schedule; a caller that fell more than a period behind restarts it.
    next_status_ms_ += cfg_.status_period_ms;
    if (hal::reached(now, next_status_ms_)) next_status_ms_ = now + cfg_.status_period_ms;
    status_msg s;
    s.seq = status_seq_++;
    s.state = static_cast<std::uint8_t>(up_ ? controller_state::link_up : controller_state::link_down);
    s.rx_errors = low16(stats_.rx.rejected() + stats_.rx.stale);
    s.bus_errors = low16(stats_.rx.error_frames);
    s.events = low16(stats_.link_losses);
    if (send_frame(encode_controller_status(s)) == core::status::ok) inc(stats_.status_frames);
  }
}

core::status robot::receive(hal::millis timeout_ms) {
  core::status result_status = core::status::ok;
  const core::result<std::size_t> got = port_.poll(rx_, timeout_ms);
  if (!got.ok()) {
    inc(stats_.port_errors);
    stats_.last_port_error = got.error();
    result_status = got.error();
  }
  const hal::millis now = clock_.now_ms();
  hal::can_frame f;
  while (rx_.pop(f)) handle(f, now);
  supervise(now);
  return result_status;
}

core::result<std::uint8_t> robot::wait_sensors(hal::millis timeout_ms) {
  const hal::millis start = clock_.now_ms();
  for (;;) {
    const hal::millis before_ms = clock_.now_ms();
    const hal::millis waited = hal::elapsed_ms(start, before_ms);
    const hal::millis left = waited >= timeout_ms ? 0 : timeout_ms - waited;
    // Never sleep past the supervision deadline, so a loss is seen on time.
    hal::millis slice = left;
    if (up_) {
      const hal::millis since = hal::elapsed_ms(set_ms_, before_ms);
      const hal::millis to_loss = since >= cfg_.link_timeout_ms ? 0 : cfg_.link_timeout_ms - since;
      if (to_loss < slice) slice = to_loss;
    }
    // ... nor past the heartbeat's due time, so it goes out on its period.
    const hal::millis to_status =
        hal::reached(before_ms, next_status_ms_) ? 0 : hal::elapsed_ms(before_ms, next_status_ms_);
    if (to_status < slice) slice = to_status;
    const std::uint32_t frames_before = stats_.rx.frames;
    const core::status s = receive(slice);
    if (stats_.sensor_sets != reported_sets_ && up_) {
      reported_sets_ = stats_.sensor_sets;
      return asm_.latest().cycle;
    }
    if (s != core::status::ok) return s;
    // Done when the time is up, or when nothing arrived and no time passed
    // (a port that cannot wait, e.g. a fake: looping would spin).
    const bool idle = slice > 0 && stats_.rx.frames == frames_before && clock_.now_ms() == before_ms;
    if (left == 0 || idle) return up_ ? core::status::timeout : core::status::link_down;
  }
}

hal::poll_result robot::do_poll() {
  const bool was_up = up_;
  (void)receive(0);
  hal::poll_result r;
  r.connected = !was_up && up_;
  r.link_lost = was_up && !up_;
  r.new_cycle = up_ && stats_.sensor_sets != reported_sets_;
  if (r.new_cycle) reported_sets_ = stats_.sensor_sets;
  return r;
}

core::status robot::do_close(hal::millis flush_ms) {
  (void)flush_ms;  // a frame is sent whole or not at all: nothing stays queued
  return send_stop(stop_reason::shutdown);
}

core::status robot::send_frame(const core::result<hal::can_frame>& f) {
  if (!f.ok()) return f.error();
  const core::status s = port_.send(f.value());
  if (s != core::status::ok) inc(stats_.tx_failures);
  return s;
}

core::status robot::send_stop(stop_reason why) {
  stop_msg m;
  m.reason = why;
  const core::status s = send_frame(encode(m));
  if (s == core::status::ok) inc(stats_.stop_frames);
  return s;
}

core::status robot::motor_set_velocity(hal::velocity cmd) {
  supervise(clock_.now_ms());
  if (!up_) return core::status::link_down;
  const std::int16_t v = clamp16(cmd.v_mm_s, cfg_.max_v_mm_s);
  const std::int16_t w = clamp16(cmd.omega_deg_s, cfg_.max_omega_deg_s);
  const core::status s = send_frame(encode(velocity_command(v, w, asm_.latest().cycle)));
  if (s == core::status::ok) inc(stats_.motor_frames);
  return s;
}

core::status robot::send_action(core::action a) {
  supervise(clock_.now_ms());
  if (!up_) return core::status::link_down;
  const core::status s = send_frame(encode(action_command(a, asm_.latest().cycle)));
  if (s == core::status::ok) inc(stats_.motor_frames);
  return s;
}

core::result<hal::sonar_reading> robot::sonar_read(std::uint8_t channel) {
  const hal::millis now = clock_.now_ms();
  supervise(now);
  if (!up_) return core::status::link_down;
  const sensor_set& s = asm_.latest();
  hal::sonar_reading r;
  r.range_mm = s.range_mm[channel];
  r.valid = ((s.valid_mask >> channel) & 1u) != 0;
  r.age_ms = hal::elapsed_ms(set_ms_, now);
  return r;
}

core::result<hal::bump_state> robot::bump_read() {
  supervise(clock_.now_ms());
  if (!up_) return core::status::link_down;
  return asm_.latest().bump_state();
}

}  // namespace rprime::can
