// 2D geometry for the simulator: vectors, segments, circles, and the ray and
// swept-circle queries the sonar model and the collision code are built on.
// Units: millimetres and radians. Host-only (double precision); no
// allocation; every function is pure and thread-safe.
#pragma once

#include <cmath>
#include <limits>

namespace rprime::sim {

// A point or vector in the plane, mm.
struct vec2 {
  double x = 0.0;  // mm
  double y = 0.0;  // mm

  // Component-wise sum.
  constexpr vec2 operator+(vec2 o) const { return {x + o.x, y + o.y}; }
  // Component-wise difference.
  constexpr vec2 operator-(vec2 o) const { return {x - o.x, y - o.y}; }
  // Scaled by k.
  constexpr vec2 operator*(double k) const { return {x * k, y * k}; }
  // Negated.
  constexpr vec2 operator-() const { return {-x, -y}; }
  // Exact equality.
  friend constexpr bool operator==(vec2, vec2) = default;
};

// Dot product.
constexpr double dot(vec2 a, vec2 b) { return a.x * b.x + a.y * b.y; }
// z of the cross product (> 0: b is counter-clockwise of a).
constexpr double cross(vec2 a, vec2 b) { return a.x * b.y - a.y * b.x; }
// Euclidean length.
inline double length(vec2 a) { return std::hypot(a.x, a.y); }
// Unit vector at angle `rad` from +x, counter-clockwise.
inline vec2 direction(double rad) { return {std::cos(rad), std::sin(rad)}; }
// `a` rotated counter-clockwise by `rad`.
inline vec2 rotate(vec2 a, double rad) {
  const double c = std::cos(rad), s = std::sin(rad);
  return {c * a.x - s * a.y, s * a.x + c * a.y};
}

// A line segment from a to b, mm.
struct segment {
  vec2 a;  // one end
  vec2 b;  // the other end
};

// A circle, mm.
struct circle {
  vec2 center;  // mm
  double radius = 0.0;  // mm, > 0
};

// An axis-aligned rectangle; min <= max component-wise.
struct rect {
  vec2 min;  // lower-left corner
  vec2 max;  // upper-right corner
  // true when p is inside or on the edge.
  [[nodiscard]] constexpr bool contains(vec2 p) const {
    return p.x >= min.x && p.x <= max.x && p.y >= min.y && p.y <= max.y;
  }
};

// A half-line from `origin` along the unit vector `dir`.
struct ray {
  vec2 origin;  // mm
  vec2 dir;  // pre: unit length
};

// Distance of a miss.
inline constexpr double no_hit = std::numeric_limits<double>::infinity();

// The first intersection of a ray with a shape.
struct ray_hit {
  double distance = no_hit;  // along the ray, mm, >= 0; no_hit if none
  vec2 normal;               // unit surface normal facing the ray's origin side
  // true when the ray hit.
  [[nodiscard]] bool hit() const { return distance != no_hit; }
};

// Ray against a segment. A ray parallel to the segment (including collinear)
// misses. Hits at the end points count.
// Returns: the hit, or distance == no_hit.
ray_hit ray_segment(const ray& r, const segment& s);

// Ray against a circle's boundary. An origin inside (or on) the circle hits
// at distance 0 with the normal pointing back along the ray.
// Returns: the hit, or distance == no_hit.
ray_hit ray_circle(const ray& r, const circle& c);

// Angle between the ray and the surface normal at the hit, in [0, pi/2]
// radians (0 = head-on). pre: h.hit().
inline double incidence(const ray& r, const ray_hit& h) {
  const double c = std::fabs(dot(r.dir, h.normal));
  return std::acos(c > 1.0 ? 1.0 : c);
}

// The point of `s` nearest to `p`.
vec2 closest_point(vec2 p, const segment& s);

// Distance from `p` to the segment, mm, >= 0.
inline double distance(vec2 p, const segment& s) { return length(p - closest_point(p, s)); }

// A circle of radius `radius` whose centre moves from `p` along the unit
// vector `dir`: how far it can travel before it touches the shape.
// Returns: the travel in [0, inf), 0 if it already touches or overlaps,
// no_hit if it never touches along this line. Motion that separates an
// overlapping pair (moving away) is not blocked: returns no_hit.
double sweep_circle_segment(vec2 p, vec2 dir, double radius, const segment& s);
// The same against a circle.
double sweep_circle_circle(vec2 p, vec2 dir, double radius, const circle& c);

// Wraps an angle into (-pi, pi].
double wrap_angle(double rad);

// π.
inline constexpr double pi = 3.14159265358979323846;
// Degrees to radians.
constexpr double deg_to_rad(double deg) { return deg * (pi / 180.0); }
// Radians to degrees.
constexpr double rad_to_deg(double rad) { return rad * (180.0 / pi); }

}  // namespace rprime::sim
