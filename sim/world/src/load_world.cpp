#include <algorithm>
#include <cctype>
#include <fstream>

#include "rprime/sim/loader.hpp"
#include "toml_reader.hpp"

namespace rprime::sim {
namespace {

using namespace detail;

std::string label(std::string_view kind, std::size_t i) {
  return std::string(kind) + "[" + std::to_string(i) + "]";
}

void read_walls(const toml::table& root, world& w) {
  const toml::array* walls = opt_table_array(root, "wall");
  if (walls == nullptr) return;
  for (std::size_t i = 0; i < walls->size(); ++i) {
    const toml::table& t = *walls->get(i)->as_table();
    const std::string what = label("wall", i);
    only_keys(t, {"points", "closed"}, what);
    const toml::node* pts = t.get("points");
    if (pts == nullptr) fail(t.source(), what + ".points: missing (required)");
    const auto* arr = pts->as_array();
    if (arr == nullptr || arr->size() < 2) fail(pts->source(), what + ".points: expected at least 2 [x, y] points");
    std::vector<vec2> p;
    for (std::size_t k = 0; k < arr->size(); ++k) p.push_back(point(*arr->get(k), what + ".points[" + std::to_string(k) + "]"));
    if (opt_bool(t, "closed", what + ".closed").value_or(false)) {
      if (p.size() < 3) fail(pts->source(), what + ": a closed wall needs at least 3 points");
      p.push_back(p.front());
    }
    for (std::size_t k = 1; k < p.size(); ++k) {
      if (p[k] == p[k - 1]) {
        fail(arr->get(std::min(k, arr->size() - 1))->source(),
             what + ".points[" + std::to_string(k) + "]: repeats the previous point (zero-length wall)");
      }
      if (w.add_segment({p[k - 1], p[k]}) != core::status::ok) fail(t.source(), what + ": invalid segment");
    }
  }
}

void read_boxes(const toml::table& root, world& w) {
  const toml::array* boxes = opt_table_array(root, "box");
  if (boxes == nullptr) return;
  for (std::size_t i = 0; i < boxes->size(); ++i) {
    const toml::table& t = *boxes->get(i)->as_table();
    const std::string what = label("box", i);
    only_keys(t, {"center", "size", "angle_deg", "min", "max"}, what);
    box b;
    if (t.contains("min") || t.contains("max")) {
      if (t.contains("center") || t.contains("size") || t.contains("angle_deg")) {
        fail(t.source(), what + ": give either min/max or center/size[/angle_deg], not both");
      }
      const vec2 lo = need_point(t, "min", what + ".min"), hi = need_point(t, "max", what + ".max");
      if (!(hi.x > lo.x && hi.y > lo.y)) fail(t.get("max")->source(), what + ".max: must be above and right of min");
      b.center = (lo + hi) * 0.5;
      b.half_size = (hi - lo) * 0.5;
    } else {
      b.center = need_point(t, "center", what + ".center");
      const vec2 size = need_point(t, "size", what + ".size");
      if (!(size.x > 0 && size.y > 0)) fail(t.get("size")->source(), what + ".size: both sides must be > 0 mm");
      b.half_size = size * 0.5;
      b.angle_rad = deg_to_rad(opt_number(t, "angle_deg", what + ".angle_deg").value_or(0.0));
    }
    if (w.add_box(b) != core::status::ok) fail(t.source(), what + ": invalid box (sizes must be > 0 and <= 1e8 mm)");
  }
}

void read_circles(const toml::table& root, world& w) {
  const toml::array* circles = opt_table_array(root, "circle");
  if (circles == nullptr) return;
  for (std::size_t i = 0; i < circles->size(); ++i) {
    const toml::table& t = *circles->get(i)->as_table();
    const std::string what = label("circle", i);
    only_keys(t, {"center", "radius_mm"}, what);
    const vec2 c = need_point(t, "center", what + ".center");
    const double r = need_number(t, "radius_mm", what + ".radius_mm");
    if (!(r > 0)) fail(t.get("radius_mm")->source(), what + ".radius_mm: must be > 0");
    if (w.add_circle({c, r}) != core::status::ok) fail(t.source(), what + ".radius_mm: must be in (0, 1e8] mm");
  }
}

void read_people(const toml::table& root, world& w) {
  const toml::array* people = opt_table_array(root, "person");
  if (people == nullptr) return;
  for (std::size_t i = 0; i < people->size(); ++i) {
    const toml::table& t = *people->get(i)->as_table();
    const std::string what = label("person", i);
    only_keys(t, {"name", "radius_mm", "speed_mm_s", "keep_away_mm", "path", "loop", "random_walk"}, what);
    dynamic_obstacle d;
    d.name = opt_string(t, "name", what + ".name").value_or("");
    d.radius_mm = opt_number(t, "radius_mm", what + ".radius_mm").value_or(d.radius_mm);
    if (!(d.radius_mm > 0)) fail(t.get("radius_mm")->source(), what + ".radius_mm: must be > 0");
    d.speed_mm_s = opt_number(t, "speed_mm_s", what + ".speed_mm_s").value_or(d.speed_mm_s);
    if (d.speed_mm_s < 0 || d.speed_mm_s > 1000) {
      fail(t.get("speed_mm_s")->source(), what + ".speed_mm_s: must be in [0, 1000] mm/s");
    }
    d.keep_away_mm = opt_number(t, "keep_away_mm", what + ".keep_away_mm").value_or(d.keep_away_mm);
    if (d.keep_away_mm < 0 || d.keep_away_mm > 2000) {
      fail(t.get("keep_away_mm")->source(), what + ".keep_away_mm: must be in [0, 2000] mm");
    }
    const toml::node* path = t.get("path");
    const toml::table* walk = opt_table(t, "random_walk", what + ".random_walk");
    if ((path == nullptr) == (walk == nullptr)) fail(t.source(), what + ": give exactly one of path or random_walk");
    if (path != nullptr) {
      const auto* arr = path->as_array();
      if (arr == nullptr || arr->size() < 2) fail(path->source(), what + ".path: expected at least 2 [x, y] points");
      d.kind = dynamic_obstacle::motion::path;
      for (std::size_t k = 0; k < arr->size(); ++k) {
        const vec2 p = point(*arr->get(k), what + ".path[" + std::to_string(k) + "]");
        if (!d.waypoints.empty() && d.waypoints.back() == p) {
          fail(arr->get(k)->source(), what + ".path[" + std::to_string(k) + "]: repeats the previous point");
        }
        d.waypoints.push_back(p);
      }
      d.loop = opt_bool(t, "loop", what + ".loop").value_or(true);
      // A loop closes by itself: a last point equal to the first would be a
      // zero-length leg, where the person stops for good.
      if (d.loop && d.waypoints.back() == d.waypoints.front()) {
        fail(arr->get(arr->size() - 1)->source(), what + ".path[" + std::to_string(arr->size() - 1) +
                                                      "]: repeats path[0] (a loop closes by itself; or loop = false)");
      }
    } else {
      if (t.contains("loop")) fail(t.get("loop")->source(), what + ".loop: only for a path");
      const std::string wn = what + ".random_walk";
      only_keys(*walk, {"min", "max", "start", "mean_leg_s"}, wn);
      d.kind = dynamic_obstacle::motion::random_walk;
      d.area = {need_point(*walk, "min", wn + ".min"), need_point(*walk, "max", wn + ".max")};
      d.start = opt_point(*walk, "start", wn + ".start").value_or((d.area.min + d.area.max) * 0.5);
      d.mean_leg_s = opt_number(*walk, "mean_leg_s", wn + ".mean_leg_s").value_or(d.mean_leg_s);
      if (!(d.mean_leg_s > 0)) fail(walk->get("mean_leg_s")->source(), wn + ".mean_leg_s: must be > 0 s");
      const vec2 rr{d.radius_mm, d.radius_mm};
      const rect inner{d.area.min + rr, d.area.max - rr};
      if (inner.min.x > inner.max.x || inner.min.y > inner.max.y) {
        fail(walk->source(), wn + ": the area is too small for a circle of radius " + std::to_string(d.radius_mm) + " mm");
      }
      if (!inner.contains(d.start)) {
        fail(walk->source(), wn + ".start: the person's whole circle must start inside min..max");
      }
    }
    if (w.add_dynamic(d) != core::status::ok) fail(t.source(), what + ": invalid person");
  }
}

bool ends_with_map(const std::filesystem::path& p) {
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext == ".map";
}

// A scripted person must be able to walk its route: its circle may not
// start on, or sweep through, a wall, box or pillar. Returns the index of
// the first bad waypoint (the start of the bad leg), or -1.
long blocked_waypoint(const world& w, const dynamic_obstacle& d) {
  const auto touches = [&](vec2 p) {
    return w.static_clearance(p) < d.radius_mm || w.inside_solid(p);
  };
  const std::size_t n = d.waypoints.size();
  if (n == 0) return -1;  // a path has >= 2 points; random walks have none
  const std::size_t legs = d.loop ? n : n - 1;
  for (std::size_t k = 0; k < n; ++k) {
    if (touches(d.waypoints[k])) return static_cast<long>(k);
  }
  for (std::size_t k = 0; k < legs; ++k) {
    const vec2 a = d.waypoints[k], b = d.waypoints[(k + 1) % n];
    const double len = length(b - a);
    const vec2 dir = (b - a) * (1.0 / len);
    for (const segment& e : w.edges()) {
      if (sweep_circle_segment(a, dir, d.radius_mm, e) < len) return static_cast<long>(k);
    }
    for (const circle& c : w.circles()) {
      if (sweep_circle_circle(a, dir, d.radius_mm, c) < len) return static_cast<long>(k);
    }
  }
  return -1;
}

void check_routes(const toml::table& root, const world& w) {
  const toml::array* people = opt_table_array(root, "person");
  if (people == nullptr) return;
  for (std::size_t i = 0; i < w.dynamics().size() && i < people->size(); ++i) {
    const dynamic_obstacle& d = w.dynamics()[i];
    if (d.kind != dynamic_obstacle::motion::path) continue;
    const long k = blocked_waypoint(w, d);
    if (k < 0) continue;
    const toml::node* path = people->get(i)->as_table()->get("path");
    const toml::node* where = path->as_array()->get(static_cast<std::size_t>(k));
    fail(where->source(), label("person", i) + ".path[" + std::to_string(k) +
                              "]: the person's circle hits a wall, box or pillar there or on the way to the next point");
  }
}

// Where an include really is: `..` and symlinks resolved (as far as the
// path exists). Throws std::filesystem_error on OS failures.
std::filesystem::path resolved(const std::filesystem::path& p) {
  return std::filesystem::weakly_canonical(std::filesystem::absolute(p));
}

// true when `p` is `dir` or below it (both resolved).
bool inside(const std::filesystem::path& p, const std::filesystem::path& dir) {
  const std::filesystem::path rel = p.lexically_relative(dir);
  if (rel.empty() || rel.is_absolute()) return false;
  const auto first = *rel.begin();
  return first != "..";
}

world read_world(const toml::table& root, std::string_view source, const std::filesystem::path& base_dir,
                 const load_options& opts) {
  only_keys(root, {"name", "description", "map", "home", "bounds", "sonar", "wall", "box", "circle", "person"},
            "the world file");
  world w;
  if (auto m = opt_string(root, "map", "map")) {
    std::filesystem::path p(*m);
    if (p.is_relative()) p = base_dir / p;
    if (!ends_with_map(p)) fail(root.get("map")->source(), "map: must name an ARIA .map file (got '" + *m + "')");
    if (!opts.allow_outside_includes) {
      const std::filesystem::path dir = resolved(base_dir.empty() ? std::filesystem::path(".") : base_dir);
      const std::filesystem::path real = resolved(p);
      if (!inside(real, dir)) {
        fail(root.get("map")->source(), "map: '" + *m + "' is '" + real.string() +
                                            "', outside the world file's directory '" + dir.string() +
                                            "' (includes are followed only inside it; "
                                            "--allow-outside-includes lifts this)");
      }
    }
    load_result<world> imported = load_world(p, opts);
    if (!imported.ok()) {
      fail(root.get("map")->source(), "map: cannot import '" + p.string() + "': " + imported.error().to_string());
    }
    w = std::move(imported).value();
  }
  w.name = opt_string(root, "name", "name").value_or(w.name);
  if (w.name.empty()) w.name = std::filesystem::path(std::string(source)).stem().string();
  w.description = opt_string(root, "description", "description").value_or(w.description);
  if (auto h = opt_point(root, "home", "home")) w.home = *h;
  if (const toml::table* b = opt_table(root, "bounds", "bounds")) {
    only_keys(*b, {"min", "max"}, "bounds");
    const rect r{need_point(*b, "min", "bounds.min"), need_point(*b, "max", "bounds.max")};
    if (w.set_bounds(r) != core::status::ok) fail(b->source(), "bounds: max must be above and right of min");
  }
  if (const toml::table* s = opt_table(root, "sonar", "sonar")) w.sonar = read_sonar(*s, "sonar");
  read_walls(root, w);
  read_boxes(root, w);
  read_circles(root, w);
  read_people(root, w);
  check_routes(root, w);
  if (w.edges().empty() && w.circles().empty()) fail(root.source(), "the world has no walls, boxes or circles");
  return w;
}

}  // namespace

std::string load_error::to_string() const {
  std::string s = file;
  if (line > 0) {
    s.append(1, ':').append(std::to_string(line));
    if (column > 0) s.append(1, ':').append(std::to_string(column));
  }
  s.append(": ").append(message);
  return s;
}

load_result<world> parse_world_toml(std::string_view text, std::string_view source,
                                    const std::filesystem::path& base_dir, const load_options& opts) {
  return guarded<world>(source, [&]() -> load_result<world> {
    if (text.size() > max_toml_bytes) {
      return load_error{std::string(source), 0, 0,
                        "too large for a world file (" + std::to_string(text.size()) + " bytes, limit " +
                            std::to_string(max_toml_bytes) + ")"};
    }
    const toml::table root = toml::parse(text, source);
    return read_world(root, source, base_dir, opts);
  });
}

namespace detail {

load_result<std::string> slurp(const std::filesystem::path& path, std::uintmax_t max_bytes) {
  std::error_code ec;
  const auto st = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(st)) {
    return load_error{path.string(), 0, 0, "no such file"};
  }
  if (!std::filesystem::is_regular_file(st)) {
    return load_error{path.string(), 0, 0, "not a regular file (a directory, device or FIFO)"};
  }
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (!ec && size > max_bytes) {
    return load_error{path.string(), 0, 0,
                      "too large (" + std::to_string(size) + " bytes, limit " + std::to_string(max_bytes) + ")"};
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    return load_error{path.string(), 0, 0, "cannot open the file"};
  }
  // Read at most max_bytes + 1 whatever the size said (the file may grow).
  std::string out;
  char buf[65536];
  while (in) {
    in.read(buf, sizeof buf);
    out.append(buf, static_cast<std::size_t>(in.gcount()));
    if (out.size() > max_bytes) {
      return load_error{path.string(), 0, 0, "too large (over the limit of " + std::to_string(max_bytes) + " bytes)"};
    }
  }
  if (in.bad()) {
    return load_error{path.string(), 0, 0, "read error"};
  }
  return out;
}

}  // namespace detail

load_result<world> load_world(const std::filesystem::path& path) { return load_world(path, load_options{}); }

load_result<world> load_world(const std::filesystem::path& path, const load_options& opts) {
  const load_result<std::string> read = detail::slurp(path, ends_with_map(path) ? max_map_bytes : max_toml_bytes);
  if (!read) return read.error();
  const std::string& text = read.value();
  if (ends_with_map(path)) {
    load_result<world> w = parse_map(text, path.string());
    if (!w.ok()) return w;
    world out = std::move(w).value();
    if (out.name.empty()) out.name = path.stem().string();
    return out;
  }
  return parse_world_toml(text, path.string(), path.parent_path(), opts);
}

}  // namespace rprime::sim
