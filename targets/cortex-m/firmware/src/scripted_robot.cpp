#include "rprime/firmware/scripted_robot.hpp"

#include "rprime/psos/commands.hpp"
#include "rprime/psos/packet.hpp"
#include "rprime/psos/sip.hpp"

namespace rprime::firmware {
namespace {

constexpr std::int32_t room_w_mm = 3000;
constexpr std::int32_t room_h_mm = 2000;
constexpr std::int32_t body_radius_mm = 220;  // stall when a wall is closer than this ahead
constexpr hal::millis sip_period_ms = 100;
constexpr std::int32_t disc_deg[7] = {90, 30, 15, 0, -15, -30, -90};

// sin(15° · i) × 4096 for i = 0..6 (0..90°).
constexpr std::int32_t sin15[7] = {0, 1060, 2048, 2896, 3547, 3956, 4096};

// sin and cos of `deg` (any integer), snapped to 15° steps, × 4096.
void sincos(std::int32_t deg, std::int32_t& s, std::int32_t& c) {
  std::int32_t step = ((deg % 360) + 360) % 360;
  step = (step + 7) / 15 % 24;  // nearest 15° step, 0..23
  auto sin_step = [](std::int32_t k) {
    k %= 24;
    if (k < 6) return sin15[k];
    if (k < 12) return sin15[12 - k];
    if (k < 18) return -sin15[k - 12];
    return -sin15[24 - k];
  };
  s = sin_step(step);
  c = sin_step(step + 6);
}

std::int32_t arg_of(const psos::packet_view& p) {
  if (p.size < 3) return 0;
  const std::int32_t mag = psos::get_u16(p.data + 1);
  if (p.data[0] == psos::arg_int_neg) return -mag;
  return p.data[0] == psos::arg_int_pos ? mag : 0;
}

}  // namespace

core::result<std::size_t> scripted_robot::do_write(const std::uint8_t* data, std::size_t n) {
  advance_to(clock_.now_ms());
  for (std::size_t i = 0; i < n; ++i) feed(data[i]);
  return n;
}

void scripted_robot::feed(std::uint8_t b) {
  switch (rx_state_) {
    case rx_state::hunt0:
      if (b == psos::header0) {
        rx_state_ = rx_state::hunt1;
      } else {
        ++rx_.junk_bytes;
      }
      return;
    case rx_state::hunt1:
      if (b == psos::header1) {
        rx_state_ = rx_state::count;
      } else {
        ++rx_.junk_bytes;
        rx_state_ = b == psos::header0 ? rx_state::hunt1 : rx_state::hunt0;
      }
      return;
    case rx_state::count:
      if (b < psos::min_count || b > max_packet) {
        ++rx_.bad_count;
        rx_state_ = rx_state::hunt0;
        return;
      }
      rx_count_ = b;
      rx_got_ = 0;
      rx_state_ = rx_state::body;
      return;
    case rx_state::body:
      rx_buf_[rx_got_++] = b;
      if (rx_got_ < rx_count_) return;
      rx_state_ = rx_state::hunt0;
      const std::size_t body = rx_count_ - 2;
      const auto sum = static_cast<std::uint16_t>((rx_buf_[body] << 8) | rx_buf_[body + 1]);
      if (psos::checksum(rx_buf_, body) != sum) {
        ++rx_.bad_checksum;
        return;
      }
      ++rx_.packets;
      on_packet({rx_buf_[0], rx_buf_ + 1, body - 1});
      return;
  }
}

core::result<std::size_t> scripted_robot::do_read(std::uint8_t* buf, std::size_t n) {
  advance_to(clock_.now_ms());
  std::size_t k = 0;
  while (k < n && out_head_ < out_len_) buf[k++] = out_[out_head_++];
  if (out_head_ == out_len_) out_head_ = out_len_ = 0;
  return k;
}

void scripted_robot::reply(std::uint8_t type, const std::uint8_t* data, std::size_t n) {
  const auto f = psos::frame::make(type, data, n);
  if (f.ok()) send(f.value());
}

void scripted_robot::send(const psos::frame& f) {
  if (out_len_ + f.size() > sizeof out_) {
    ++stats_.rx_overflows;
    return;
  }
  for (std::size_t i = 0; i < f.size(); ++i) out_[out_len_++] = f.data()[i];
}

void scripted_robot::on_packet(const psos::packet_view& p) {
  ++stats_.commands;
  const auto cmd = static_cast<psos::command>(p.type);
  if (state_ != state::open) {
    // Handshake: echo SYNC0/SYNC1, identify on SYNC2, OPEN starts SIPs;
    // anything out of order restarts at SYNC0 (psos-protocol.md §6).
    if (cmd == psos::sync0) {
      reply(0, nullptr, 0);
      state_ = state::wait1;
    } else if (cmd == psos::sync1 && state_ == state::wait1) {
      reply(1, nullptr, 0);
      state_ = state::wait2;
    } else if (cmd == psos::sync2 && state_ == state::wait2) {
      static const char id[] = "rprime-script\0Pioneer\0psos1m";
      reply(2, reinterpret_cast<const std::uint8_t*>(id), sizeof id);
      state_ = state::synced;
    } else if (cmd == psos::command::open && state_ == state::synced) {
      state_ = state::open;
      next_sip_ms_ = clock_.now_ms() + sip_period_ms;
    } else {
      state_ = state::wait0;
    }
    return;
  }
  switch (cmd) {
    case psos::command::pulse: ++stats_.pulses; break;
    case psos::command::close:
      state_ = state::wait0;
      cmd_v_ = cmd_w_ = 0;
      break;
    case psos::command::vel:
      ++stats_.vel_commands;
      cmd_v_ = static_cast<std::int16_t>(arg_of(p));
      break;
    case psos::command::rvel:
      ++stats_.rvel_commands;
      cmd_w_ = static_cast<std::int16_t>(arg_of(p));
      break;
    default: ++stats_.unknown_commands; break;
  }
}

void scripted_robot::advance_to(hal::millis now) {
  if (!clock_started_) {
    last_ms_ = now;
    clock_started_ = true;
  }
  while (state_ == state::open && hal::reached(now, next_sip_ms_)) {
    step_world(hal::elapsed_ms(last_ms_, next_sip_ms_));
    last_ms_ = next_sip_ms_;
    next_sip_ms_ += sip_period_ms;
    send_sip();
  }
  if (state_ != state::open) last_ms_ = now;
}

std::int32_t scripted_robot::ray_mm(std::int32_t angle_deg) const {
  std::int32_t s = 0;
  std::int32_t c = 0;
  sincos(heading_deg() + angle_deg, s, c);
  const std::int32_t x = x_mm();
  const std::int32_t y = y_mm();
  std::int32_t best = 5000;
  if (c > 0) best = (room_w_mm - x) * 4096 / c < best ? (room_w_mm - x) * 4096 / c : best;
  if (c < 0) best = x * 4096 / -c < best ? x * 4096 / -c : best;
  if (s > 0) best = (room_h_mm - y) * 4096 / s < best ? (room_h_mm - y) * 4096 / s : best;
  if (s < 0) best = y * 4096 / -s < best ? y * 4096 / -s : best;
  return best < 0 ? 0 : best;
}

void scripted_robot::step_world(hal::millis dt_ms) {
  const auto dt = static_cast<std::int32_t>(dt_ms);
  heading_mdeg_ = ((heading_mdeg_ + cmd_w_ * dt) % 360000 + 360000) % 360000;
  stalled_ = false;
  if (cmd_v_ != 0) {
    const std::int32_t ahead = ray_mm(cmd_v_ > 0 ? 0 : 180);
    if (ahead <= body_radius_mm) {
      stalled_ = true;  // pushing into a wall: the wheels stall, no motion
      return;
    }
    std::int32_t s = 0;
    std::int32_t c = 0;
    sincos(heading_deg(), s, c);
    const std::int32_t d_um = cmd_v_ * dt;  // mm/s × ms = µm
    x_um_ += d_um / 64 * c / 64;
    y_um_ += d_um / 64 * s / 64;
  }
}

void scripted_robot::send_sip() {
  // Raw units from the Pioneer 1 profile's factors (the ones the client
  // decodes with): mm / DistConv, heading units per turn, mm/s / VelConv,
  // mm / RangeConv. 64-bit: a factor x 10^6 times a few metres overflows 32 bits.
  const psos::robot_profile& p1 = psos::pioneer1;
  auto per = [](std::int64_t value, std::int64_t factor_e6) {
    return static_cast<std::int32_t>(value * 1000000 / factor_e6);
  };
  psos::sip_raw r;
  r.type = cmd_v_ != 0 || cmd_w_ != 0 ? psos::sip_moving : psos::sip_stopped;
  r.x = static_cast<std::uint16_t>(per(x_mm(), p1.dist_conv_e6));
  r.y = static_cast<std::uint16_t>(per(y_mm(), p1.dist_conv_e6));
  r.th = static_cast<std::int16_t>(heading_deg() * p1.heading_units / 360);
  // Wheel speeds R, L = v ± ω·b, b = 1 / DiffConv (300 mm on a P1), π ≈ 314 / 100.
  const std::int32_t spin = cmd_w_ * (1000000 / p1.diff_conv_e6) * 314 / 18000;  // ω (deg/s) → mm/s at b
  const std::int32_t v = stalled_ ? 0 : cmd_v_;
  r.left = static_cast<std::int16_t>(per(v - spin, p1.vel_conv_e6));
  r.right = static_cast<std::int16_t>(per(v + spin, p1.vel_conv_e6));
  r.battery_dv = 120;  // 12.0 V
  r.stall = stalled_ ? 0x0101u : 0u;  // both wheels' stall bits
  r.reading_count = 4;  // sonar readings in this SIP
  for (std::uint8_t i = 0; i < r.reading_count; ++i) {
    const std::uint8_t disc = next_disc_;
    next_disc_ = static_cast<std::uint8_t>((next_disc_ + 1) % 7);
    r.readings[i].disc = disc;
    r.readings[i].raw = static_cast<std::uint16_t>(per(ray_mm(disc_deg[disc]), p1.range_conv_e6));
  }
  const auto f = psos::encode_sip(r);
  if (!f.ok()) return;
  ++stats_.sips;
  if (stalled_) ++stats_.stall_sips;
  send(f.value());
}

}  // namespace rprime::firmware
