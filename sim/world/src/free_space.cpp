#include "rprime/sim/free_space.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>

#include "rprime/sim/world.hpp"

namespace rprime::sim {
namespace {

constexpr double base_cell_mm = 50.0;
constexpr double max_cells = 250000.0;
constexpr int margin_cells = 2;

}  // namespace

free_space::free_space(const world& w, double robot_radius_mm) {
  const rect b = w.bounds();
  const double wx = b.max.x - b.min.x, wy = b.max.y - b.min.y;
  cell_ = std::max(base_cell_mm, std::sqrt(std::max(wx * wy, 1.0) / max_cells));
  nx_ = static_cast<int>(std::ceil(wx / cell_)) + 2 * margin_cells;
  ny_ = static_cast<int>(std::ceil(wy / cell_)) + 2 * margin_cells;
  origin_ = b.min - vec2{margin_cells * cell_, margin_cells * cell_};
  const auto cells = static_cast<std::size_t>(nx_) * static_cast<std::size_t>(ny_);
  blocked_.assign(cells, 0);
  region_.assign(cells, 0);

  auto centre = [&](int ix, int iy) {
    return origin_ + vec2{(ix + 0.5) * cell_, (iy + 0.5) * cell_};
  };
  auto cell_range = [&](double lo, double hi, int n, int& a, int& z) {
    a = std::max(0, static_cast<int>(std::floor(lo / cell_)));
    z = std::min(n - 1, static_cast<int>(std::floor(hi / cell_)));
  };
  // Mark cells whose centre lies within the robot radius of `shape`, by
  // scanning only the shape's grown bounding box.
  auto mark = [&](rect box, auto&& is_blocked) {
    int x0 = 0, x1 = 0, y0 = 0, y1 = 0;
    cell_range(box.min.x - origin_.x, box.max.x - origin_.x, nx_, x0, x1);
    cell_range(box.min.y - origin_.y, box.max.y - origin_.y, ny_, y0, y1);
    for (int iy = y0; iy <= y1; ++iy) {
      for (int ix = x0; ix <= x1; ++ix) {
        std::uint8_t& c = blocked_[static_cast<std::size_t>(index(ix, iy))];
        if (c == 0 && is_blocked(centre(ix, iy))) c = 1;
      }
    }
  };
  const vec2 rr{robot_radius_mm, robot_radius_mm};
  for (const segment& e : w.edges()) {
    const rect bb{{std::min(e.a.x, e.b.x), std::min(e.a.y, e.b.y)}, {std::max(e.a.x, e.b.x), std::max(e.a.y, e.b.y)}};
    mark({bb.min - rr, bb.max + rr}, [&](vec2 p) { return distance(p, e) < robot_radius_mm; });
  }
  for (const circle& c : w.circles()) {
    const vec2 g{c.radius + robot_radius_mm, c.radius + robot_radius_mm};
    mark({c.center - g, c.center + g}, [&](vec2 p) { return length(p - c.center) < c.radius + robot_radius_mm; });
  }
  for (const box& bx : w.boxes()) {
    vec2 k[4];
    corners(bx, k);
    rect bb{k[0], k[0]};
    for (const vec2 p : k) {
      bb.min = {std::min(bb.min.x, p.x), std::min(bb.min.y, p.y)};
      bb.max = {std::max(bb.max.x, p.x), std::max(bb.max.y, p.y)};
    }
    mark(bb, [&](vec2 p) { return w.inside_solid(p); });
  }

  // Connected components of free cells (4-neighbour flood fill).
  std::vector<int> label(cells, -1);
  std::vector<std::size_t> sizes;
  std::vector<bool> touches_border;
  std::vector<int> stack;
  for (int start = 0; start < nx_ * ny_; ++start) {
    if (blocked_[static_cast<std::size_t>(start)] != 0 || label[static_cast<std::size_t>(start)] >= 0) continue;
    const int id = static_cast<int>(sizes.size());
    sizes.push_back(0);
    touches_border.push_back(false);
    stack.assign(1, start);
    label[static_cast<std::size_t>(start)] = id;
    while (!stack.empty()) {
      const int c = stack.back();
      stack.pop_back();
      ++sizes.back();
      const int ix = c % nx_, iy = c / nx_;
      if (ix == 0 || iy == 0 || ix == nx_ - 1 || iy == ny_ - 1) touches_border.back() = true;
      const int nb[4][2] = {{ix - 1, iy}, {ix + 1, iy}, {ix, iy - 1}, {ix, iy + 1}};
      for (const auto& n : nb) {
        if (n[0] < 0 || n[1] < 0 || n[0] >= nx_ || n[1] >= ny_) continue;
        const auto k = static_cast<std::size_t>(index(n[0], n[1]));
        if (blocked_[k] != 0 || label[k] >= 0) continue;
        label[k] = id;
        stack.push_back(index(n[0], n[1]));
      }
    }
  }

  int chosen = -1;
  if (w.home) {
    const int hx = static_cast<int>(std::floor((w.home->x - origin_.x) / cell_));
    const int hy = static_cast<int>(std::floor((w.home->y - origin_.y) / cell_));
    if (free(hx, hy)) {
      chosen = label[static_cast<std::size_t>(index(hx, hy))];
    } else {
      home_blocked_ = true;
    }
  }
  if (chosen < 0) {
    std::size_t best_any = 0, best_inner = 0;
    int any_id = -1, inner_id = -1;
    for (std::size_t i = 0; i < sizes.size(); ++i) {
      if (sizes[i] > best_any) {
        best_any = sizes[i];
        any_id = static_cast<int>(i);
      }
      if (!touches_border[i] && sizes[i] > best_inner) {
        best_inner = sizes[i];
        inner_id = static_cast<int>(i);
      }
    }
    chosen = (inner_id >= 0 && best_inner * 10 >= best_any) ? inner_id : any_id;
  }
  if (chosen < 0) return;
  for (int iy = 0; iy < ny_; ++iy) {
    for (int ix = 0; ix < nx_; ++ix) {
      const auto k = static_cast<std::size_t>(index(ix, iy));
      if (label[k] == chosen) {
        region_[k] = 1;
        start_.push_back(centre(ix, iy));
      }
    }
  }
}

bool free_space::free(int ix, int iy) const {
  if (ix < 0 || iy < 0 || ix >= nx_ || iy >= ny_) return false;
  return blocked_[static_cast<std::size_t>(index(ix, iy))] == 0;
}

bool free_space::in_start_region(vec2 p) const {
  if (nx_ == 0) return false;
  const int ix = static_cast<int>(std::floor((p.x - origin_.x) / cell_));
  const int iy = static_cast<int>(std::floor((p.y - origin_.y) / cell_));
  if (ix < 0 || iy < 0 || ix >= nx_ || iy >= ny_) return false;
  return region_[static_cast<std::size_t>(index(ix, iy))] != 0;
}

}  // namespace rprime::sim
