#include "rprime/host/live_view.hpp"

#include <CLI/CLI.hpp>

#include <cmath>
#include <new>
#include <numbers>
#include <thread>

#include "rprime/core/action.hpp"
#include "rprime/sim/simulator.hpp"
#include "rprime/view/json.hpp"

namespace rprime::host {
namespace {

const char* const class_names[4] = {"nearest", "near", "far", "farthest"};

// The encoded state in words: the three encoder's left/front/right classes,
// the seven encoder's per-disc classes, or "bump".
void describe_state(const experiment::runtime_controller& c, std::uint16_t s, view::fixed_text<48>& out) {
  if (s == c.bump_state()) {
    out.set("bump");
    return;
  }
  std::string text;
  if (c.encoder() == experiment::encoder_kind::seven) {
    for (int d = 6; d >= 0; --d) text += std::string(d == 6 ? "" : " ") + class_names[(s >> (2 * d)) & 3][0] + class_names[(s >> (2 * d)) & 3][1];
  } else {
    text = std::string("L=") + class_names[(s >> 4) & 3] + " F=" + class_names[(s >> 2) & 3] + " R=" + class_names[s & 3];
  }
  out.set(text);
}

bool has_rho(core::algorithm a) { return a != core::algorithm::q && a != core::algorithm::qprime; }

}  // namespace

void add_view_options(CLI::App* app, view_options& o) {
  app->add_option("--view", o.view,
                  "serve a live web view of the simulator on [HOST:]PORT (bare --view: 127.0.0.1:8090; "
                  "docs/VIEW.md); prints the URL")
      ->expected(0, 1)
      ->default_str("8090");
  app->add_option("--bind", o.bind, "with --view: listen on this address even if it is not loopback (e.g. 0.0.0.0)");
  app->add_option("--realtime", o.realtime,
                  "pace the simulated run to wall time, FACTOR times the robot's speed (bare: 1 = 10 steps/s)")
      ->expected(0, 1)
      ->default_str("1")
      ->check(CLI::Range(0.01, 100000.0));
}

void step_pacer::wait(std::uint64_t n) {
  const auto now = std::chrono::steady_clock::now();
  if (!started_) {
    started_ = true;
    start_ = now;
  }
  const auto due = start_ + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                std::chrono::duration<double>(static_cast<double>(n) * step_s_));
  if (due > now) std::this_thread::sleep_until(due);
}

view_sink::view_sink(view::publisher* pub, const char* source, const experiment::runtime_controller& ctrl, step_pacer* pacer)
    : pub_(pub), ctrl_(&ctrl), pacer_(pacer), t0_(std::chrono::steady_clock::now()) {
  snap_.source.set(source);
  snap_.has_agent = true;
  snap_.has_rho = has_rho(ctrl.config().algo);
  for (std::size_t i = 0; i < 3; ++i) snap_.bands_mm[i] = ctrl.bands().boundary_mm[i];
}

bool view_sink::on_step(const experiment::step_event& e) {
  if (pacer_ != nullptr) pacer_->wait(steps_);
  ++steps_;
  if (e.bump_after) {
    ++collisions_;
    ++in_window_;
  }
  if (steps_ % snap_.window_steps == 0) {
    if (snap_.chart_count == view::chart_windows) {
      for (std::size_t i = 1; i < view::chart_windows; ++i) snap_.chart[i - 1] = snap_.chart[i];
      --snap_.chart_count;
    }
    snap_.chart[snap_.chart_count++] = in_window_;
    in_window_ = 0;
  }
  if (pub_ == nullptr) return true;
  const auto now = std::chrono::steady_clock::now();
  const auto ms = std::chrono::duration_cast<std::chrono::milliseconds>(now - t0_).count();
  if (!gate_.due(static_cast<std::uint64_t>(ms))) return true;
  fill(e);
  snap_.wall_s = static_cast<double>(ms) / 1000.0;
  (void)pub_->try_publish(snap_);
  return true;
}

void view_sink::fill(const experiment::step_event& e) {
  view::snapshot& s = snap_;
  s.phase.set(to_string(e.ph));
  s.step = steps_;
  s.x_mm = e.x_mm;
  s.y_mm = e.y_mm;
  s.theta_deg = e.theta_rad * 180.0 / std::numbers::pi;
  s.bump = e.bump_after;
  s.sonar_count = static_cast<std::uint8_t>(core::sonar_count);
  for (int i = 0; i < core::sonar_count; ++i) s.range_mm[static_cast<std::size_t>(i)] = e.obs->range_mm[i];
  s.valid_mask = e.obs->valid_mask;
  s.collisions = collisions_;
  s.window_collisions = in_window_;
  s.rho = e.rec->rho.to_double();
  s.state = e.rec->state;
  describe_state(*ctrl_, e.rec->state, s.state_text);
  s.phi = e.rec->phi.to_double();
  s.action.set(to_string(e.act));
  s.reward = e.rec->reward.to_double();
  if (e.truth != nullptr) {
    s.time_ms = e.truth->time_ms();
    s.radius_mm = static_cast<float>(e.truth->robot().radius_mm);
    const auto people = e.truth->people();
    s.people_count = static_cast<std::uint8_t>(people.size() < view::max_people ? people.size() : view::max_people);
    for (std::size_t i = 0; i < s.people_count; ++i) {
      s.people[i] = {static_cast<float>(people[i].center.x), static_cast<float>(people[i].center.y),
                     static_cast<float>(people[i].radius)};
    }
  }
}

posix::result<void> live_view::start(const view_options& o, const sim::world& w, const sim::robot_config& r,
                                     const char* source, const experiment::runtime_controller& ctrl, std::ostream& out) {
  if (o.realtime > 0.0) pacer_ = std::make_unique<step_pacer>(static_cast<double>(r.control_period_ms), o.realtime);
  if (!o.bind.empty() && o.view.empty()) {
    return posix::error{"--bind is for --view"};
  }
  if (!o.view.empty()) {
    view::server_config cfg;
    if (auto parsed = view::parse_view_address(o.view, o.bind, cfg); !parsed) return parsed;
    const auto made = sim::make_simulator(w, r, 0);  // std::bad_alloc: the program's entry point reports it
    if (!made) return posix::error{"--view: " + made.error().message};
    std::string world = view::world_json_text(*made.value());
    pub_ = std::make_unique<view::publisher>();
    server_ = std::make_unique<view::server>();
    server_->serve_live(*pub_, std::move(world), source);
    if (const auto listening = server_->start(cfg); !listening) {
      return posix::error{"--view: " + listening.error().message};
    }
    out << "  view: " << server_->url() << "\n";
    out.flush();
  }
  if (pub_ || pacer_) sink_ = std::make_unique<view_sink>(pub_.get(), source, ctrl, pacer_.get());
  return {};
}

void live_view::stop() {
  if (server_) server_->stop();
}

}  // namespace rprime::host
