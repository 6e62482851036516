// Finding shipped worlds and robots by name.
#include <algorithm>
#include <cstdlib>
#include <set>
#include <system_error>

#include "rprime/posix/process.hpp"
#include "rprime/sim/loader.hpp"

namespace rprime::sim {
namespace fs = std::filesystem;
namespace {

// `env`'s folders (':'-separated), then <data_dir>/`kind`: the installed
// share/rprime/<kind> of the running program's prefix, or the build tree's
// (which links to the source tree's sim/<kind>).
std::vector<fs::path> search_path(const char* env, const char* kind) {
  std::vector<fs::path> out;
  if (const char* e = std::getenv(env); e != nullptr && *e != '\0') {
    std::string_view rest(e);
    while (!rest.empty()) {
      const std::size_t c = rest.find(':');
      const std::string_view part = rest.substr(0, c);
      if (!part.empty()) out.emplace_back(std::string(part));
      if (c == std::string_view::npos) break;
      rest.remove_prefix(c + 1);
    }
  }
  if (const std::string data = posix::data_dir(); !data.empty()) {
    const fs::path n = (fs::path(data) / kind).lexically_normal();
    if (std::find(out.begin(), out.end(), n) == out.end()) out.push_back(n);
  }
  return out;
}

// The stems of the files in `dirs` with one of `exts`, sorted, unique.
std::vector<std::string> names_in(const std::vector<fs::path>& dirs, std::initializer_list<const char*> exts) {
  std::set<std::string> names;
  for (const fs::path& d : dirs) {
    std::error_code ec;
    for (fs::directory_iterator it(d, ec), end; !ec && it != end; it.increment(ec)) {
      const fs::path& p = it->path();
      const std::string ext = p.extension().string();
      if (std::any_of(exts.begin(), exts.end(), [&](const char* e) { return ext == e; })) {
        names.insert(p.stem().string());
      }
    }
  }
  return {names.begin(), names.end()};
}

load_result<fs::path> find_in(std::string_view name, const std::vector<fs::path>& dirs, const char* what,
                              std::initializer_list<const char*> exts) {
  if (name.empty() || name.find('/') != std::string_view::npos) {
    return load_error{std::string(name), 0, 0, std::string("not a ") + what + " name (names have no '/')"};
  }
  for (const fs::path& d : dirs) {
    std::error_code ec;
    const fs::path plain = d / std::string(name);
    if (plain.has_extension() && fs::is_regular_file(plain, ec)) return plain.lexically_normal();
    for (const char* ext : exts) {
      std::string file(name);
      file.append(ext);
      const fs::path p = d / file;
      if (fs::is_regular_file(p, ec)) return p.lexically_normal();
    }
  }
  std::string msg = "no shipped ";
  msg.append(what).append(" by that name");
  const std::vector<std::string> known = names_in(dirs, exts);
  for (std::size_t i = 0; i < known.size(); ++i) msg.append(i == 0 ? " (there are: " : ", ").append(known[i]);
  if (!known.empty()) msg += ')';
  msg += "; searched:";
  for (const fs::path& d : dirs) msg.append(1, ' ').append(d.lexically_normal().string());
  if (dirs.empty()) msg += " (nothing)";
  return load_error{std::string(name), 0, 0, msg};
}

bool looks_like_path(std::string_view spec) {
  std::error_code ec;
  if (fs::is_regular_file(fs::path(std::string(spec)), ec)) return true;
  if (spec.find('/') != std::string_view::npos) return true;
  const auto ends = [&](std::string_view suf) {
    return spec.size() >= suf.size() && spec.substr(spec.size() - suf.size()) == suf;
  };
  return ends(".toml") || ends(".map") || ends(".MAP");
}

}  // namespace

std::vector<fs::path> world_search_path() {
  return search_path("RPRIME_WORLDS_PATH", "worlds");
}

std::vector<fs::path> robot_search_path() {
  return search_path("RPRIME_ROBOTS_PATH", "robots");
}

load_result<fs::path> find_world(std::string_view name) {
  return find_in(name, world_search_path(), "world", {".toml", ".map"});
}

load_result<fs::path> find_robot(std::string_view name) {
  return find_in(name, robot_search_path(), "robot", {".toml"});
}

load_result<world> open_world(std::string_view spec) { return open_world(spec, load_options{}); }

load_result<world> open_world(std::string_view spec, const load_options& opts) {
  if (looks_like_path(spec)) return load_world(fs::path(std::string(spec)), opts);
  load_result<fs::path> p = find_world(spec);
  if (!p.ok()) return p.error();
  return load_world(p.value(), opts);
}

load_result<robot_config> open_robot(std::string_view spec) {
  if (looks_like_path(spec)) return load_robot(fs::path(std::string(spec)));
  load_result<fs::path> p = find_robot(spec);
  if (!p.ok()) return p.error();
  return load_robot(p.value());
}

std::vector<std::string> list_worlds() { return names_in(world_search_path(), {".toml", ".map"}); }

}  // namespace rprime::sim
