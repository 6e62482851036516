#include "can_fault_port.hpp"

#include "rprime/can/message_set.hpp"

namespace rprime::faults {
namespace {

bool sensor_frame(const hal::can_frame& f) {
  if (f.error || f.extended) return false;
  return f.id == can::id::sonar_a || f.id == can::id::sonar_b || f.id == can::id::sonar_c ||
         f.id == can::id::bump;
}

// The cycle counter is byte 0 of every sensor-set frame.
std::uint8_t cycle_of(const hal::can_frame& f) { return f.data[0]; }

}  // namespace

can_fault_port::can_fault_port(hal::can_port& inner, const hal::clock& clock, const can_fault_config& cfg)
    : inner_(inner), clock_(clock), cfg_(cfg), rng_(cfg.seed) {}

void can_fault_port::take_down(hal::millis duration_ms) {
  ++counts_.downs;
  down_ = true;
  up_at_ = clock_.now_ms() + duration_ms;
  out_.clear();
  holding_ = false;
}

bool can_fault_port::down() const { return down_ && !hal::reached(clock_.now_ms(), up_at_); }

core::status can_fault_port::do_send(const hal::can_frame& f) {
  if (down()) {
    ++counts_.down_frames;
    return core::status::bus_error;
  }
  const core::result<can::message> m = can::decode(f);
  if (m.ok() && m.value().k == can::kind::motor_cmd) {
    const can::motor_cmd_msg& c = m.value().motor;
    const bool moves = c.mode == can::motor_mode::action ? c.action != can::no_action
                                                         : (c.v_mm_s != 0 || c.omega_cdeg_s != 0);
    if (moves) {
      ++counts_.motion_frames;
      if (!any_set_ || hal::elapsed_ms(last_set_ms_, clock_.now_ms()) > cfg_.motion_silence_ms) {
        ++counts_.motion_without_set;
      }
    } else {
      ++counts_.stop_frames;
    }
  } else if (m.ok() && m.value().k == can::kind::stop) {
    ++counts_.stop_frames;
  }
  return inner_.send(f);
}

void can_fault_port::deliver(const hal::can_frame& f) {
  out_.push_back(f);
  const core::result<can::message> m = can::decode(f);
  if (!m.ok()) return;
  bool done = false;
  if (m.value().k == can::kind::sonar) done = oracle_.feed(m.value().sonar, clock_.now_ms(), oracle_rx_);
  if (m.value().k == can::kind::bump) done = oracle_.feed(m.value().bump, clock_.now_ms(), oracle_rx_);
  if (done) {
    ++counts_.sets_delivered;
    any_set_ = true;
    last_set_ms_ = clock_.now_ms();
  }
}

void can_fault_port::damage(std::uint8_t cycle) {
  if (damaged_any_ && damaged_cycle_ == cycle) return;
  damaged_any_ = true;
  damaged_cycle_ = cycle;
  ++counts_.damaged_cycles;
}

void can_fault_port::inject(const hal::can_frame& f) {
  ++counts_.frames;
  if (!sensor_frame(f)) {
    deliver(f);
    if (holding_) {
      holding_ = false;
      deliver(held_);
    }
    return;
  }
  ++counts_.sensor_frames;
  if (draw(cfg_.error_frame)) {
    hal::can_frame e;
    e.error = true;
    e.dlc = 8;
    const bool off = rng_.uniform() < cfg_.bus_off_share;
    e.id = off ? can::error_class::bus_off : can::error_class::protocol;
    ++counts_.error_frames;
    if (off) ++counts_.bus_off_frames;
    deliver(e);
  }
  // At most one of drop / wrong DLC / reorder / duplicate per frame, so
  // each injected fault maps to one receiver counter.
  if (draw(cfg_.drop)) {
    ++counts_.dropped;
    damage(cycle_of(f));
    return;
  }
  hal::can_frame g = f;
  bool dup = false;
  if (draw(cfg_.wrong_dlc)) {
    g.dlc = static_cast<std::uint8_t>(f.dlc >= 8 ? 7 : f.dlc + 1);
    for (std::uint8_t i = g.dlc; i < 8; ++i) g.data[i] = 0;
    ++counts_.wrong_dlc;
    damage(cycle_of(f));
  } else if (!holding_ && draw(cfg_.reorder)) {
    ++counts_.reordered;
    holding_ = true;
    held_ = g;
    return;
  } else {
    dup = draw(cfg_.duplicate);
  }
  deliver(g);
  if (dup) {
    ++counts_.duplicated;
    deliver(g);
  }
  if (holding_) {
    holding_ = false;
    deliver(held_);
  }
}

core::result<std::size_t> can_fault_port::do_poll(core::ring<hal::can_frame>& rx, hal::millis timeout_ms) {
  const bool is_down = down();
  if (down_ && !is_down) down_ = false;
  const core::result<std::size_t> got = inner_.poll(in_, is_down ? 0 : timeout_ms);
  hal::can_frame f;
  while (in_.pop(f)) {
    if (is_down) {
      ++counts_.down_frames;
    } else {
      inject(f);
    }
  }
  if (is_down) return core::status::bus_error;
  if (!got.ok()) return got.error();
  std::size_t n = 0;
  while (!out_.empty() && !rx.full()) {
    (void)rx.push(out_.front());
    out_.pop_front();
    ++n;
  }
  return n;
}

}  // namespace rprime::faults
