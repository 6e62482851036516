#include "rprime/control/loop.hpp"

namespace rprime::control {

core::status loop_base::halt() {
  ++counters_.stops;
  driving_ = false;
  agent_->reset_episode();
  return motor_->stop();
}

void loop_base::fail(core::status s) {
  last_.result = s;
  if (driving_) {
    ++counters_.outages;
    (void)halt();
  }
}

core::status loop_base::begin_tick() {
  ++counters_.ticks;
  last_ = tick_record{};
  last_.time_ms = clock_->now_ms();

  core::observation obs{};
  const std::uint8_t channels = sonar_->channel_count();
  core::status failure = core::status::ok;
  std::uint32_t stale = 0;
  std::uint32_t invalid = 0;
  std::uint32_t unread = 0;
  bool any_reported = false;  // some disc has a reading (valid or not) with an age
  hal::millis freshest_ms = 0;
  for (std::uint8_t d = 0; d < core::sonar_count; ++d) {
    if (d >= channels) {
      ++invalid;
      continue;
    }
    const core::result<hal::sonar_reading> r = sonar_->read(d);
    if (!r.ok()) {
      failure = r.error();
      break;
    }
    const hal::sonar_reading& reading = r.value();
    obs.range_mm[d] = reading.range_mm;
    if (reading.unread()) {  // no age: says nothing about the sensor stream's freshness
      ++unread;
      ++invalid;
      continue;
    }
    if (!any_reported || reading.age_ms < freshest_ms) freshest_ms = reading.age_ms;
    any_reported = true;
    if (!reading.valid) {
      ++invalid;
    } else if (reading.age_ms > config_.max_age_ms) {
      ++stale;
    } else {
      obs.valid_mask = static_cast<std::uint8_t>(obs.valid_mask | (1u << d));
    }
  }
  if (failure == core::status::ok) {
    const core::result<hal::bump_state> b = bump_->read();
    if (b.ok()) {
      obs.bump = b.value().any();
    } else {
      failure = b.error();
    }
  }
  if (failure != core::status::ok) {
    ++counters_.read_failures;
    if (failure == core::status::link_down) ++counters_.link_down;
    fail(failure);
    return failure;
  }
  counters_.stale_readings += stale;
  counters_.invalid_readings += invalid;
  last_.obs = obs;
  if (config_.on_stale == stale_policy::stop) {
    std::uint32_t* refused = nullptr;  // the counter of the reason not to drive, if any
    if (any_reported && freshest_ms > config_.max_silence_ms) {
      refused = &counters_.silent_ticks;
    } else if (unread > 0) {
      refused = &counters_.unread_ticks;
    } else if (stale > 0) {
      refused = &counters_.stale_ticks;
    }
    if (refused != nullptr) {
      ++*refused;
      fail(core::status::timeout);
      return core::status::timeout;
    }
  }
  return core::status::ok;
}

core::status loop_base::finish_tick(core::action a) {
  last_.step = agent_->last();
  const core::status s = motor_->set_velocity(config_.actions.of(a));
  if (s != core::status::ok) {
    ++counters_.drive_failures;
    fail(s);
    return s;
  }
  driving_ = true;
  last_.stepped = true;
  ++counters_.steps;
  return core::status::ok;
}

}  // namespace rprime::control
