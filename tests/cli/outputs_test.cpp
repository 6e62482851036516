#include <catch2/catch.hpp>

#include <sstream>

#include <nlohmann/json.hpp>

#include "rprime/host/outputs.hpp"

using rprime::experiment::phase;
using rprime::experiment::trajectory_point;

TEST_CASE("world_json carries every shape in mm") {
  rprime::sim::world w;
  w.name = "unit";
  REQUIRE(w.add_segment({{0, 0}, {1000, 0}}) == rprime::core::status::ok);
  REQUIRE(w.add_box({{500, 500}, {100, 50}, 0.0}) == rprime::core::status::ok);
  REQUIRE(w.add_circle({{2000, 2000}, 250}) == rprime::core::status::ok);
  rprime::sim::dynamic_obstacle d;
  d.waypoints = {{100, 100}, {900, 100}};
  d.loop = false;
  REQUIRE(w.add_dynamic(d) == rprime::core::status::ok);
  const auto j = nlohmann::json::parse(rprime::host::world_json(w));
  CHECK(j["name"] == "unit");
  REQUIRE(j["segments"].size() == 1);
  CHECK(j["segments"][0] == nlohmann::json::array({0.0, 0.0, 1000.0, 0.0}));
  REQUIRE(j["boxes"].size() == 1);
  REQUIRE(j["boxes"][0].size() == 4);
  double xmin = 1e9, xmax = -1e9;
  for (const auto& c : j["boxes"][0]) {
    xmin = std::min(xmin, c[0].get<double>());
    xmax = std::max(xmax, c[0].get<double>());
  }
  CHECK(xmin == Approx(400.0));
  CHECK(xmax == Approx(600.0));
  CHECK(j["circles"][0] == nlohmann::json::array({2000.0, 2000.0, 250.0}));
  CHECK(j["dynamic_paths"][0].size() == 2);  // a ping-pong path is not closed
  CHECK(j["bounds"].size() == 4);
}

TEST_CASE("trajectory csv has one row per point") {
  std::ostringstream out;
  std::vector<trajectory_point> pts{{phase::teacher, 1.5f, 2.0f, false}, {phase::learn, 3.0f, 4.0f, true}};
  pts[1].theta_deg = -90.0f;
  pts[1].range_mm = {500, 600, 700, 800, 900, 1000, 5000};
  pts[1].valid_mask = 0x3f;
  pts[1].state = 64;
  pts[1].phi = 0.5f;
  pts[1].act = rprime::core::action::spin_left;
  pts[1].reward = -700.0f;
  rprime::host::write_trajectory_csv(out, "rprime", 7, pts);
  CHECK(out.str() ==
        "arm,seed,step,phase,x_mm,y_mm,bump,theta_deg,r0,r1,r2,r3,r4,r5,r6,valid_mask,state,phi,action,reward\n"
        "rprime,7,0,teacher,1.5,2,0,0,0,0,0,0,0,0,0,0,0,0,forward,0\n"
        "rprime,7,1,learn,3,4,1,-90,500,600,700,800,900,1000,5000,63,64,0.5,spin_left,-700\n");
}
