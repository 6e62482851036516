#include "rprime/sim/geometry.hpp"

#include <cmath>
#include <initializer_list>

namespace rprime::sim {
namespace {

constexpr double parallel_eps = 1e-12;

vec2 unit(vec2 a) {
  const double l = length(a);
  return l > 0.0 ? a * (1.0 / l) : vec2{};
}

}  // namespace

ray_hit ray_segment(const ray& r, const segment& s) {
  const vec2 e = s.b - s.a;
  const double denom = cross(r.dir, e);
  if (std::fabs(denom) <= parallel_eps * (std::fabs(e.x) + std::fabs(e.y))) return {};
  const vec2 ao = s.a - r.origin;
  const double t = cross(ao, e) / denom;
  const double u = cross(ao, r.dir) / denom;
  if (t < 0.0 || u < 0.0 || u > 1.0) return {};
  vec2 n = unit({-e.y, e.x});
  if (dot(n, r.dir) > 0.0) n = -n;
  return {t, n};
}

ray_hit ray_circle(const ray& r, const circle& c) {
  const vec2 m = r.origin - c.center;
  const double b = dot(m, r.dir);
  const double cc = dot(m, m) - c.radius * c.radius;
  if (cc <= 0.0) return {0.0, -r.dir};
  if (b > 0.0) return {};
  const double disc = b * b - cc;
  if (disc < 0.0) return {};
  const double t = -b - std::sqrt(disc);
  const double tt = t < 0.0 ? 0.0 : t;
  return {tt, unit(r.origin + r.dir * tt - c.center)};
}

vec2 closest_point(vec2 p, const segment& s) {
  const vec2 e = s.b - s.a;
  const double ee = dot(e, e);
  if (ee <= 0.0) return s.a;
  double u = dot(p - s.a, e) / ee;
  u = u < 0.0 ? 0.0 : (u > 1.0 ? 1.0 : u);
  return s.a + e * u;
}

double sweep_circle_circle(vec2 p, vec2 dir, double radius, const circle& c) {
  const circle grown{c.center, c.radius + radius};
  const vec2 m = p - c.center;
  if (dot(m, m) <= grown.radius * grown.radius) {
    return dot(dir, m) >= 0.0 ? no_hit : 0.0;  // touching: only approach is blocked
  }
  const ray_hit h = ray_circle({p, dir}, grown);
  return h.distance;
}

double sweep_circle_segment(vec2 p, vec2 dir, double radius, const segment& s) {
  const vec2 q = closest_point(p, s);
  const vec2 away = p - q;
  if (dot(away, away) <= radius * radius) {
    return dot(dir, away) >= 0.0 ? no_hit : 0.0;
  }
  // Minkowski sum of the segment and the disc: two offset sides and two
  // end caps. The first contact is the nearest of the four.
  double best = no_hit;
  const vec2 n = unit({-(s.b.y - s.a.y), s.b.x - s.a.x}) * radius;
  for (const vec2 off : {n, -n}) {
    const ray_hit h = ray_segment({p, dir}, {s.a + off, s.b + off});
    if (h.distance < best) best = h.distance;
  }
  for (const vec2 end : {s.a, s.b}) {
    const ray_hit h = ray_circle({p, dir}, {end, radius});
    if (h.distance < best) best = h.distance;
  }
  return best;
}

double wrap_angle(double rad) {
  double a = std::remainder(rad, 2.0 * pi);
  if (a <= -pi) a += 2.0 * pi;
  return a;
}

}  // namespace rprime::sim
