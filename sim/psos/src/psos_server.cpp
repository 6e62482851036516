#include "rprime/sim/psos_server.hpp"

#include <algorithm>
#include <cmath>

#include "rprime/psos/commands.hpp"

namespace rprime::sim {
namespace {

using psos::command;
constexpr double k_pi = 3.14159265358979323846;
double dist_conv(const psos::robot_profile& p) { return static_cast<double>(p.dist_conv_e6) / 1e6; }    // mm per unit
double vel_conv(const psos::robot_profile& p) { return static_cast<double>(p.vel_conv_e6) / 1e6; }      // mm/s per unit
double range_conv(const psos::robot_profile& p) { return static_cast<double>(p.range_conv_e6) / 1e6; }  // mm per unit

// P2OS Flags word (psos-protocol.md §4, item 9): bit 0 motors enabled.
constexpr std::uint16_t flag_motors = 0x0001;
// The fields a P2OS SIP carries after Digout here: battery x 10 (u16),
// charge state (u8), rotational velocity (s16), fault flags (u16).
// UNCONFIRMED: the exact trailer of a real ARCOS (AMRISim sends 11 bytes);
// clients ignore what they do not use, as ARIA reads fields only if present.
constexpr std::uint8_t p2os_trailer_len = 7;

std::int16_t clamp_to(std::int32_t v, std::int16_t limit) {
  return static_cast<std::int16_t>(std::clamp<std::int32_t>(v, -limit, limit));
}

double wrap_deg(double d) {
  d = std::fmod(d, 360.0);
  if (d > 180.0) d -= 360.0;
  if (d <= -180.0) d += 360.0;
  return d;
}

std::uint16_t wrap15(double units) {
  const auto u = static_cast<std::int64_t>(std::llround(units));
  return static_cast<std::uint16_t>(((u % 32768) + 32768) % 32768);
}

std::int16_t to_s16(double x) {
  return static_cast<std::int16_t>(std::clamp(std::lround(x), -32768L, 32767L));
}

}  // namespace

psos_server::psos_server(hal::byte_stream& stream, simulator& sim, const hal::clock& clock, psos_server_config cfg)
    : stream_(stream), sim_(sim), clock_(clock), cfg_(std::move(cfg)) {
  const hal::millis now = clock_.now_ms();
  last_rx_ms_ = last_advance_ms_ = next_sip_ms_ = last_step_ms_ = now;
  if (cfg_.readings_per_sip == 0) cfg_.readings_per_sip = 1;
  if (cfg_.sip_period_ms == 0) cfg_.sip_period_ms = 1;
  if (cfg_.max_substep_ms == 0) cfg_.max_substep_ms = 1;
  if (cfg_.profile == nullptr) cfg_.profile = &psos::pioneer1;
  p2os_ = cfg_.profile->layouts == psos::layout_p2os;
  motors_enabled_ = !p2os_ && !cfg_.motors_locked_off;
}

void psos_server::client_gone() {
  if (state_ == psos_server_state::open) ++stats_.client_gone_stops;
  reset_session();
}

bool psos_server::take_hangup() {
  const bool h = hangup_;
  hangup_ = false;
  return h;
}

void psos_server::reset_session() {
  stop_motion();
  if (p2os_) motors_enabled_ = false;
  state_ = psos_server_state::wait;
  expect_sync_ = 0;
  parser_.reset();
  tx_head_ = tx_len_ = 0;
}

void psos_server::stop_motion() {
  v_ = w_ = 0;
  heading_mode_ = false;
  sim_.command(hal::velocity{0, 0});
}

void psos_server::set_origin() { origin_ = sim_.get_pose(); }

double psos_server::odo_heading_deg() const {
  return wrap_deg((sim_.get_pose().theta_rad - origin_.theta_rad) * 180.0 / k_pi);
}

void psos_server::open_session(hal::millis now) {
  state_ = psos_server_state::open;
  ++stats_.opens;
  max_v_ = std::min<std::int16_t>(cfg_.profile->max_vel_mm_s, sim_.robot().max_speed_mm_s);
  max_w_ = std::min<std::int16_t>(cfg_.profile->max_rot_deg_s, sim_.robot().max_turn_deg_s);
  stop_motion();
  watchdog_stopped_ = false;
  set_origin();
  order_len_ = static_cast<std::uint8_t>(std::min<std::size_t>(sim_.robot().sonars.size(), order_.size()));
  for (std::uint8_t i = 0; i < order_len_; ++i) order_[i] = i;
  order_pos_ = 0;
  next_sip_ms_ = now;
  last_step_ms_ = now;
  motion_since_sip_ = false;
  first_sip_ = true;
  sip_unanswered_ = false;
}

void psos_server::send(const psos::frame& f) {
  if (tx_head_ > 0 && tx_len_ + f.size() > tx_.size()) {
    std::copy(tx_.begin() + static_cast<std::ptrdiff_t>(tx_head_), tx_.begin() + static_cast<std::ptrdiff_t>(tx_len_), tx_.begin());
    tx_len_ -= tx_head_;
    tx_head_ = 0;
  }
  if (tx_len_ + f.size() > tx_.size()) {
    ++stats_.tx_dropped;
    return;
  }
  std::copy(f.data(), f.data() + f.size(), tx_.begin() + static_cast<std::ptrdiff_t>(tx_len_));
  tx_len_ += f.size();
  flush();
}

void psos_server::flush() {
  while (tx_head_ < tx_len_) {
    const auto w = stream_.write(tx_.data() + tx_head_, tx_len_ - tx_head_);
    if (!w.ok()) {  // the peer is gone: nothing to deliver
      tx_head_ = tx_len_ = 0;
      return;
    }
    if (w.value() == 0) return;
    tx_head_ += w.value();
  }
  tx_head_ = tx_len_ = 0;
}

void psos_server::on_wait_packet(const psos::packet_view& p, hal::millis now) {
  switch (p.type) {
    case 0:  // SYNC0, at any point of the handshake
      send(psos::encode(command::pulse));
      ++stats_.syncs;
      expect_sync_ = 1;
      return;
    case 1:
      if (expect_sync_ == 1) {
        send(psos::encode(command::open));
        ++stats_.syncs;
        expect_sync_ = 2;
      } else if (expect_sync_ == 3) {
        open_session(now);  // OPEN, with or without its argument
      } else {
        ++stats_.sync_restarts;
        expect_sync_ = 0;
      }
      return;
    case 2:
      if (expect_sync_ == 2) {
        std::uint8_t d[psos::max_data];
        std::size_t k = 0;
        for (const std::string* s : {&cfg_.name, &cfg_.robot_class, &cfg_.subclass}) {
          for (const char c : *s) {
            if (k + 4 < sizeof d) d[k++] = static_cast<std::uint8_t>(c);
          }
          d[k++] = 0;
        }
        send(psos::frame::make(2, d, k).value());
        ++stats_.syncs;
        expect_sync_ = 3;
      } else if (expect_sync_ != 3) {  // a CLOSE while synced but not open is harmless
        ++stats_.sync_restarts;
        expect_sync_ = 0;
      }
      return;
    default:
      ++stats_.ignored;
      return;
  }
}

void psos_server::on_open_packet(const psos::packet_view& p, hal::millis now) {
  const auto int_arg = [&](std::int32_t& out) {
    const auto r = psos::decode_int_arg(p);
    if (!r.ok()) {
      ++stats_.bad_args;
      return false;
    }
    out = r.value();
    return true;
  };
  // `ends_cycle`: in lock-step, the command completes the client's command
  // for this cycle (RVEL after its VEL, VEL2, HEAD, DHEAD); a VEL alone
  // waits for its RVEL (or the idle rule).
  const auto motion = [&](bool ends_cycle = true) {
    ++stats_.motion_commands;
    watchdog_stopped_ = false;
    if (!ends_cycle) return;
    motion_since_sip_ = true;
    if (sip_unanswered_) {
      sip_unanswered_ = false;
      const hal::millis lat = hal::elapsed_ms(sip_sent_ms_, now);
      ++stats_.answered_sips;
      stats_.latency_ms_sum += lat;
      if (lat > stats_.latency_ms_max) stats_.latency_ms_max = lat;
    }
  };
  std::int32_t a = 0;
  switch (static_cast<command>(p.type)) {
    case command::pulse:
    case command::open:
      return;  // feeds the watchdog only
    case command::close:
      ++stats_.closes;
      stop_motion();
      state_ = psos_server_state::wait;
      expect_sync_ = 0;
      if (p2os_) {
        motors_enabled_ = false;
        hangup_ = true;  // MobileSim: "Got CLOSE command, closing connection."
        ++stats_.hangups;
      }
      return;
    case command::enable:
      if (!p2os_) break;  // PSOS has no ENABLE: accepted and ignored
      if (!int_arg(a)) return;
      ++stats_.enables;
      motors_enabled_ = a != 0 && !cfg_.motors_locked_off;
      if (!motors_enabled_) stop_motion();
      break;
    case command::vel:
      if (!int_arg(a)) return;
      v_ = clamp_to(a, max_v_);
      motion(false);
      break;
    case command::rvel:
      if (!int_arg(a)) return;
      w_ = clamp_to(a, max_w_);
      heading_mode_ = false;
      motion();
      break;
    case command::head:
      if (!int_arg(a)) return;
      heading_target_deg_ = wrap_deg(a);
      heading_mode_ = true;
      motion();
      break;
    case command::dhead:
      if (!int_arg(a)) return;
      heading_target_deg_ = wrap_deg(odo_heading_deg() + a);
      heading_mode_ = true;
      motion();
      break;
    case command::vel2: {
      if (!int_arg(a)) return;
      const auto word = static_cast<std::uint16_t>(a);  // the 16-bit word, two's complement
      const double left = static_cast<std::int8_t>(word >> 8) * static_cast<double>(cfg_.profile->vel2_divisor);
      const double right = static_cast<std::int8_t>(word & 0xFF) * static_cast<double>(cfg_.profile->vel2_divisor);
      v_ = clamp_to(static_cast<std::int32_t>(std::lround((left + right) / 2.0)), max_v_);
      const double omega_rad = (right - left) / (2.0 * sim_.robot().wheel_offset_mm);
      w_ = clamp_to(static_cast<std::int32_t>(std::lround(omega_rad * 180.0 / k_pi)), max_w_);
      heading_mode_ = false;
      motion();
      break;
    }
    case command::seto:
      set_origin();
      return;
    case command::setv:
      if (!int_arg(a)) return;
      max_v_ = static_cast<std::int16_t>(std::clamp<std::int32_t>(a, 0, std::min<std::int16_t>(cfg_.profile->max_vel_mm_s, sim_.robot().max_speed_mm_s)));
      v_ = clamp_to(v_, max_v_);
      break;
    case command::setrv:
      if (!int_arg(a)) return;
      max_w_ = static_cast<std::int16_t>(std::clamp<std::int32_t>(a, 0, std::min<std::int16_t>(cfg_.profile->max_rot_deg_s, sim_.robot().max_turn_deg_s)));
      w_ = clamp_to(w_, max_w_);
      break;
    case command::polling: {
      const std::uint8_t* s = nullptr;
      std::size_t n = 0;
      if (psos::decode_string_arg(p, s, n) != core::status::ok) {
        ++stats_.bad_args;
        return;
      }
      // UNCONFIRMED: whether PSOS disc numbers start at 0 or 1 (§3). A
      // string holding a 0 is read as 0-based, otherwise as 1-based
      // (ARCOS). Entries naming no disc are skipped.
      const bool zero_based = std::find(s, s + n, std::uint8_t{0}) != s + n;
      const std::size_t discs = sim_.robot().sonars.size();
      std::uint8_t len = 0;
      for (std::size_t i = 0; i < n && len < order_.size(); ++i) {
        const int d = zero_based ? s[i] : s[i] - 1;
        if (d >= 0 && static_cast<std::size_t>(d) < discs) order_[len++] = static_cast<std::uint8_t>(d);
      }
      order_len_ = len;  // 0: sonar off
      order_pos_ = 0;
      return;
    }
    default:
      break;
  }
  if (p.type == static_cast<std::uint8_t>(command::enable) && p2os_) {
    apply_command();
    return;
  }
  switch (static_cast<command>(p.type)) {
    case command::vel:
    case command::rvel:
    case command::head:
    case command::dhead:
    case command::vel2:
    case command::setv:
    case command::setrv:
      apply_command();
      return;
    default:
      ++stats_.ignored;  // SAY, DIGOUT, PTUPOS, TTY2, ENABLE (PSOS), CONFIG, 62, ...
      return;
  }
}

void psos_server::apply_command() {
  if (watchdog_stopped_) return;
  if (!motors_enabled_) {
    sim_.command(hal::velocity{0, 0});  // the setpoints wait for ENABLE 1
    return;
  }
  sim_.command(hal::velocity{v_, w_});
}

void psos_server::on_packet(const psos::packet_view& p, hal::millis now) {
  ++stats_.packets;
  last_rx_ms_ = now;
  if (state_ == psos_server_state::wait) {
    on_wait_packet(p, now);
  } else {
    on_open_packet(p, now);
  }
}

void psos_server::advance(hal::millis dt) {
  while (dt > 0) {
    const hal::millis step = std::min(dt, cfg_.max_substep_ms);
    if (heading_mode_ && !watchdog_stopped_ && state_ == psos_server_state::open) {
      const double err = wrap_deg(heading_target_deg_ - odo_heading_deg());
      if (std::fabs(err) < 1.0) {
        w_ = 0;
        heading_mode_ = false;
      } else {
        w_ = clamp_to(static_cast<std::int32_t>(std::lround(err * 3.0)), max_w_);  // P servo, 3 deg/s per deg
        if (w_ == 0) w_ = err > 0 ? 1 : -1;
      }
      sim_.command(hal::velocity{v_, w_});
    }
    sim_.advance(step);
    dt -= step;
  }
}

void psos_server::send_sip() {
  psos::sip_raw s;
  const hal::velocity sp = sim_.commanded();
  const wheel_speeds wh = sim_.wheels();
  s.type = (sp.v_mm_s != 0 || sp.omega_deg_s != 0 || wh.left_mm_s != 0.0 || wh.right_mm_s != 0.0) ? psos::sip_moving
                                                                                                    : psos::sip_stopped;
  const pose now = sim_.get_pose();
  const double dx = now.x_mm - origin_.x_mm;
  const double dy = now.y_mm - origin_.y_mm;
  const double c = std::cos(origin_.theta_rad);
  const double sn = std::sin(origin_.theta_rad);
  const psos::robot_profile& prof = *cfg_.profile;
  s.x = wrap15((c * dx + sn * dy) / dist_conv(prof));
  s.y = wrap15((-sn * dx + c * dy) / dist_conv(prof));
  const double th = std::fmod(now.theta_rad - origin_.theta_rad + 4 * k_pi, 2 * k_pi);
  s.th = static_cast<std::int16_t>(std::lround(th / (2 * k_pi) * prof.heading_units) % prof.heading_units);
  s.left = to_s16(wh.left_mm_s / vel_conv(prof));
  s.right = to_s16(wh.right_mm_s / vel_conv(prof));
  s.battery_dv = cfg_.battery_dv;
  const hal::bump_state b = sim_.bump_state();
  s.stall = static_cast<std::uint16_t>((b.left ? 0x0001 : 0) | (b.right ? 0x0100 : 0));
  s.control = static_cast<std::int16_t>(std::lround(wrap_deg(heading_target_deg_) / 360.0 * prof.heading_units));
  // PSOS: the PTU pulse width, 0 with no PTUPOS (UNCONFIRMED: what a real
  // PSOS reports in PTU and Say, §6; ARIA reads bit 0 as "motors enabled").
  // P2OS: the Flags word.
  s.ptu = p2os_ && motors_enabled_ ? flag_motors : 0;
  s.say = 0;
  if (p2os_) {
    s.trailer_len = p2os_trailer_len;
    const auto batt = static_cast<std::uint16_t>(cfg_.battery_dv * 10u);  // 0.01 V
    s.trailer[0] = static_cast<std::uint8_t>(batt & 0xFF);
    s.trailer[1] = static_cast<std::uint8_t>(batt >> 8);
    const auto rot = static_cast<std::uint16_t>(to_s16(sim_.commanded().omega_deg_s * 10.0));
    s.trailer[3] = static_cast<std::uint8_t>(rot & 0xFF);
    s.trailer[4] = static_cast<std::uint8_t>(rot >> 8);
  }
  if (order_len_ > 0) {
    const sonar_scan scan = sim_.sense();
    // A P2OS model reports every disc each cycle (as MobileSim does).
    const std::uint8_t per_sip = p2os_ ? order_len_ : cfg_.readings_per_sip;
    const std::uint8_t n = std::min<std::uint8_t>(per_sip, order_len_);
    for (std::uint8_t i = 0; i < n; ++i) {
      const std::uint8_t disc = order_[order_pos_];
      order_pos_ = static_cast<std::uint8_t>((order_pos_ + 1) % order_len_);
      const double raw = scan.range_mm[disc] / range_conv(prof);
      s.readings[s.reading_count++] = {disc, static_cast<std::uint16_t>(std::min(std::lround(raw), 0xFFFFL))};
    }
  }
  send(psos::encode_sip(s).value());
  ++stats_.sips;
  sip_unanswered_ = true;
  sip_sent_ms_ = clock_.now_ms();
  motion_since_sip_ = false;
}

void psos_server::poll() {
  std::uint8_t buf[256];
  for (int chunk = 0; chunk < 16; ++chunk) {
    const auto r = stream_.read(buf, sizeof buf);
    if (!r.ok() || r.value() == 0) break;
    const hal::millis now = clock_.now_ms();
    for (std::size_t i = 0; i < r.value(); ++i) {
      if (parser_.feed(buf[i])) on_packet(parser_.packet(), now);
      while (parser_.next()) on_packet(parser_.packet(), now);
    }
    if (r.value() < sizeof buf) break;
  }
  const hal::millis now = clock_.now_ms();

  if (state_ == psos_server_state::open && !watchdog_stopped_ &&
      hal::elapsed_ms(last_rx_ms_, now) >= cfg_.watchdog_ms) {
    ++stats_.watchdog_stops;
    watchdog_stopped_ = true;
    v_ = w_ = 0;
    heading_mode_ = false;
    sim_.command(hal::velocity{0, 0});
  }

  if (cfg_.lockstep) {
    if (state_ == psos_server_state::open && first_sip_) {
      first_sip_ = false;
      last_step_ms_ = now;
      send_sip();
    } else if (state_ == psos_server_state::open &&
        (motion_since_sip_ || hal::elapsed_ms(last_step_ms_, now) >= cfg_.lockstep_idle_ms)) {
      if (!motion_since_sip_) ++stats_.idle_steps;
      advance(cfg_.sip_period_ms);
      ++stats_.steps;
      last_step_ms_ = now;
      send_sip();
    }
    last_advance_ms_ = now;
  } else {
    advance(hal::elapsed_ms(last_advance_ms_, now));
    last_advance_ms_ = now;
    if (state_ == psos_server_state::open && hal::reached(now, next_sip_ms_)) {
      send_sip();
      next_sip_ms_ += cfg_.sip_period_ms;
      if (hal::reached(now, next_sip_ms_)) next_sip_ms_ = now + cfg_.sip_period_ms;  // fell behind
    }
  }
  flush();
}

}  // namespace rprime::sim
