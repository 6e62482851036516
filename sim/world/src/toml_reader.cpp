#include "toml_reader.hpp"

#include "rprime/sim/world.hpp"

#include <cmath>

namespace rprime::sim::detail {
namespace {

std::string type_name(const toml::node& n) {
  switch (n.type()) {
    case toml::node_type::table: return "a table";
    case toml::node_type::array: return "an array";
    case toml::node_type::string: return "a string";
    case toml::node_type::integer: return "an integer";
    case toml::node_type::floating_point: return "a number";
    case toml::node_type::boolean: return "a boolean";
    default: return "a date/time";
  }
}

}  // namespace

void fail(const toml::source_region& where, const std::string& message) {
  throw file_problem(where.begin.line, where.begin.column, message);
}

void only_keys(const toml::table& t, std::initializer_list<std::string_view> allowed, std::string_view where) {
  for (const auto& [key, value] : t) {
    bool known = false;
    for (const std::string_view a : allowed) known = known || key.str() == a;
    if (!known) {
      std::string list;
      for (const std::string_view a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
      fail(key.source().begin.line ? key.source() : value.source(),
           "unknown key '" + std::string(key.str()) + "' in " + std::string(where) + " (expected one of: " + list + ")");
    }
  }
}

double number(const toml::node& n, const std::string& what) {
  double v = 0.0;
  if (const auto* i = n.as_integer()) {
    v = static_cast<double>(i->get());
  } else if (const auto* f = n.as_floating_point()) {
    v = f->get();
  } else {
    fail(n.source(), what + ": expected a number, got " + type_name(n));
  }
  if (!std::isfinite(v)) fail(n.source(), what + ": must be finite");
  return v;
}

std::optional<double> opt_number(const toml::table& t, std::string_view key, const std::string& what) {
  const toml::node* n = t.get(key);
  if (n == nullptr) return std::nullopt;
  return number(*n, what);
}

double need_number(const toml::table& t, std::string_view key, const std::string& what) {
  const toml::node* n = t.get(key);
  if (n == nullptr) fail(t.source(), what + ": missing (required)");
  return number(*n, what);
}

std::optional<bool> opt_bool(const toml::table& t, std::string_view key, const std::string& what) {
  const toml::node* n = t.get(key);
  if (n == nullptr) return std::nullopt;
  const auto* b = n->as_boolean();
  if (b == nullptr) fail(n->source(), what + ": expected true or false, got " + type_name(*n));
  return b->get();
}

std::optional<std::string> opt_string(const toml::table& t, std::string_view key, const std::string& what) {
  const toml::node* n = t.get(key);
  if (n == nullptr) return std::nullopt;
  const auto* s = n->as_string();
  if (s == nullptr) fail(n->source(), what + ": expected a string, got " + type_name(*n));
  return s->get();
}

const toml::table* opt_table(const toml::table& t, std::string_view key, const std::string& what) {
  const toml::node* n = t.get(key);
  if (n == nullptr) return nullptr;
  const auto* tt = n->as_table();
  if (tt == nullptr) fail(n->source(), what + ": expected a table, got " + type_name(*n));
  return tt;
}

const toml::array* opt_table_array(const toml::table& t, std::string_view key) {
  const toml::node* n = t.get(key);
  if (n == nullptr) return nullptr;
  const auto* a = n->as_array();
  if (a == nullptr || !a->is_array_of_tables()) {
    fail(n->source(), std::string(key) + ": expected [[" + std::string(key) + "]] tables, got " + type_name(*n));
  }
  return a;
}

vec2 point(const toml::node& n, const std::string& what) {
  const auto* a = n.as_array();
  if (a == nullptr || a->size() != 2) fail(n.source(), what + ": expected [x, y] in mm");
  const vec2 p{number(*a->get(0), what + "[0]"), number(*a->get(1), what + "[1]")};
  if (std::fabs(p.x) > max_coordinate_mm || std::fabs(p.y) > max_coordinate_mm) {
    fail(n.source(), what + ": beyond +/-1e8 mm (100 km)");
  }
  return p;
}

std::optional<vec2> opt_point(const toml::table& t, std::string_view key, const std::string& what) {
  const toml::node* n = t.get(key);
  if (n == nullptr) return std::nullopt;
  return point(*n, what);
}

vec2 need_point(const toml::table& t, std::string_view key, const std::string& what) {
  const toml::node* n = t.get(key);
  if (n == nullptr) fail(t.source(), what + ": missing (required)");
  return point(*n, what);
}

std::optional<std::int64_t> opt_int(const toml::table& t, std::string_view key, const std::string& what,
                                    std::int64_t lo, std::int64_t hi) {
  const toml::node* n = t.get(key);
  if (n == nullptr) return std::nullopt;
  const auto* i = n->as_integer();
  if (i == nullptr) fail(n->source(), what + ": expected an integer, got " + type_name(*n));
  const std::int64_t v = i->get();
  if (v < lo || v > hi) {
    fail(n->source(), what + ": must be " + std::to_string(lo) + ".." + std::to_string(hi) + " (got " +
                          std::to_string(v) + ")");
  }
  return v;
}

sonar_overrides read_sonar(const toml::table& t, const std::string& where) {
  only_keys(t, {"cone_half_angle_deg", "rays", "min_range_mm", "max_range_mm", "noise_fraction", "specular",
                "specular_angle_deg", "dropout", "stuck", "stuck_ms", "zero_reading", "all_max"},
            where);
  auto ranged = [&](std::string_view key, double lo, double hi, bool lo_open, bool hi_open) -> std::optional<double> {
    const auto v = opt_number(t, key, where + "." + std::string(key));
    if (!v) return v;
    const bool bad = (lo_open ? *v <= lo : *v < lo) || (hi_open ? *v >= hi : *v > hi);
    if (bad) {
      fail(t.get(key)->source(), where + "." + std::string(key) + ": must be in " + (lo_open ? "(" : "[") +
                                     std::to_string(lo) + ", " + std::to_string(hi) + (hi_open ? ")" : "]") +
                                     " (got " + std::to_string(*v) + ")");
    }
    return v;
  };
  sonar_overrides o;
  o.cone_half_angle_deg = ranged("cone_half_angle_deg", 0.0, 90.0, false, true);
  if (auto r = opt_int(t, "rays", where + ".rays", 1, 32)) o.rays = static_cast<std::uint8_t>(*r);
  if (auto r = opt_int(t, "min_range_mm", where + ".min_range_mm", 1, 65535)) {
    o.min_range_mm = static_cast<std::uint16_t>(*r);
  }
  if (auto r = opt_int(t, "max_range_mm", where + ".max_range_mm", 1, 65535)) {
    o.max_range_mm = static_cast<std::uint16_t>(*r);
  }
  if (o.min_range_mm && o.max_range_mm && *o.max_range_mm <= *o.min_range_mm) {
    fail(t.get("max_range_mm")->source(), where + ".max_range_mm: must be > min_range_mm");
  }
  o.noise_fraction = ranged("noise_fraction", 0.0, 1.0, false, false);
  o.specular = opt_bool(t, "specular", where + ".specular");
  o.specular_angle_deg = ranged("specular_angle_deg", 0.0, 90.0, true, false);
  o.dropout = ranged("dropout", 0.0, 1.0, false, false);
  o.stuck = ranged("stuck", 0.0, 1.0, false, false);
  if (auto r = opt_int(t, "stuck_ms", where + ".stuck_ms", 1, 600000)) o.stuck_ms = static_cast<std::uint32_t>(*r);
  o.zero_reading = ranged("zero_reading", 0.0, 1.0, false, false);
  o.all_max = ranged("all_max", 0.0, 1.0, false, false);
  return o;
}

}  // namespace rprime::sim::detail
