#include "view_hook.hpp"

#include <cstdio>
#include <numbers>

#include "rprime/view/json.hpp"

namespace rprime::sim_app {

posix::result<void, start_error> sim_view::start(const std::string& spec, const std::string& bind,
                                                 const sim::simulator& s) {
  view::server_config cfg;
  if (const auto parsed = view::parse_view_address(spec, bind, cfg); !parsed) {
    return start_error{parsed.error().message, 2};
  }
  server_ = std::make_unique<view::server>();
  server_->serve_live(pub_, view::world_json_text(s), "sim");
  if (const auto listening = server_->start(cfg); !listening) {
    server_.reset();
    return start_error{"--view: " + listening.error().message, 1};
  }
  snap_.source.set("sim");
  snap_.phase.set("serve");
  std::printf("rprime-sim: view %s\n", server_->url().c_str());
  return {};
}

void sim_view::publish(const sim::simulator& s, const sim::psos_server& srv, const std::string& client, bool connected,
                       hal::millis now_ms) {
  if (!server_) return;
  if (first_) {
    first_ = false;
    started_ms_ = now_ms;
    rate_from_ms_ = now_ms;
  }
  if (!gate_.due(hal::elapsed_ms(started_ms_, now_ms))) return;
  view::snapshot& v = snap_;
  const sim::pose p = s.get_pose();
  v.time_ms = s.time_ms();
  v.step = s.time_ms() / s.robot().control_period_ms;
  v.wall_s = static_cast<double>(hal::elapsed_ms(started_ms_, now_ms)) / 1000.0;
  v.x_mm = p.x_mm;
  v.y_mm = p.y_mm;
  v.theta_deg = p.theta_rad * 180.0 / std::numbers::pi;
  v.radius_mm = static_cast<float>(s.robot().radius_mm);
  v.bump = s.bumped();
  const sim::sonar_scan scan = s.sense_ideal();
  v.sonar_count = scan.count;
  v.range_mm = scan.range_mm;
  v.valid_mask = scan.valid_mask;
  const auto people = s.people();
  v.people_count = static_cast<std::uint8_t>(people.size() < view::max_people ? people.size() : view::max_people);
  for (std::size_t i = 0; i < v.people_count; ++i) {
    v.people[i] = {static_cast<float>(people[i].center.x), static_cast<float>(people[i].center.y),
                   static_cast<float>(people[i].radius)};
  }
  const sim::psos_server_stats& st = srv.stats();
  view::link_info& l = v.link;
  l.present = true;
  l.state.set(srv.state() == sim::psos_server_state::open ? "open" : connected ? "handshake" : "waiting");
  l.client.set(client + (connected ? "" : " (no client)"));
  const hal::millis span = hal::elapsed_ms(rate_from_ms_, now_ms);
  if (span >= 1000) {
    l.sips_per_s = 1000.0 * static_cast<double>(st.sips - rate_from_sips_) / static_cast<double>(span);
    rate_from_ms_ = now_ms;
    rate_from_sips_ = st.sips;
  }
  l.sips = st.sips;
  l.commands = st.motion_commands;
  l.cmd_v_mm_s = srv.setpoint().v_mm_s;
  l.cmd_omega_deg_s = srv.setpoint().omega_deg_s;
  (void)pub_.try_publish(v);
}

void sim_view::stop() {
  if (server_) server_->stop();
}

}  // namespace rprime::sim_app
