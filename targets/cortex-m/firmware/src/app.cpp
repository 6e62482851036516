#include "rprime/firmware/app.hpp"

namespace rprime::firmware {

template <class Learner>
basic_app<Learner>::basic_app(hal::byte_stream& link, const hal::clock& clock, store::nor_flash& flash,
                              const app_config& cfg)
    : cfg_(cfg),
      robot_(link, clock),
      loop_(ctrl_, robot_),
      store_(flash, cfg.slot_a_sector, cfg.slot_b_sector) {
  // A controller starts with the paper's configuration: others configure.
  if constexpr (!(Learner::config() == core::agent_config{})) {
    if (ctrl_.configure(Learner::config()) != core::status::ok) core::panic("the learner's configuration is invalid");
  }
}

template <class Learner>
core::status basic_app<Learner>::boot() {
  const core::status geometry = store_.valid();
  if (geometry != core::status::ok) return geometry;
  const auto loaded = store_.load(ctrl_);
  stats_.boot_status = loaded.ok() ? core::status::ok : loaded.error();
  stats_.boot_generation = loaded.value_or(0);
  stats_.last_generation = stats_.boot_generation;
  robot_.link().start();
  return core::status::ok;
}

template <class Learner>
bool basic_app<Learner>::run_once() {
  const control::pass p = loop_.run_once(control::tick_mode::learn);
  if (p == control::pass::failed) ++stats_.step_failures;
  if (p != control::pass::stepped) return false;
  ++stats_.steps;
  if (cfg_.save_every_steps != 0 && stats_.steps % cfg_.save_every_steps == 0) (void)save_now();
  return true;
}

template <class Learner>
void basic_app<Learner>::before_erase(void* self) {
  auto& a = *static_cast<basic_app*>(self);
  (void)a.robot_.motor().stop();
  ++a.stats_.stops_before_erase;
  if (a.robot_.flush(a.cfg_.flush_timeout_ms) != core::status::ok) ++a.stats_.unflushed_stops;
}

template <class Learner>
core::result<std::uint32_t> basic_app<Learner>::save_now() {
  const auto g = store_.save(ctrl_, &basic_app::before_erase, this);
  if (g.ok()) {
    ++stats_.saves;
    stats_.last_generation = g.value();
  } else {
    ++stats_.failed_saves;
  }
  // The erase stalled the loop: do not learn across the gap.
  ctrl_.reset_episode();
  return g;
}

template <class Learner>
core::result<std::uint32_t> basic_app<Learner>::shut_down(hal::millis flush_ms) {
  const auto saved = save_now();
  (void)robot_.close(flush_ms);
  return saved;
}

template class basic_app<paper_learner>;
template class basic_app<roaming_learner>;

core::status send_panic_stop(hal::byte_stream& link, std::uint32_t max_idle_writes) {
  for (int copy = 0; copy < 2; ++copy) {
    std::size_t done = 0;
    std::uint32_t idle = 0;
    while (done < panic_stop_frames.size()) {
      const core::result<std::size_t> w = link.write(panic_stop_frames.data() + done, panic_stop_frames.size() - done);
      if (!w.ok()) return w.error();
      if (w.value() == 0) {
        if (++idle > max_idle_writes) return core::status::timeout;
        continue;
      }
      idle = 0;
      done += w.value();
    }
  }
  return core::status::ok;
}

}  // namespace rprime::firmware
