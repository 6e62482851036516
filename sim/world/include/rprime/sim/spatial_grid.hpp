// A uniform grid over the static geometry (edges and circles), so a sonar
// ray or a collision sweep tests only the shapes near it instead of all of
// them. Built once (allocates); queries do not allocate.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "rprime/sim/geometry.hpp"

namespace rprime::sim {

// A uniform grid over the static shapes, for fast ray casts and contact
// queries. Immutable after construction.
class spatial_grid {
 public:
  // An item is an edge index, or a circle index with circle_bit set.
  static constexpr std::uint32_t circle_bit = 0x80000000u;

  spatial_grid() = default;
  // Shares the edges (a world's shared_edges(): no copy) and copies the
  // circles. Covers their extent (grown by one cell) with cells of about
  // `cell_mm`, coarsened so there are at most ~65k cells.
  spatial_grid(std::shared_ptr<const std::vector<segment>> edges, std::vector<circle> circles,
               double cell_mm = 500.0);
  // The same, taking the edges.
  spatial_grid(std::vector<segment> edges, std::vector<circle> circles, double cell_mm = 500.0);

  // The nearest static hit along `r` within max_distance (no_hit beyond).
  // Returns the same hit as testing every shape, including the normal.
  [[nodiscard]] ray_hit cast(const ray& r, double max_distance) const;

  // Calls f(item) for every item whose cells overlap `box` (an item may be
  // visited more than once; none when box is beyond every shape).
  template <typename F>
  void for_each_near(rect box, F&& f) const {
    int x0 = 0, x1 = 0, y0 = 0, y1 = 0;
    if (!cells_of(box, x0, x1, y0, y1)) return;
    for (int iy = y0; iy <= y1; ++iy) {
      for (int ix = x0; ix <= x1; ++ix) {
        const auto c = static_cast<std::size_t>(iy) * static_cast<std::size_t>(nx_) + static_cast<std::size_t>(ix);
        for (std::uint32_t k = start_[c]; k < start_[c + 1]; ++k) f(items_[k]);
      }
    }
  }

  // The edges, as given.
  [[nodiscard]] const std::vector<segment>& edges() const;
  // The circles, as given.
  [[nodiscard]] const std::vector<circle>& circles() const { return circles_; }
  // Cell edge, mm.
  [[nodiscard]] double cell_mm() const { return cell_; }
  // Cells in the grid.
  [[nodiscard]] std::size_t cell_count() const { return static_cast<std::size_t>(nx_) * static_cast<std::size_t>(ny_); }

 private:
  bool cells_of(rect box, int& x0, int& x1, int& y0, int& y1) const;
  ray_hit brute_cast(const ray& r, double max_distance) const;
  void test_item(std::uint32_t item, const ray& r, double& best_t, std::uint32_t& best_item) const;

  std::shared_ptr<const std::vector<segment>> edges_;  // null: none
  std::vector<circle> circles_;
  vec2 origin_;
  double cell_ = 500.0;
  int nx_ = 0;
  int ny_ = 0;
  std::vector<std::uint32_t> start_;  // CSR: items of cell c are items_[start_[c] .. start_[c+1])
  std::vector<std::uint32_t> items_;
};

}  // namespace rprime::sim
