// Where the robot's centre may be: a grid over the world's bounds whose
// cells are free when a robot circle centred there clears every static
// surface and solid. Start poses are drawn from its "start region":
//   - with world::home: the free cells connected to home's cell;
//   - without: the largest connected free region that does not reach the
//     grid border (the inside of a building), if it has at least 10 % of
//     the cells of the largest region overall; else that largest region
//     (an open map). A closed box drawn with edges is its own, smaller
//     region, so it is never used.
// Built once at construction (allocates); queries do not allocate.
#pragma once

#include <cstdint>
#include <vector>

#include "rprime/sim/geometry.hpp"

namespace rprime::sim {

class world;

// A grid of the cells where the robot's centre can be (see above).
class free_space {
 public:
  free_space() = default;
  // Cell size: 50 mm, coarsened so the grid stays under ~250k cells.
  free_space(const world& w, double robot_radius_mm);

  // Cell edge, mm.
  [[nodiscard]] double cell_mm() const { return cell_; }
  // Cells along x.
  [[nodiscard]] int width() const { return nx_; }
  // Cells along y.
  [[nodiscard]] int height() const { return ny_; }
  // true when cell (ix, iy) is free (outside the grid: false).
  [[nodiscard]] bool free(int ix, int iy) const;
  // true when the cell containing p is in the start region.
  [[nodiscard]] bool in_start_region(vec2 p) const;
  // Centres of the start region's cells (empty: no free space).
  [[nodiscard]] const std::vector<vec2>& start_cells() const { return start_; }
  // true when world::home was set but lies in no free cell.
  [[nodiscard]] bool home_blocked() const { return home_blocked_; }

 private:
  [[nodiscard]] int index(int ix, int iy) const { return iy * nx_ + ix; }
  vec2 origin_;
  double cell_ = 50.0;
  int nx_ = 0;
  int ny_ = 0;
  std::vector<std::uint8_t> blocked_;   // 1 = blocked
  std::vector<std::uint8_t> region_;    // 1 = start region
  std::vector<vec2> start_;
  bool home_blocked_ = false;
};

}  // namespace rprime::sim
