#include "rprime/sim/world.hpp"

#include <algorithm>
#include <cmath>

namespace rprime::sim {
namespace {

bool finite(vec2 p) {
  return std::isfinite(p.x) && std::isfinite(p.y) && std::fabs(p.x) <= max_coordinate_mm &&
         std::fabs(p.y) <= max_coordinate_mm;
}
bool finite(double v) { return std::isfinite(v) && std::fabs(v) <= max_coordinate_mm; }

void grow(rect& r, bool& any, vec2 p) {
  if (!any) {
    r = {p, p};
    any = true;
    return;
  }
  r.min = {std::min(r.min.x, p.x), std::min(r.min.y, p.y)};
  r.max = {std::max(r.max.x, p.x), std::max(r.max.y, p.y)};
}

}  // namespace

void corners(const box& b, vec2 out[4]) {
  const vec2 hx = rotate({b.half_size.x, 0.0}, b.angle_rad);
  const vec2 hy = rotate({0.0, b.half_size.y}, b.angle_rad);
  out[0] = b.center - hx - hy;
  out[1] = b.center + hx - hy;
  out[2] = b.center + hx + hy;
  out[3] = b.center - hx + hy;
}

const std::vector<segment>& world::edges() const {
  static const std::vector<segment> none;
  return edges_ ? *edges_ : none;
}

std::shared_ptr<const std::vector<segment>> world::shared_edges() const {
  return edges_ ? edges_ : std::make_shared<std::vector<segment>>();
}

std::vector<segment>& world::own_edges() {
  if (!edges_) {
    edges_ = std::make_shared<std::vector<segment>>();
  } else if (edges_.use_count() > 1) {
    edges_ = std::make_shared<std::vector<segment>>(*edges_);
  }
  return *edges_;
}

void world::reserve_segments(std::size_t n) {
  std::vector<segment>& e = own_edges();
  e.reserve(e.size() + n);
}

status world::add_segment(const segment& s) {
  if (!finite(s.a) || !finite(s.b) || s.a == s.b) return status::invalid_argument;
  std::vector<segment>& e = own_edges();
  // Before the box edges: moves only those (four a box).
  e.insert(e.begin() + static_cast<std::ptrdiff_t>(segment_count_), s);
  ++segment_count_;
  return status::ok;
}

status world::add_box(const box& b) {
  if (!finite(b.center) || !finite(b.half_size) || !std::isfinite(b.angle_rad) ||
      !(b.half_size.x > 0.0) || !(b.half_size.y > 0.0)) {
    return status::invalid_argument;
  }
  boxes_.push_back(b);
  vec2 c[4];
  corners(b, c);
  std::vector<segment>& e = own_edges();
  for (int i = 0; i < 4; ++i) e.push_back({c[i], c[(i + 1) % 4]});
  return status::ok;
}

status world::add_circle(const circle& c) {
  if (!finite(c.center) || !finite(c.radius) || !(c.radius > 0.0)) return status::invalid_argument;
  circles_.push_back(c);
  return status::ok;
}

status world::add_dynamic(const dynamic_obstacle& d) {
  if (!finite(d.radius_mm) || !(d.radius_mm > 0.0)) return status::invalid_argument;
  if (!std::isfinite(d.speed_mm_s) || d.speed_mm_s < 0.0 || d.speed_mm_s > 1000.0) {
    return status::invalid_argument;
  }
  if (!std::isfinite(d.keep_away_mm) || d.keep_away_mm < 0.0 || d.keep_away_mm > 2000.0) {
    return status::invalid_argument;
  }
  if (d.kind == dynamic_obstacle::motion::path) {
    if (d.waypoints.size() < 2) return status::invalid_argument;
    for (std::size_t i = 0; i < d.waypoints.size(); ++i) {
      if (!finite(d.waypoints[i])) return status::invalid_argument;
      if (i > 0 && d.waypoints[i] == d.waypoints[i - 1]) return status::invalid_argument;
    }
  } else {
    if (!finite(d.start) || !finite(d.area.min) || !finite(d.area.max)) return status::invalid_argument;
    if (!std::isfinite(d.mean_leg_s) || !(d.mean_leg_s > 0.0)) return status::invalid_argument;
    const rect inner{d.area.min + vec2{d.radius_mm, d.radius_mm}, d.area.max - vec2{d.radius_mm, d.radius_mm}};
    if (inner.min.x > inner.max.x || inner.min.y > inner.max.y || !inner.contains(d.start)) {
      return status::invalid_argument;
    }
  }
  dynamics_.push_back(d);
  return status::ok;
}

status world::set_bounds(const rect& r) {
  if (!finite(r.min) || !finite(r.max) || r.min.x > r.max.x || r.min.y > r.max.y) {
    return status::invalid_argument;
  }
  bounds_ = r;
  return status::ok;
}

rect world::bounds() const {
  if (bounds_) return *bounds_;
  rect r{};
  bool any = false;
  for (const segment& e : edges()) {
    grow(r, any, e.a);
    grow(r, any, e.b);
  }
  for (const circle& c : circles_) {
    grow(r, any, c.center - vec2{c.radius, c.radius});
    grow(r, any, c.center + vec2{c.radius, c.radius});
  }
  for (const dynamic_obstacle& d : dynamics_) {
    const vec2 rr{d.radius_mm, d.radius_mm};
    if (d.kind == dynamic_obstacle::motion::path) {
      for (const vec2 p : d.waypoints) {
        grow(r, any, p - rr);
        grow(r, any, p + rr);
      }
    } else {
      grow(r, any, d.area.min);
      grow(r, any, d.area.max);
    }
  }
  return r;
}

bool world::inside_solid(vec2 p) const {
  for (const box& b : boxes_) {
    const vec2 local = rotate(p - b.center, -b.angle_rad);
    if (std::fabs(local.x) <= b.half_size.x && std::fabs(local.y) <= b.half_size.y) return true;
  }
  for (const circle& c : circles_) {
    const vec2 d = p - c.center;
    if (dot(d, d) <= c.radius * c.radius) return true;
  }
  return false;
}

double world::static_clearance(vec2 p) const {
  double best = no_hit;
  for (const segment& e : edges()) best = std::min(best, distance(p, e));
  for (const circle& c : circles_) best = std::min(best, std::fabs(length(p - c.center) - c.radius));
  return best;
}

}  // namespace rprime::sim
