// The static 2D world (walls, boxes, pillars) and the specification of its
// dynamic obstacles (people). Units: mm, radians in memory (degrees only in
// files). A world is a value: build it once (loader or add_*), then hand a
// copy to a simulator. Copies share the edges (a map's millions of walls
// are stored once) until one of them adds geometry, which then copies them
// first. Not thread-safe to mutate while another thread copies or reads
// the same world object; copies may be read from any thread.
#pragma once

#include <cstddef>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "rprime/core/status.hpp"
#include "rprime/sim/geometry.hpp"
#include "rprime/sim/sonar_model.hpp"

namespace rprime::sim {

// Largest |coordinate| (and size) a world accepts, mm: 100 km.
inline constexpr double max_coordinate_mm = 1e8;

// A solid rectangle (a box, a desk), rotated by `angle_rad` about its
// centre. The space inside is never free.
struct box {
  vec2 center;  // mm
  vec2 half_size;          // half width (along its x) and half height, mm, > 0
  double angle_rad = 0.0;  // CCW
};

// The four corners of `b`, counter-clockwise.
void corners(const box& b, vec2 out[4]);

// A moving circular obstacle (a person).
struct dynamic_obstacle {
  // How the obstacle moves.
  enum class motion : std::uint8_t {
    path,         // follows `waypoints` at `speed_mm_s`
    random_walk,  // wanders inside `area` at `speed_mm_s`, seeded
  };
  std::string name;             // for logs; may be empty
  motion kind = motion::path;  // how it moves
  double radius_mm = 250.0;     // > 0
  double speed_mm_s = 400.0;    // [0, 1000]; people walk at <= ~500
  // A person stops (and a random walker turns) rather than come closer
  // than this to the robot's body; the robot can still drive into them.
  double keep_away_mm = 150.0;  // [0, 2000]
  // path: the route; the obstacle starts at waypoints[0]. With `loop` it
  // returns from the last point to the first, otherwise it walks back
  // (ping-pong). At least 2 points.
  std::vector<vec2> waypoints;
  bool loop = true;  // path: loop (else ping-pong)
  // random_walk: start point, area it stays inside (its whole circle), and
  // the mean time between random heading changes.
  vec2 start;
  rect area;  // random_walk: where it stays
  double mean_leg_s = 3.0;      // > 0
};

// The static geometry, the people and the sonar overrides of one world file.
class world {
 public:
  std::string name;         // e.g. "corridor"
  std::string description;  // one line, for --help and logs
  std::optional<vec2> home; // start poses must be reachable from here (.map RobotHome cairn)
  sonar_overrides sonar;    // the world file's [sonar] table

  // Each add_* checks its argument.
  // Returns: ok; invalid_argument on a degenerate shape (zero-length
  // segment, non-positive radius or size, non-finite coordinates or any
  // beyond max_coordinate_mm, a path
  // with < 2 points, a random walk whose area cannot hold its circle).
  status add_segment(const segment& s);
  // Adds a solid box (see add_segment for the checks).
  status add_box(const box& b);
  // Adds a solid circle (see add_segment for the checks).
  status add_circle(const circle& c);
  // Adds a person (see add_segment for the checks).
  status add_dynamic(const dynamic_obstacle& d);

  // Sets the bounding box explicitly (otherwise: the geometry's extent).
  // Returns: ok; invalid_argument if min > max.
  status set_bounds(const rect& r);

  // Reserves room for `n` more segments (a loader that knows the count
  // avoids regrowing a large vector).
  void reserve_segments(std::size_t n);

  // Segments, in the order added.
  [[nodiscard]] std::span<const segment> segments() const { return {edges().data(), segment_count_}; }
  // Boxes, in the order added.
  [[nodiscard]] const std::vector<box>& boxes() const { return boxes_; }
  // Static circles, in the order added.
  [[nodiscard]] const std::vector<circle>& circles() const { return circles_; }
  // People, in the order added.
  [[nodiscard]] const std::vector<dynamic_obstacle>& dynamics() const { return dynamics_; }

  // Every straight edge: the segments in the order added, then each box's
  // four edges, boxes in the order added.
  [[nodiscard]] const std::vector<segment>& edges() const;
  // The same storage, shared (what a spatial_grid indexes without a copy).
  [[nodiscard]] std::shared_ptr<const std::vector<segment>> shared_edges() const;

  // The explicit bounds, or the extent of all static and dynamic geometry;
  // an empty world has {{0,0},{0,0}}.
  [[nodiscard]] rect bounds() const;
  // true after set_bounds().
  [[nodiscard]] bool has_explicit_bounds() const { return bounds_.has_value(); }

  // true when `p` lies inside (or on) a box or a static circle.
  [[nodiscard]] bool inside_solid(vec2 p) const;

  // Distance from the point to the nearest static surface (edge or circle
  // boundary), mm; no_hit in an empty world. Solid interiors are not
  // considered (see inside_solid).
  [[nodiscard]] double static_clearance(vec2 p) const;

 private:
  std::vector<segment>& own_edges();  // edges_ unshared (copied first if shared), for adding

  std::vector<box> boxes_;
  std::vector<circle> circles_;
  std::vector<dynamic_obstacle> dynamics_;
  std::shared_ptr<std::vector<segment>> edges_;  // segments, then box edges; shared by copies; null: none
  std::size_t segment_count_ = 0;                // edges_[0 .. segment_count_) are the segments
  std::optional<rect> bounds_;
};

}  // namespace rprime::sim
