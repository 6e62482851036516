#include <limits>

#include "rprime/sim/loader.hpp"
#include "toml_reader.hpp"

namespace rprime::sim {
namespace {

using namespace detail;

hal::velocity read_velocity(const toml::table& t, const std::string& what) {
  only_keys(t, {"v_mm_s", "omega_deg_s"}, what);
  hal::velocity v;
  constexpr std::int64_t lim = std::numeric_limits<std::int16_t>::max();
  v.v_mm_s = static_cast<std::int16_t>(opt_int(t, "v_mm_s", what + ".v_mm_s", -lim, lim).value_or(0));
  v.omega_deg_s = static_cast<std::int16_t>(opt_int(t, "omega_deg_s", what + ".omega_deg_s", -lim, lim).value_or(0));
  return v;
}

robot_config read_robot(const toml::table& root) {
  only_keys(root, {"name", "radius_mm", "max_speed_mm_s", "max_turn_deg_s", "wheel_offset_mm", "control_period_ms",
                   "actions", "sonars", "sonar"},
            "the robot file");
  robot_config r;
  r.name = opt_string(root, "name", "name").value_or(r.name);
  if (auto v = opt_number(root, "radius_mm", "radius_mm")) {
    if (!(*v > 0)) fail(root.get("radius_mm")->source(), "radius_mm: must be > 0");
    r.radius_mm = *v;
  }
  if (auto v = opt_int(root, "max_speed_mm_s", "max_speed_mm_s", 1, 32767)) r.max_speed_mm_s = static_cast<std::int16_t>(*v);
  if (auto v = opt_int(root, "max_turn_deg_s", "max_turn_deg_s", 1, 32767)) r.max_turn_deg_s = static_cast<std::int16_t>(*v);
  if (auto v = opt_number(root, "wheel_offset_mm", "wheel_offset_mm")) {
    if (!(*v > 0)) fail(root.get("wheel_offset_mm")->source(), "wheel_offset_mm: must be > 0");
    r.wheel_offset_mm = *v;
  }
  if (auto v = opt_int(root, "control_period_ms", "control_period_ms", 1, 60000)) {
    r.control_period_ms = static_cast<hal::millis>(*v);
  }
  if (const toml::table* a = opt_table(root, "actions", "actions")) {
    only_keys(*a, {"forward", "spin_right", "spin_left", "backward"}, "actions");
    const std::pair<const char*, hal::velocity*> slots[] = {{"forward", &r.actions.forward},
                                                            {"spin_right", &r.actions.spin_right},
                                                            {"spin_left", &r.actions.spin_left},
                                                            {"backward", &r.actions.backward}};
    for (const auto& [name, slot] : slots) {
      const std::string what = std::string("actions.") + name;
      if (const toml::table* v = opt_table(*a, name, what)) {
        *slot = read_velocity(*v, what);
        if (std::abs(slot->v_mm_s) > r.max_speed_mm_s || std::abs(slot->omega_deg_s) > r.max_turn_deg_s) {
          fail(v->source(), what + ": exceeds max_speed_mm_s / max_turn_deg_s");
        }
      }
    }
  }
  if (const toml::array* discs = opt_table_array(root, "sonars")) {
    if (discs->empty() || discs->size() > max_sonars) {
      fail(discs->source(), "sonars: need 1.." + std::to_string(max_sonars) + " [[sonars]] discs");
    }
    r.sonars.clear();
    for (std::size_t i = 0; i < discs->size(); ++i) {
      const toml::table& t = *discs->get(i)->as_table();
      const std::string what = "sonars[" + std::to_string(i) + "]";
      only_keys(t, {"x_mm", "y_mm", "theta_deg"}, what);
      sonar_pose p{need_number(t, "x_mm", what + ".x_mm"), need_number(t, "y_mm", what + ".y_mm"),
                   need_number(t, "theta_deg", what + ".theta_deg")};
      if (std::hypot(p.x_mm, p.y_mm) > r.radius_mm) fail(t.source(), what + ": lies outside the body (radius_mm)");
      r.sonars.push_back(p);
    }
  }
  if (const toml::table* s = opt_table(root, "sonar", "sonar")) r.sonar = read_sonar(*s, "sonar");
  const std::string err = validate(r);
  if (!err.empty()) fail(root.source(), err);
  return r;
}

}  // namespace

load_result<robot_config> parse_robot_toml(std::string_view text, std::string_view source) {
  return guarded<robot_config>(source, [&]() -> load_result<robot_config> {
    const toml::table root = toml::parse(text, source);
    return read_robot(root);
  });
}

load_result<robot_config> load_robot(const std::filesystem::path& path) {
  const load_result<std::string> read = slurp(path, max_toml_bytes);
  if (!read) return read.error();
  return parse_robot_toml(read.value(), path.string());
}

}  // namespace rprime::sim
