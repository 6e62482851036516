// The view's wire formats (docs/VIEW.md).
//   snapshot_json: one frame of the /events stream, schema "rprime-view/1".
//   world_json:    the map at /world.json: the keys of a run folder's
//                  world.json (segments, boxes, circles, dynamic_paths,
//                  bounds; mm) plus, live, "robot" (radius, sonar poses).
// A change that removes or renames a key bumps the schema's number; new
// keys may appear within a version.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "rprime/sim/simulator.hpp"
#include "rprime/sim/world.hpp"
#include "rprime/view/snapshot.hpp"

namespace rprime::view {

// The stream's schema name and version.
inline constexpr const char* schema = "rprime-view/1";

// One frame as JSON (keys in a fixed order).
nlohmann::ordered_json snapshot_json(const snapshot& s);

// The world's static geometry and people's paths (the run folder's
// world.json format).
nlohmann::ordered_json world_json(const sim::world& w);
// The same for a simulator's world, with "robot": {name, radius_mm,
// cone_half_angle_deg, max_range_mm, sonars: [[x_mm, y_mm, theta_deg]...]}.
nlohmann::ordered_json world_json(const sim::simulator& s);

// world_json(w).dump(), made without the document: a map's millions of
// segments cost their text only (about 20 bytes each), in one string of
// exactly its size.
std::string world_json_text(const sim::world& w);
// world_json(s).dump(), the same way.
std::string world_json_text(const sim::simulator& s);

}  // namespace rprime::view
