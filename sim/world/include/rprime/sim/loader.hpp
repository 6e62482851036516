// World and robot files: TOML (toml++), and the LINES section of ARIA /
// MobileSim .map files. Formats: docs/WORLDS.md. Loaders may allocate and
// use exceptions internally; every failure comes back as a load_error that
// names the file, the line (1-based; 0 when the error is about the whole
// file) and what is wrong, in a posix::result. Never thrown to the caller.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "rprime/posix/result.hpp"
#include "rprime/sim/robot.hpp"
#include "rprime/sim/world.hpp"

namespace rprime::sim {

// Why a file could not be loaded, with its position.
struct load_error {
  std::string file;          // as given (or "<string>" for parse_* calls)
  std::uint32_t line = 0;    // 1-based, 0 = not tied to a line
  std::uint32_t column = 0;  // 1-based, 0 = unknown
  std::string message;       // what is wrong, e.g. "radius_mm: must be > 0 (got -5)"

  // "file:line:column: message" (line/column left out when 0).
  [[nodiscard]] std::string to_string() const;
};

// A loaded value or the reason it could not be loaded.
template <typename T>
using load_result = posix::result<T, load_error>;

// Largest file each loader reads, in bytes. Bigger files, and files that
// are not regular files (FIFOs, devices such as /dev/zero), are refused
// with a load_error before anything is parsed.
inline constexpr std::uintmax_t max_toml_bytes = std::uintmax_t{4} << 20;  // world and robot TOML files
inline constexpr std::uintmax_t max_map_bytes = std::uintmax_t{64} << 20;  // ARIA .map files (up to 8.4 M walls)

// What a world file may make the loader read.
struct load_options {
  // Follow a TOML world's `map = ...` include that resolves (after `..`
  // and symlinks) outside the world file's directory. Off by default: such
  // an include is refused with an error naming both paths.
  bool allow_outside_includes = false;
};

// Loads a world file: ".map" (any case) is read as an ARIA map, anything
// else as TOML. A TOML world's `map = "x.map"` imports that map's LINES
// (path relative to the TOML file, and inside its directory unless
// opts.allow_outside_includes) before its own shapes.
load_result<world> load_world(const std::filesystem::path& path, const load_options& opts);
// load_world(path, load_options{}): includes stay inside the file's directory.
load_result<world> load_world(const std::filesystem::path& path);
// The same from text. `source` names it in errors; `base_dir` resolves
// a TOML world's `map` key (and contains it; "" = the working directory).
load_result<world> parse_world_toml(std::string_view text, std::string_view source,
                                    const std::filesystem::path& base_dir = {}, const load_options& opts = {});
// ARIA map text: reads the LINES section (x1 y1 x2 y2 per line, mm) and
// the "Cairn: RobotHome x y th ..." line (sets world::home). Ignores DATA
// points, other sections and every other header line (bounds come from
// the lines). Zero-length lines are skipped.
load_result<world> parse_map(std::string_view text, std::string_view source);

// Loads a robot file (TOML). Missing keys keep robot_config{} (Pioneer 1).
load_result<robot_config> load_robot(const std::filesystem::path& path);
// The same from text; `source` names it in errors.
load_result<robot_config> parse_robot_toml(std::string_view text, std::string_view source);

// Directories searched for shipped worlds, in order:
//   $RPRIME_WORLDS_PATH (colon-separated), the source tree's sim/worlds
//   (baked in at build time), then relative to the running executable:
//   ../share/rprime/worlds, ../../sim/worlds, ../../../sim/worlds.
std::vector<std::filesystem::path> world_search_path();
// The same for robots (RPRIME_ROBOTS_PATH, sim/robots, share/rprime/robots).
std::vector<std::filesystem::path> robot_search_path();

// Resolves a shipped world by name ("corridor" or "corridor.toml"; also
// "<name>.map"). Returns: the file's path; a load_error naming the shipped
// worlds and the directories searched if there is none.
load_result<std::filesystem::path> find_world(std::string_view name);
// The same for a shipped robot ("pioneer1").
load_result<std::filesystem::path> find_robot(std::string_view name);

// `spec` is a path if it names an existing file or contains a '/' or ends
// in .toml or .map; otherwise a shipped world's name. Loads it.
load_result<world> open_world(std::string_view spec);
// The same with explicit load options (e.g. --allow-outside-includes).
load_result<world> open_world(std::string_view spec, const load_options& opts);
// The same for a robot file or a shipped robot's name.
load_result<robot_config> open_robot(std::string_view spec);

// Names of the shipped worlds found on world_search_path(), sorted, unique.
std::vector<std::string> list_worlds();

}  // namespace rprime::sim
