#include <catch2/catch.hpp>

#include "rprime/sim/geometry.hpp"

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
