#include "psos_fault_proxy.hpp"

#include "rprime/psos/commands.hpp"
#include "rprime/psos/packet.hpp"
#include "rprime/psos/sip.hpp"

namespace rprime::faults {
namespace {

constexpr std::size_t chunk = 256;
constexpr int max_chunks = 16;  // bounds one direction of one pump() to 4 KiB

std::uint8_t byte_not_fa(sim::rng& r) {
  for (;;) {
    const auto b = static_cast<std::uint8_t>(r.next() >> 56);
    if (b != psos::header0) return b;
  }
}

}  // namespace

psos_fault_proxy::psos_fault_proxy(hal::byte_stream& robot, hal::byte_stream& controller, const hal::clock& clock,
                                   const psos_fault_config& cfg)
    : robot_(robot), controller_(&controller), clock_(clock), cfg_(cfg), rng_(cfg.seed) {}

psos_fault_proxy::psos_fault_proxy(hal::byte_stream& robot, const hal::clock& clock, const psos_fault_config& cfg)
    : robot_(robot), controller_(nullptr), clock_(clock), cfg_(cfg), rng_(cfg.seed) {}

void psos_fault_proxy::stall(hal::millis duration_ms) {
  ++counts_.stalls;
  stalling_ = true;
  stall_until_ = clock_.now_ms() + duration_ms;
  from_robot_.reset();  // a packet cut by the stall is lost whole
}

bool psos_fault_proxy::stalled() const { return stalling_ && !hal::reached(clock_.now_ms(), stall_until_); }

void psos_fault_proxy::close() {
  ++counts_.closes;
  closed_ = true;
  end_.to_controller.clear();
  end_.from_controller.clear();
  to_controller_.clear();
}

core::status psos_fault_proxy::drain(hal::byte_stream& s, std::vector<std::uint8_t>& q) {
  if (q.empty()) return core::status::ok;
  const core::result<std::size_t> w = s.write(q.data(), q.size());
  if (!w.ok()) return w.error();
  q.erase(q.begin(), q.begin() + static_cast<std::ptrdiff_t>(w.value()));
  return core::status::ok;
}

core::status psos_fault_proxy::pump() {
  const hal::millis now = clock_.now_ms();
  if (stalling_ && hal::reached(now, stall_until_)) stalling_ = false;
  const core::status a = robot_to_controller(now);
  const core::status b = controller_to_robot(now);
  return a != core::status::ok ? a : b;
}

core::status psos_fault_proxy::robot_to_controller(hal::millis now) {
  std::uint8_t buf[chunk];
  core::status st = core::status::ok;
  for (int i = 0; i < max_chunks; ++i) {
    const core::result<std::size_t> r = robot_.read(buf, sizeof buf);
    if (!r.ok()) {
      st = r.error();
      break;
    }
    const std::uint32_t rejected_before = from_robot_.stats().rejected();
    for (std::size_t k = 0; k < r.value(); ++k) {
      if (stalling_) {
        ++counts_.stall_bytes;
        continue;
      }
      for (bool got = from_robot_.feed(buf[k]); got; got = from_robot_.next()) forward_packet(from_robot_.packet(), now);
    }
    counts_.robot_rejects += from_robot_.stats().rejected() - rejected_before;
    if (r.value() < sizeof buf) break;
  }
  if (controller_ != nullptr && !closed_) {
    const core::status w = drain(*controller_, to_controller_);
    if (st == core::status::ok) st = w;
  }
  return st;
}

void psos_fault_proxy::forward_packet(const psos::packet_view& p, hal::millis now) {
  if (closed_) {  // nobody to deliver to: no fault is injected either
    counts_.closed_bytes += static_cast<std::uint32_t>(p.size + 6);
    return;
  }
  ++counts_.packets;
  const bool is_sip = psos::is_sip_type(p.type);
  if (is_sip) ++counts_.sips;
  if (is_sip && draw(cfg_.drop_sip)) {
    ++counts_.dropped_sips;
    return;
  }
  if (draw(cfg_.junk_burst)) {
    const std::uint32_t span = cfg_.junk_max >= cfg_.junk_min ? cfg_.junk_max - cfg_.junk_min + 1u : 1u;
    std::size_t n = cfg_.junk_min + static_cast<std::size_t>(rng_.next() % span);
    std::uint8_t junk[256 + 3]{};
    std::size_t k = 0;
    if (cfg_.junk_headers) {  // a fake header and count, then filler
      junk[k++] = psos::header0;
      junk[k++] = psos::header1;
      junk[k++] = byte_not_fa(rng_);
    }
    for (; k < n || k < (cfg_.junk_headers ? 3u : 1u); ++k) junk[k] = byte_not_fa(rng_);
    n = k;
    ++counts_.junk_bursts;
    counts_.junk_bytes += static_cast<std::uint32_t>(n);
    deliver(junk, n);
  }
  const core::result<psos::frame> f = psos::frame::make(p.type, p.data, p.size);
  if (!f.ok()) return;  // cannot happen: the parser bounds the size
  std::uint8_t bytes[psos::max_wire]{};
  const std::size_t n = f.value().size();
  if (n < 6) return;  // cannot happen: header, count, type, checksum
  for (std::size_t i = 0; i < n; ++i) bytes[i] = f.value().data()[i];
  if (draw(cfg_.flip_bit)) {
    // Type, data or checksum (index 3..n-1): always a checksum mismatch.
    const std::size_t at = 3 + static_cast<std::size_t>(rng_.next() % (n - 3));
    bytes[at] = static_cast<std::uint8_t>(bytes[at] ^ (1u << (rng_.next() % 8)));
    ++counts_.flipped;
  } else if (draw(cfg_.bad_checksum)) {
    bytes[n - 1] = static_cast<std::uint8_t>(bytes[n - 1] ^ (1u + rng_.next() % 255));
    ++counts_.bad_checksums;
  } else {
    ++counts_.forwarded_intact;
    if (is_sip) {
      ++counts_.sips_intact;
      note_delivered_sip(p, now);
    }
  }
  deliver(bytes, n);
}

void psos_fault_proxy::deliver(const std::uint8_t* data, std::size_t n) {
  if (closed_) {
    counts_.closed_bytes += static_cast<std::uint32_t>(n);
    return;
  }
  std::vector<std::uint8_t>& q = controller_ != nullptr ? to_controller_ : end_.to_controller;
  q.insert(q.end(), data, data + n);
}

void psos_fault_proxy::note_delivered_sip(const psos::packet_view& p, hal::millis now) {
  psos::sip s;
  if (psos::decode_sip(p, psos::pioneer1, s) != core::status::ok) return;
  any_sip_ = true;
  last_sip_ms_ = now;
  for (std::uint8_t i = 0; i < s.reading_count; ++i) {
    const std::uint8_t d = s.readings[i].disc;
    if (d >= discs) continue;
    disc_ms_[d] = now;
    disc_seen_ = static_cast<std::uint16_t>(disc_seen_ | (1u << d));
  }
}

void psos_fault_proxy::watch_command(const psos::packet_view& p, hal::millis now) {
  if (p.type == static_cast<std::uint8_t>(psos::command::open)) {  // SYNC1 or OPEN: a new session
    disc_seen_ = 0;
    return;
  }
  const bool vel = p.type == static_cast<std::uint8_t>(psos::command::vel);
  const bool rvel = p.type == static_cast<std::uint8_t>(psos::command::rvel);
  if (!vel && !rvel) return;
  const bool moving = p.size >= 3 && (p.data[1] != 0 || p.data[2] != 0);
  if (!moving) {
    ++counts_.stop_commands;
    return;
  }
  ++counts_.motion_commands;
  if (!any_sip_ || hal::elapsed_ms(last_sip_ms_, now) > cfg_.motion_silence_ms) ++counts_.motion_without_sip;
  for (std::uint8_t d = 0; d < discs; ++d) {
    if ((disc_seen_ & (1u << d)) != 0 && hal::elapsed_ms(disc_ms_[d], now) > cfg_.motion_disc_age_ms) {
      ++counts_.motion_with_stale_disc;
      break;
    }
  }
}

void psos_fault_proxy::take_from_controller(const std::uint8_t* data, std::size_t n, hal::millis now) {
  for (std::size_t k = 0; k < n; ++k) {
    for (bool got = from_controller_.feed(data[k]); got; got = from_controller_.next()) {
      watch_command(from_controller_.packet(), now);
    }
  }
  if (stalling_ || closed_) {
    counts_.stall_bytes += stalling_ ? static_cast<std::uint32_t>(n) : 0u;
    return;
  }
  to_robot_.insert(to_robot_.end(), data, data + n);
}

core::status psos_fault_proxy::controller_to_robot(hal::millis now) {
  core::status st = core::status::ok;
  if (controller_ == nullptr) {
    take_from_controller(end_.from_controller.data(), end_.from_controller.size(), now);
    end_.from_controller.clear();
  } else if (!closed_) {  // closed: the controller's stream may be gone
    std::uint8_t buf[chunk];
    for (int i = 0; i < max_chunks; ++i) {
      const core::result<std::size_t> r = controller_->read(buf, sizeof buf);
      if (!r.ok()) {
        st = r.error();
        break;
      }
      take_from_controller(buf, r.value(), now);
      if (r.value() < sizeof buf) break;
    }
  }
  const core::status w = drain(robot_, to_robot_);
  return st != core::status::ok ? st : w;
}

core::result<std::size_t> psos_fault_proxy::end::do_write(const std::uint8_t* data, std::size_t n) {
  if (p_->closed_) return core::status::link_down;
  from_controller.insert(from_controller.end(), data, data + n);
  return n;
}

core::result<std::size_t> psos_fault_proxy::end::do_read(std::uint8_t* buf, std::size_t n) {
  if (p_->closed_) return core::status::link_down;
  const std::size_t k = n < to_controller.size() ? n : to_controller.size();
  for (std::size_t i = 0; i < k; ++i) buf[i] = to_controller[i];
  to_controller.erase(to_controller.begin(), to_controller.begin() + static_cast<std::ptrdiff_t>(k));
  return k;
}

}  // namespace rprime::faults
