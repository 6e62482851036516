// The stream's JSON schema (rprime-view/1) and the live world.json.
#include <catch2/catch.hpp>

#include "rprime/sim/simulator.hpp"
#include "rprime/view/json.hpp"

using namespace rprime;

namespace {
sim::world square_room() {
  sim::world w;
  w.name = "room";
  const sim::vec2 c[4] = {{0, 0}, {4000, 0}, {4000, 4000}, {0, 4000}};
  for (int i = 0; i < 4; ++i) REQUIRE(w.add_segment({c[i], c[(i + 1) % 4]}) == status::ok);
  REQUIRE(w.add_circle({{3000, 3000}, 200}) == status::ok);
  return w;
}
}  // namespace

TEST_CASE("a frame carries the schema, the robot, the sonar and the agent") {
  view::snapshot s;
  s.seq = 9;
  s.source.set("train");
  s.phase.set("learn");
  s.step = 1234;
  s.time_ms = 123400;
  s.x_mm = 1000.04;
  s.y_mm = -250.0;
  s.theta_deg = 90.0;
  s.bump = true;
  s.sonar_count = 7;
  s.range_mm = {300, 400, 500, 600, 700, 800, 5000};
  s.valid_mask = 0x3f;
  s.people_count = 1;
  s.people[0] = {10.0F, 20.0F, 250.0F};
  s.has_agent = true;
  s.collisions = 17;
  s.has_rho = true;
  s.rho = 12.3456;
  s.state = 64;
  s.state_text.set("bump");
  s.phi = 1.0;
  s.action.set("backward");
  s.reward = -700.0;
  s.chart_count = 2;
  s.chart[0] = 5;
  s.chart[1] = 3;
  s.window_collisions = 1;
  const auto j = view::snapshot_json(s);
  CHECK(j["schema"] == "rprime-view/1");
  CHECK(j["seq"] == 9);
  CHECK(j["source"] == "train");
  CHECK(j["phase"] == "learn");
  CHECK(j["step"] == 1234);
  CHECK(j["time_ms"] == 123400);
  CHECK(j["robot"]["x_mm"] == Approx(1000.0));
  CHECK(j["robot"]["y_mm"] == Approx(-250.0));
  CHECK(j["robot"]["theta_deg"] == Approx(90.0));
  CHECK(j["robot"]["bump"] == true);
  REQUIRE(j["sonar"]["range_mm"].size() == 7);
  CHECK(j["sonar"]["range_mm"][6] == 5000);
  CHECK(j["sonar"]["valid"][5] == true);
  CHECK(j["sonar"]["valid"][6] == false);
  CHECK(j["sonar"]["bands_mm"] == nlohmann::ordered_json::array({450, 900, 1675}));
  REQUIRE(j["people"].size() == 1);
  CHECK(j["people"][0][2] == Approx(250.0));
  CHECK(j["agent"]["collisions"] == 17);
  CHECK(j["agent"]["rho"] == Approx(12.346));
  CHECK(j["agent"]["state_text"] == "bump");
  CHECK(j["agent"]["action"] == "backward");
  CHECK(j["agent"]["reward"] == Approx(-700.0));
  CHECK(j["agent"]["chart"] == nlohmann::ordered_json::array({5, 3}));
  CHECK(j["agent"]["window_collisions"] == 1);
  CHECK(j["link"].is_null());
}

TEST_CASE("a frame without an agent or rho says null and a link is described") {
  view::snapshot s;
  s.link.present = true;
  s.link.state.set("open");
  s.link.client.set("tcp port 8101");
  s.link.sips_per_s = 10.04;
  s.link.commands = 3;
  s.link.cmd_v_mm_s = 250;
  auto j = view::snapshot_json(s);
  CHECK(j["agent"].is_null());
  CHECK(j["link"]["state"] == "open");
  CHECK(j["link"]["client"] == "tcp port 8101");
  CHECK(j["link"]["sips_per_s"] == Approx(10.0));
  CHECK(j["link"]["cmd_v_mm_s"] == Approx(250.0));
  s.has_agent = true;
  j = view::snapshot_json(s);
  CHECK(j["agent"]["rho"].is_null());
}

TEST_CASE("fixed texts truncate instead of overflowing") {
  view::fixed_text<8> t;
  t.set("0123456789");
  CHECK(t.view() == "0123456");
  t.set("ab");
  CHECK(t.view() == "ab");
}

TEST_CASE("the live world.json is the run folder's format plus the robot") {
  const sim::simulator s(square_room(), sim::robot_config{}, 1);
  const auto j = view::world_json(s);
  CHECK(j["name"] == "room");
  REQUIRE(j["segments"].size() == 4);
  CHECK(j["segments"][0] == nlohmann::ordered_json::array({0.0, 0.0, 4000.0, 0.0}));
  REQUIRE(j["circles"].size() == 1);
  CHECK(j["bounds"] == nlohmann::ordered_json::array({0.0, 0.0, 4000.0, 4000.0}));
  CHECK(j["robot"]["radius_mm"] == Approx(220.0));
  CHECK(j["robot"]["cone_half_angle_deg"] == Approx(15.0));
  REQUIRE(j["robot"]["sonars"].size() == 7);
  CHECK(j["robot"]["sonars"][0] == nlohmann::ordered_json::array({100.0, 100.0, 90.0}));
  const auto plain = view::world_json(s.get_world());
  CHECK_FALSE(plain.contains("robot"));
}

TEST_CASE("world_json_text writes the same bytes as world_json's document") {
  sim::world w = square_room();
  w.name = "a \"quoted\" room";  // escaped as the document escapes it
  REQUIRE(w.add_box({{2000, 2000}, {300, 200}, 0.5}) == status::ok);
  REQUIRE(w.add_segment({{100.25, -3e-7}, {1e8, 12345.678}}) == status::ok);  // after a box: still a segment
  sim::dynamic_obstacle d;
  d.waypoints = {{500, 500}, {1500, 500}};
  REQUIRE(w.add_dynamic(d) == status::ok);
  CHECK(view::world_json_text(w) == view::world_json(w).dump());
  const sim::simulator s(w, sim::robot_config{}, 1);
  CHECK(view::world_json_text(s) == view::world_json(s).dump());
  CHECK(view::world_json_text(sim::world{}) == view::world_json(sim::world{}).dump());
  REQUIRE(w.segments().size() == 5);
  CHECK(w.segments()[4].b == sim::vec2{1e8, 12345.678});
  CHECK(w.edges().size() == 5 + 4);  // the segments, then the box's four edges
}

TEST_CASE("copies of a world share its walls until one of them adds one") {
  sim::world w = square_room();
  const sim::simulator s(w, sim::robot_config{}, 1);
  sim::world copy = w;
  CHECK(copy.shared_edges() == w.shared_edges());  // one storage
  REQUIRE(copy.add_segment({{100, 100}, {200, 200}}) == status::ok);
  CHECK(copy.segments().size() == 5);
  CHECK(w.segments().size() == 4);
  CHECK(s.get_world().segments().size() == 4);
  REQUIRE(w.add_box({{2000, 2000}, {300, 200}, 0.0}) == status::ok);
  CHECK(w.edges().size() == 8);
  CHECK(s.get_world().edges().size() == 4);  // the simulator's walls did not move
  CHECK(copy.edges().size() == 5);
}
