#include "rprime/psos/client.hpp"

namespace rprime::psos {
namespace {

constexpr std::size_t read_chunk = 64;
constexpr int max_chunks_per_poll = 16;  // bounds one poll() to 1 KiB of input

void copy_field(const std::uint8_t*& p, const std::uint8_t* end, char* out, std::size_t cap) {
  std::size_t k = 0;
  while (p < end && *p != 0) {
    if (k + 1 < cap) out[k++] = static_cast<char>(*p);
    ++p;
  }
  out[k] = '\0';
  if (p < end) ++p;  // the NUL
}

}  // namespace

const char* to_string(link_state s) {
  switch (s) {
    case link_state::idle: return "idle";
    case link_state::syncing: return "syncing";
    case link_state::closing_stale: return "closing stale session";
    case link_state::opening: return "opening";
    case link_state::connected: return "connected";
    case link_state::refused: return "refused: unknown robot subclass";
  }
  return "?";
}

client::client(hal::byte_stream& stream, const hal::clock& clock, const client_config& cfg)
    : stream_(stream), clock_(clock), cfg_(cfg), profile_(cfg.profile != nullptr ? cfg.profile : &pioneer1) {}

void client::start() {
  if (state_ != link_state::idle) return;
  const hal::millis now = clock_.now_ms();
  last_tx_ms_ = now;
  begin_sync(now);
  (void)flush();
}

void client::begin_sync(hal::millis now) {
  state_ = link_state::syncing;
  sync_step_ = 0;
  sync_tries_ = 0;
  ++stats_.sync_attempts;
  parser_.reset();
  disc_valid_ = 0;
  send_sync(now);
}

void client::send_sync(hal::millis now) {
  (void)queue(encode(static_cast<command>(sync_step_)));
  deadline_ = now + cfg_.sync_timeout_ms;
}

bool client::queue(const frame& f) {
  if (tx_head_ > 0 && tx_len_ + f.size() > tx_capacity) {  // compact
    const std::size_t n = tx_len_ - tx_head_;
    for (std::size_t i = 0; i < n; ++i) tx_[i] = tx_[tx_head_ + i];
    tx_head_ = 0;
    tx_len_ = n;
  }
  if (tx_len_ + f.size() > tx_capacity) {
    ++stats_.tx_overflows;
    return false;
  }
  for (std::size_t i = 0; i < f.size(); ++i) tx_[tx_len_ + i] = f.data()[i];
  tx_len_ += f.size();
  last_tx_ms_ = clock_.now_ms();
  return true;
}

// tx_head_ moves over n written bytes, keeping track of where the frame
// being written ends (every queued frame is whole: its count byte is there).
void client::sent(std::size_t n) {
  while (n > 0) {
    if (tx_frame_left_ == 0) tx_frame_left_ = std::size_t{3} + tx_[tx_head_ + 2];  // header, count, count bytes
    const std::size_t k = n < tx_frame_left_ ? n : tx_frame_left_;
    tx_head_ += k;
    tx_frame_left_ -= k;
    n -= k;
  }
}

// Replaces the queued frames by VEL 0 + RVEL 0, so no stale motion command
// goes out after the stop. The rest of a partly written frame stays: cut
// short, it would swallow the start of the stop at the robot's parser.
void client::queue_only_stop() {
  commanded_motion_ = false;
  still_sips_ = 0;
  tx_len_ = tx_head_ + tx_frame_left_;
  if (tx_len_ == tx_head_) tx_head_ = tx_len_ = 0;
  (void)queue(vel(0));
  (void)queue(rvel(0));
  stats_.motion_commands += 2;
}

core::status client::flush() {
  while (tx_head_ < tx_len_) {
    const core::result<std::size_t> w = stream_.write(tx_ + tx_head_, tx_len_ - tx_head_);
    if (!w.ok()) {
      if (stream_up_) ++stats_.stream_errors;
      stream_up_ = false;
      return w.error();
    }
    if (w.value() == 0) return core::status::ok;  // transmit buffer full: later
    sent(w.value());
  }
  tx_head_ = tx_len_ = 0;
  return core::status::ok;
}

core::status client::send(const frame& f) {
  if (state_ != link_state::connected) return core::status::link_down;
  if (!queue(f)) return core::status::would_block;
  (void)flush();
  return core::status::ok;
}

core::status client::send_velocity(std::int16_t v_mm_s, std::int16_t omega_deg_s) {
  if (state_ != link_state::connected) return core::status::link_down;
  const frame a = vel(v_mm_s);
  const frame b = rvel(omega_deg_s);
  if (tx_pending() + a.size() + b.size() > tx_capacity) {
    ++stats_.tx_overflows;
    return core::status::would_block;
  }
  (void)queue(a);
  (void)queue(b);
  stats_.motion_commands += 2;
  commanded_motion_ = v_mm_s != 0 || omega_deg_s != 0;
  (void)flush();
  return core::status::ok;
}

core::status client::send_stop() { return send_velocity(0, 0); }

core::status client::close() {
  if (state_ == link_state::connected || state_ == link_state::opening) {
    queue_only_stop();
    (void)queue(encode(command::close));
  }
  state_ = link_state::idle;
  (void)flush();
  return core::status::ok;
}

bool client::disc(std::uint8_t d, std::uint16_t& range_mm, hal::millis& stamp_ms) const {
  if (d >= max_discs || (disc_valid_ & (1u << d)) == 0) return false;
  range_mm = disc_mm_[d];
  stamp_ms = disc_ms_[d];
  return true;
}

// A TCP robot that ended the session (MobileSim and AMRISim do on CLOSE)
// may keep the socket open but answer nothing more on it: start afresh on
// a new connection. A stream that cannot reopen keeps going as it is.
void client::reopen_stream() {
  if (stream_.reopen() == core::status::ok) {
    ++stats_.reopens;
    tx_head_ = tx_len_ = tx_frame_left_ = 0;  // nothing queued belongs to the new connection
    parser_.reset();
  }
}

void client::request_enable(hal::millis now) {
  if (!cfg_.enable_motors) return;
  if (enable_sent_ && hal::elapsed_ms(last_enable_ms_, now) < cfg_.enable_retry_ms) return;
  const core::result<frame> f = encode_int(command::enable, 1);
  if (f.ok() && queue(f.value())) {
    ++stats_.enables;
    enable_sent_ = true;
    last_enable_ms_ = now;
  }
}

void client::lose_link(poll_events& ev, bool by_stream) {
  ++stats_.link_losses;
  lost_ = true;
  lost_by_stream_ = by_stream;
  ev.link_lost = true;
  queue_only_stop();  // the one best-effort stop
  loss_stop_sent_ = true;
  (void)flush();
  begin_sync(clock_.now_ms());
}

void client::read_identity(const packet_view& p) {
  const std::uint8_t* q = p.data;
  const std::uint8_t* end = p.data + p.size;
  copy_field(q, end, name_, name_capacity);
  copy_field(q, end, class_, name_capacity);
  copy_field(q, end, subclass_, name_capacity);
  if (cfg_.profile == nullptr) {
    const robot_profile* found = find_profile(subclass_);
    if (found == nullptr) {
      state_ = link_state::refused;  // never guess a scale
      return;
    }
    profile_ = found;
  }
}

void client::on_sip(const packet_view& p, hal::millis now, poll_events& ev) {
  // decode_sip leaves sip_ as it was when it rejects the packet, so the
  // latest valid SIP needs no second copy; the pose it replaces is kept
  // for the odometry stall test.
  const std::uint16_t x0 = sip_.x_raw;
  const std::uint16_t y0 = sip_.y_raw;
  const std::int16_t th0 = sip_.th_raw;
  if (decode_sip(p, *profile_, sip_, &stats_.sip_rejects) != core::status::ok) return;
  const bool still = stats_.sips > 0 && state_ == link_state::connected && commanded_motion_ &&
                     sip_.left_mm_s == 0 && sip_.right_mm_s == 0 && sip_.x_raw == x0 && sip_.y_raw == y0 &&
                     sip_.th_raw == th0;
  if (!still) {
    still_sips_ = 0;
  } else if (still_sips_ < 0xFF) {
    ++still_sips_;
    if (cfg_.stall_sips > 0 && still_sips_ == cfg_.stall_sips) ++stats_.odometry_stalls;
  }
  ++stats_.sips;
  last_sip_ms_ = now;
  ev.sip = true;
  if (sip_.layout == layout_p2os && !sip_.motors_enabled()) request_enable(now);
  for (std::uint8_t i = 0; i < sip_.reading_count; ++i) {
    const sonar_sample& r = sip_.readings[i];
    if (r.disc >= max_discs) continue;
    disc_mm_[r.disc] = r.range_mm;
    disc_ms_[r.disc] = now;
    disc_valid_ = static_cast<std::uint16_t>(disc_valid_ | (1u << r.disc));
  }
}

void client::on_packet(const packet_view& p, hal::millis now, poll_events& ev) {
  switch (state_) {
    case link_state::idle:
    case link_state::refused:
    case link_state::closing_stale:
      return;  // a stale session's SIPs while CLOSE settles
    case link_state::syncing:
      if (p.type == sync_step_) {
        if (sync_step_ < 2) {
          ++sync_step_;
          sync_tries_ = 0;
          send_sync(now);
        } else {
          read_identity(p);
          if (state_ == link_state::refused) return;
          (void)queue(encode(command::open));
          enable_sent_ = false;
          if (profile_->layouts == layout_p2os) request_enable(now);  // P2OS robots start with the motors off
          state_ = link_state::opening;
          deadline_ = now + cfg_.open_timeout_ms;
        }
      } else if (is_sip_type(p.type)) {
        // The robot is still open from an old session (ARIA reacts to 0x32
        // only; closing on 0x33 too lets a moving robot be recovered).
        ++stats_.still_open;
        (void)queue(encode(command::close));
        (void)flush();
        reopen_stream();  // a simulator ends the session on CLOSE
        state_ = link_state::closing_stale;
        deadline_ = now + cfg_.close_settle_ms;
      } else {
        ++stats_.sync_out_of_order;
        begin_sync(now);
      }
      return;
    case link_state::opening:
      if (!is_sip_type(p.type)) return;
      on_sip(p, now, ev);
      if (ev.sip) {
        still_sips_ = 0;
        commanded_motion_ = false;
        state_ = link_state::connected;
        ++stats_.connects;
        lost_ = false;
        loss_stop_sent_ = false;
        ev.connected = true;
      }
      return;
    case link_state::connected:
      if (is_sip_type(p.type)) {
        on_sip(p, now, ev);
      } else {
        ++stats_.other_packets;
      }
      return;
  }
}

void client::run_timers(hal::millis now, poll_events& ev) {
  switch (state_) {
    case link_state::idle:
    case link_state::refused:
      return;
    case link_state::syncing:
      if (hal::reached(now, deadline_)) {
        ++stats_.sync_timeouts;
        if (sync_tries_ < cfg_.sync_retries) {
          ++sync_tries_;
          send_sync(now);
        } else {
          // A whole round unanswered: the robot may have ended the session
          // and be ignoring this connection.
          reopen_stream();
          begin_sync(now);
        }
      }
      return;
    case link_state::closing_stale:
      if (hal::reached(now, deadline_)) begin_sync(now);
      return;
    case link_state::opening:
      if (hal::reached(now, deadline_)) {
        ++stats_.open_timeouts;
        begin_sync(now);
      }
      return;
    case link_state::connected:
      if (hal::elapsed_ms(last_sip_ms_, now) >= cfg_.link_timeout_ms) {
        lose_link(ev, false);
        return;
      }
      if (hal::elapsed_ms(last_tx_ms_, now) >= cfg_.pulse_idle_ms) {
        if (queue(pulse())) ++stats_.pulses;
      }
      return;
  }
}

poll_events client::poll() {
  poll_events ev;
  if (state_ == link_state::idle || state_ == link_state::refused) {
    (void)flush();
    return ev;
  }
  bool stream_down = false;
  std::uint8_t buf[read_chunk];
  for (int chunk = 0; chunk < max_chunks_per_poll; ++chunk) {
    const core::result<std::size_t> r = stream_.read(buf, sizeof buf);
    if (!r.ok()) {
      if (stream_up_) ++stats_.stream_errors;  // count transitions, not polls
      stream_up_ = false;
      stream_down = true;
      break;
    }
    stream_up_ = true;
    const hal::millis now = clock_.now_ms();
    for (std::size_t i = 0; i < r.value(); ++i) {
      if (parser_.feed(buf[i])) on_packet(parser_.packet(), now, ev);
      while (parser_.next()) on_packet(parser_.packet(), now, ev);
    }
    if (r.value() < sizeof buf) break;
  }
  if (stream_down && state_ == link_state::connected) lose_link(ev, true);
  run_timers(clock_.now_ms(), ev);
  (void)flush();
  return ev;
}

}  // namespace rprime::psos
