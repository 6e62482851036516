// rprime-sim --view: the served simulator's state (pose, sonar, people, the
// client's link and commands) published to the live web view, at most 20
// times a second, from the serving loop. Never blocks the loop.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "rprime/hal/clock.hpp"
#include "rprime/sim/psos_server.hpp"
#include "rprime/sim/simulator.hpp"
#include "rprime/view/publisher.hpp"
#include "rprime/view/server.hpp"

namespace rprime::sim_app {

// Why the view did not start, and the exit status that says so.
struct start_error {
  std::string message;  // ready to print
  int exit_code = 1;    // 2: a bad address; 1: cannot listen, page not found
};

// The view of one rprime-sim process.
class sim_view {
 public:
  // Serves the view of `s` on `spec` ([HOST:]PORT; `bind` as for --tcp)
  // and prints its URL.
  posix::result<void, start_error> start(const std::string& spec, const std::string& bind, const sim::simulator& s);
  // Publishes a frame if one is due at `now_ms` (real time). `client`
  // names the link ("tcp 127.0.0.1:8101", "pty /dev/pts/3"); `connected`
  // says whether a client is on it.
  void publish(const sim::simulator& s, const sim::psos_server& srv, const std::string& client, bool connected,
               hal::millis now_ms);
  // Stops the server.
  void stop();

 private:
  view::publisher pub_;
  std::unique_ptr<view::server> server_;
  view::rate_gate gate_{50};
  view::snapshot snap_{};
  hal::millis started_ms_ = 0;
  bool first_ = true;
  // SIPs/s over the last second.
  hal::millis rate_from_ms_ = 0;
  std::uint32_t rate_from_sips_ = 0;
};

}  // namespace rprime::sim_app
