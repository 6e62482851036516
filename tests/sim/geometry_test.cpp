#include <catch2/catch.hpp>

#include <vector>

#include "rprime/sim/geometry.hpp"
#include "rprime/sim/rng.hpp"
#include "rprime/sim/spatial_grid.hpp"

using namespace rprime::sim;

TEST_CASE("ray hits a segment head-on at the analytic distance", "[sim][geometry]") {
  const ray r{{0, 0}, {1, 0}};
  const ray_hit h = ray_segment(r, {{1000, -500}, {1000, 500}});
  REQUIRE(h.hit());
  CHECK(h.distance == Approx(1000.0));
  CHECK(h.normal.x == Approx(-1.0));  // faces the ray's origin
  CHECK(h.normal.y == Approx(0.0).margin(1e-12));
}

TEST_CASE("ray hits a segment obliquely and at its end points", "[sim][geometry]") {
  const ray r{{0, 0}, direction(deg_to_rad(45))};
  const ray_hit h = ray_segment(r, {{1000, 0}, {1000, 2000}});
  REQUIRE(h.hit());
  CHECK(h.distance == Approx(1000.0 * std::sqrt(2.0)));
  CHECK(incidence(r, h) == Approx(deg_to_rad(45)));
  // Exactly through an end point counts.
  CHECK(ray_segment({{0, 0}, {1, 0}}, {{500, 0}, {500, 300}}).distance == Approx(500.0));
}

TEST_CASE("ray misses segments behind, beside and parallel to it", "[sim][geometry]") {
  const ray r{{0, 0}, {1, 0}};
  CHECK_FALSE(ray_segment(r, {{-100, -50}, {-100, 50}}).hit());  // behind
  CHECK_FALSE(ray_segment(r, {{100, 10}, {100, 50}}).hit());     // beside
  CHECK_FALSE(ray_segment(r, {{100, 5}, {900, 5}}).hit());       // parallel
  CHECK_FALSE(ray_segment(r, {{100, 0}, {900, 0}}).hit());       // collinear
}

TEST_CASE("ray hits a circle at the near side", "[sim][geometry]") {
  const ray r{{0, 0}, {1, 0}};
  const ray_hit h = ray_circle(r, {{2000, 0}, 300});
  REQUIRE(h.hit());
  CHECK(h.distance == Approx(1700.0));
  CHECK(h.normal.x == Approx(-1.0));
  // Off-axis: chord distance 2000 - sqrt(300^2 - 180^2) = 1760.
  CHECK(ray_circle(r, {{2000, 180}, 300}).distance == Approx(1760.0));
  CHECK_FALSE(ray_circle(r, {{2000, 301}, 300}).hit());
  CHECK_FALSE(ray_circle(r, {{-2000, 0}, 300}).hit());
  // From inside: distance 0.
  CHECK(ray_circle(r, {{100, 0}, 300}).distance == 0.0);
}

TEST_CASE("closest point and distance to a segment", "[sim][geometry]") {
  const segment s{{0, 0}, {1000, 0}};
  CHECK(distance({500, 300}, s) == Approx(300.0));
  CHECK(distance({-300, 400}, s) == Approx(500.0));
  CHECK(closest_point({1500, 10}, s) == vec2{1000, 0});
}

TEST_CASE("a swept circle stops where it first touches", "[sim][geometry]") {
  const segment wall{{1000, -1000}, {1000, 1000}};
  CHECK(sweep_circle_segment({0, 0}, {1, 0}, 220, wall) == Approx(780.0));
  // Toward the wall's end cap, passing its end: touches the cap circle.
  const segment stub{{1000, 100}, {1000, 1000}};
  const double t = sweep_circle_segment({0, 0}, {1, 0}, 220, stub);
  CHECK(t == Approx(1000.0 - std::sqrt(220.0 * 220.0 - 100.0 * 100.0)));
  // Moving away, or parallel past it, never touches.
  CHECK(sweep_circle_segment({0, 0}, {-1, 0}, 220, wall) == no_hit);
  CHECK(sweep_circle_segment({0, 0}, {0, 1}, 220, wall) == no_hit);
  // Already touching: approaching is blocked at 0, leaving is free.
  CHECK(sweep_circle_segment({800, 0}, {1, 0}, 220, wall) == 0.0);
  CHECK(sweep_circle_segment({800, 0}, {-1, 0}, 220, wall) == no_hit);
  CHECK(sweep_circle_circle({0, 0}, {1, 0}, 220, {{1000, 0}, 250}) == Approx(530.0));
}

TEST_CASE("angles wrap into -pi exclusive to pi inclusive", "[sim][geometry]") {
  CHECK(wrap_angle(3 * pi) == Approx(pi));
  CHECK(wrap_angle(-pi) == Approx(pi));
  CHECK(wrap_angle(2 * pi + 0.5) == Approx(0.5));
  CHECK(wrap_angle(-0.5) == Approx(-0.5));
}

TEST_CASE("the spatial grid finds exactly the brute-force nearest hit", "[sim][geometry][grid]") {
  rng r(77);
  std::vector<segment> edges;
  std::vector<circle> circles;
  circles.reserve(40);
  for (int i = 0; i < 300; ++i) {
    const vec2 a{r.uniform(0, 20000), r.uniform(0, 15000)};
    edges.push_back({a, a + direction(r.uniform(-pi, pi)) * r.uniform(50, 4000)});
  }
  edges.push_back({{0, 7000}, {20000, 7000}});  // axis-aligned, spanning many cells
  edges.push_back({{9000, 0}, {9000, 15000}});
  for (int i = 0; i < 40; ++i) circles.push_back({{r.uniform(0, 20000), r.uniform(0, 15000)}, r.uniform(50, 600)});
  const spatial_grid grid(edges, circles, 500.0);
  int hits = 0;
  for (int i = 0; i < 20000; ++i) {
    // Include origins outside the shapes' extent and exactly axis-aligned rays.
    const vec2 o{r.uniform(-2000, 22000), r.uniform(-2000, 17000)};
    const double a = (i % 10 == 0) ? (i % 4) * pi / 2 : r.uniform(-pi, pi);
    const ray ry{o, direction(a)};
    const double max_d = (i % 3 == 0) ? 5000.0 : no_hit;
    ray_hit best;
    for (const segment& e : edges) {
      const ray_hit h = ray_segment(ry, e);
      if (h.distance < best.distance) best = h;
    }
    for (const circle& c : circles) {
      const ray_hit h = ray_circle(ry, c);
      if (h.distance < best.distance) best = h;
    }
    if (best.distance > max_d) best = {};
    const ray_hit g = grid.cast(ry, max_d);
    INFO("ray " << i << " from " << o.x << "," << o.y << " angle " << a);
    REQUIRE(g.distance == best.distance);
    if (best.hit()) {
      ++hits;
      REQUIRE(g.normal.x == Approx(best.normal.x).margin(1e-9));
      REQUIRE(g.normal.y == Approx(best.normal.y).margin(1e-9));
    }
  }
  CHECK(hits > 10000);
}
