#include "rprime/sim/spatial_grid.hpp"

#include <algorithm>
#include <cmath>

namespace rprime::sim {
namespace {

constexpr double max_cells = 65536.0;

// true when segment e may touch the axis-aligned cell [lo, hi].
bool touches_cell(const segment& e, vec2 lo, vec2 hi) {
  const vec2 d = e.b - e.a;
  const vec2 k[4] = {lo, {hi.x, lo.y}, hi, {lo.x, hi.y}};
  int pos = 0, neg = 0;
  for (const vec2 c : k) {
    const double s = cross(d, c - e.a);
    pos += s >= 0 ? 1 : 0;
    neg += s <= 0 ? 1 : 0;
  }
  return pos > 0 && neg > 0;  // corners on both sides (or on) the line
}

// Distance along r to segment s, or no_hit (same rules as ray_segment).
inline double ray_segment_t(const ray& r, const segment& s) {
  const vec2 e = s.b - s.a;
  const double denom = cross(r.dir, e);
  if (std::fabs(denom) <= 1e-12 * (std::fabs(e.x) + std::fabs(e.y))) return no_hit;
  const vec2 ao = s.a - r.origin;
  const double t = cross(ao, e) / denom;
  const double u = cross(ao, r.dir) / denom;
  return (t < 0.0 || u < 0.0 || u > 1.0) ? no_hit : t;
}

}  // namespace

spatial_grid::spatial_grid(std::vector<segment> edges, std::vector<circle> circles, double cell_mm)
    : spatial_grid(std::make_shared<const std::vector<segment>>(std::move(edges)), std::move(circles), cell_mm) {}

const std::vector<segment>& spatial_grid::edges() const {
  static const std::vector<segment> none;
  return edges_ ? *edges_ : none;
}

spatial_grid::spatial_grid(std::shared_ptr<const std::vector<segment>> edges, std::vector<circle> circles,
                           double cell_mm)
    : edges_(std::move(edges)), circles_(std::move(circles)) {
  const std::vector<segment>& all = this->edges();
  if (all.empty() && circles_.empty()) return;
  rect ext{{no_hit, no_hit}, {-no_hit, -no_hit}};
  auto grow = [&](vec2 p) {
    ext.min = {std::min(ext.min.x, p.x), std::min(ext.min.y, p.y)};
    ext.max = {std::max(ext.max.x, p.x), std::max(ext.max.y, p.y)};
  };
  for (const segment& e : all) {
    grow(e.a);
    grow(e.b);
  }
  for (const circle& c : circles_) {
    grow(c.center - vec2{c.radius, c.radius});
    grow(c.center + vec2{c.radius, c.radius});
  }
  const double w = ext.max.x - ext.min.x, h = ext.max.y - ext.min.y;
  cell_ = std::max(cell_mm, std::sqrt(std::max(1.0, (w + 2 * cell_mm) * (h + 2 * cell_mm)) / max_cells));
  origin_ = ext.min - vec2{cell_, cell_};
  nx_ = static_cast<int>(std::floor(w / cell_)) + 3;
  ny_ = static_cast<int>(std::floor(h / cell_)) + 3;

  // Two passes: count per cell, then fill (CSR).
  std::vector<std::uint32_t> count(cell_count() + 1, 0);
  auto visit = [&](auto&& emit) {
    for (std::size_t i = 0; i < all.size(); ++i) {
      const segment& e = all[i];
      const rect bb{{std::min(e.a.x, e.b.x), std::min(e.a.y, e.b.y)}, {std::max(e.a.x, e.b.x), std::max(e.a.y, e.b.y)}};
      int x0 = 0, x1 = 0, y0 = 0, y1 = 0;
      if (!cells_of(bb, x0, x1, y0, y1)) continue;
      for (int iy = y0; iy <= y1; ++iy) {
        for (int ix = x0; ix <= x1; ++ix) {
          const vec2 lo = origin_ + vec2{ix * cell_, iy * cell_};
          if (touches_cell(e, lo, lo + vec2{cell_, cell_})) emit(iy * nx_ + ix, static_cast<std::uint32_t>(i));
        }
      }
    }
    for (std::size_t i = 0; i < circles_.size(); ++i) {
      const circle& c = circles_[i];
      int x0 = 0, x1 = 0, y0 = 0, y1 = 0;
      if (!cells_of({c.center - vec2{c.radius, c.radius}, c.center + vec2{c.radius, c.radius}}, x0, x1, y0, y1)) continue;
      for (int iy = y0; iy <= y1; ++iy) {
        for (int ix = x0; ix <= x1; ++ix) emit(iy * nx_ + ix, static_cast<std::uint32_t>(i) | circle_bit);
      }
    }
  };
  visit([&](int cell, std::uint32_t) { ++count[static_cast<std::size_t>(cell)]; });
  start_.assign(cell_count() + 1, 0);
  for (std::size_t c = 0; c < cell_count(); ++c) start_[c + 1] = start_[c] + count[c];
  items_.assign(start_.back(), 0);
  std::vector<std::uint32_t> fill(start_.begin(), start_.end() - 1);
  visit([&](int cell, std::uint32_t item) { items_[fill[static_cast<std::size_t>(cell)]++] = item; });
}

bool spatial_grid::cells_of(rect box, int& x0, int& x1, int& y0, int& y1) const {
  if (nx_ == 0) return false;
  x0 = static_cast<int>(std::floor((box.min.x - origin_.x) / cell_));
  x1 = static_cast<int>(std::floor((box.max.x - origin_.x) / cell_));
  y0 = static_cast<int>(std::floor((box.min.y - origin_.y) / cell_));
  y1 = static_cast<int>(std::floor((box.max.y - origin_.y) / cell_));
  if (x1 < 0 || y1 < 0 || x0 >= nx_ || y0 >= ny_) return false;
  x0 = std::max(x0, 0);
  y0 = std::max(y0, 0);
  x1 = std::min(x1, nx_ - 1);
  y1 = std::min(y1, ny_ - 1);
  return true;
}

void spatial_grid::test_item(std::uint32_t item, const ray& r, double& best_t, std::uint32_t& best_item) const {
  double t = no_hit;
  if ((item & circle_bit) != 0) {
    t = ray_circle(r, circles_[item & ~circle_bit]).distance;
  } else {
    t = ray_segment_t(r, (*edges_)[item]);
  }
  if (t < best_t) {
    best_t = t;
    best_item = item;
  }
}

ray_hit spatial_grid::brute_cast(const ray& r, double max_distance) const {
  ray_hit best;
  for (const segment& e : edges()) {
    const ray_hit h = ray_segment(r, e);
    if (h.distance < best.distance) best = h;
  }
  for (const circle& c : circles_) {
    const ray_hit h = ray_circle(r, c);
    if (h.distance < best.distance) best = h;
  }
  return best.distance <= max_distance ? best : ray_hit{};
}

ray_hit spatial_grid::cast(const ray& r, double max_distance) const {
  if (nx_ == 0) return {};
  const vec2 o = r.origin - origin_;
  int ix = static_cast<int>(std::floor(o.x / cell_));
  int iy = static_cast<int>(std::floor(o.y / cell_));
  if (ix < 0 || iy < 0 || ix >= nx_ || iy >= ny_) return brute_cast(r, max_distance);

  const int sx = r.dir.x > 0 ? 1 : -1;
  const int sy = r.dir.y > 0 ? 1 : -1;
  double tx = r.dir.x != 0.0 ? (((ix + (sx > 0 ? 1 : 0)) * cell_) - o.x) / r.dir.x : no_hit;
  double ty = r.dir.y != 0.0 ? (((iy + (sy > 0 ? 1 : 0)) * cell_) - o.y) / r.dir.y : no_hit;
  const double dx = r.dir.x != 0.0 ? cell_ / std::fabs(r.dir.x) : no_hit;
  const double dy = r.dir.y != 0.0 ? cell_ / std::fabs(r.dir.y) : no_hit;

  double best_t = no_hit;
  std::uint32_t best_item = 0;
  for (;;) {
    const auto c = static_cast<std::size_t>(iy) * static_cast<std::size_t>(nx_) + static_cast<std::size_t>(ix);
    for (std::uint32_t k = start_[c]; k < start_[c + 1]; ++k) test_item(items_[k], r, best_t, best_item);
    const double exit = std::min(tx, ty);
    if (best_t <= exit || exit > max_distance) break;
    if (tx < ty) {
      ix += sx;
      tx += dx;
      if (ix < 0 || ix >= nx_) break;
    } else {
      iy += sy;
      ty += dy;
      if (iy < 0 || iy >= ny_) break;
    }
  }
  if (best_t > max_distance) return {};
  if ((best_item & circle_bit) != 0) return ray_circle(r, circles_[best_item & ~circle_bit]);
  return ray_segment(r, (*edges_)[best_item]);
}

}  // namespace rprime::sim
