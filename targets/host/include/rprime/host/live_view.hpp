// --view and --realtime for the in-process commands (train, run, eval):
// a step_sink that paces the steps to wall time and, at most 20 times a
// second, fills a view::snapshot and offers it to the view's publisher
// (never waiting), plus the HTTP server that streams it (sim/view).
#pragma once

#include <chrono>
#include <cstdint>
#include <memory>
#include <ostream>
#include <string>

#include "rprime/experiment/runtime_controller.hpp"
#include "rprime/experiment/phase_runner.hpp"
#include "rprime/sim/robot.hpp"
#include "rprime/sim/world.hpp"
#include "rprime/view/publisher.hpp"
#include "rprime/view/server.hpp"

namespace CLI {  // NOLINT(readability-identifier-naming): CLI11's namespace
class App;
}

namespace rprime::host {

// The flags.
struct view_options {
  std::string view;      // [HOST:]PORT to serve the view on; "" = no view
  std::string bind;      // a non-loopback address --view may use
  double realtime = 0.0; // > 0: run at this many times the robot's speed (1 = 10 steps/s)
};

// Adds --view [HOST:]PORT (bare --view: 127.0.0.1:8090), --bind and
// --realtime [FACTOR] (bare: 1) to a command.
void add_view_options(CLI::App* app, view_options& o);

// Paces steps to wall time: step n ends no earlier than n x period / factor
// after the first step.
class step_pacer {
 public:
  // `period_ms` per step at factor 1; factor > 0.
  step_pacer(double period_ms, double factor) : step_s_(period_ms / 1000.0 / factor) {}
  // Sleeps until step `n` (from 0) is due.
  void wait(std::uint64_t n);

 private:
  double step_s_;
  std::chrono::steady_clock::time_point start_{};
  bool started_ = false;
};

// The step sink behind --view / --realtime.
class view_sink final : public experiment::step_sink {
 public:
  // Publishes into `pub` (may be nullptr: pacing only), labelled `source`
  // ("train", "run", "eval"), for controller `ctrl`; paces with `pacer`
  // (may be nullptr). All must outlive the sink.
  view_sink(view::publisher* pub, const char* source, const experiment::runtime_controller& ctrl, step_pacer* pacer);
  bool on_step(const experiment::step_event& e) override;

 private:
  void fill(const experiment::step_event& e);

  view::publisher* pub_;
  const experiment::runtime_controller* ctrl_;
  step_pacer* pacer_;
  view::rate_gate gate_{50};
  view::snapshot snap_{};
  std::chrono::steady_clock::time_point t0_;
  std::uint64_t steps_ = 0;
  std::uint64_t collisions_ = 0;
  std::uint32_t in_window_ = 0;
};

// Everything --view and --realtime need for one command.
class live_view {
 public:
  live_view() = default;
  ~live_view() { stop(); }
  live_view(const live_view&) = delete;
  live_view& operator=(const live_view&) = delete;

  // With o.view set: starts the server for the simulated world `w` with
  // robot `r` and prints its URL to `out`. Fails saying why (bad address,
  // port in use, page not found). With neither flag: does nothing.
  posix::result<void> start(const view_options& o, const sim::world& w, const sim::robot_config& r, const char* source,
                            const experiment::runtime_controller& ctrl, std::ostream& out);
  // The sink to add to the command's sinks; nullptr without --view and --realtime.
  [[nodiscard]] experiment::step_sink* sink() { return sink_.get(); }
  // Stops the server (idempotent).
  void stop();

 private:
  std::unique_ptr<view::publisher> pub_;
  std::unique_ptr<view::server> server_;
  std::unique_ptr<step_pacer> pacer_;
  std::unique_ptr<view_sink> sink_;
};

}  // namespace rprime::host
