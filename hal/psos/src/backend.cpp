#include "rprime/psos/backend.hpp"

namespace rprime::psos {
hal::poll_result robot::do_poll() {
  const poll_events ev = client_.poll();
  hal::poll_result r;
  r.connected = ev.connected;
  r.link_lost = ev.link_lost;
  const std::uint32_t seq = client_.sip_seq();
  r.new_cycle = seq != seen_sips_;
  seen_sips_ = seq;
  return r;
}

core::status robot::do_flush(hal::millis within_ms) {
  const hal::clock& clk = client_.clock();
  const hal::millis deadline = clk.now_ms() + within_ms;
  for (;;) {
    const core::status s = client_.flush();
    if (s != core::status::ok) return s;
    if (client_.tx_pending() == 0) return core::status::ok;
    if (hal::reached(clk.now_ms(), deadline)) return core::status::timeout;
  }
}

core::status robot::do_close(hal::millis flush_ms) {
  (void)client_.close();
  return do_flush(flush_ms);
}

}  // namespace rprime::psos
