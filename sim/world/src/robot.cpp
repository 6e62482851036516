#include <cmath>
#include <string>

#include "rprime/sim/robot.hpp"
#include "rprime/sim/sonar_model.hpp"

namespace rprime::sim {

std::string validate(const sonar_model& m) {
  if (!(m.cone_half_angle_deg >= 0.0 && m.cone_half_angle_deg < 90.0)) {
    return "cone_half_angle_deg: must be in [0, 90) (got " + std::to_string(m.cone_half_angle_deg) + ")";
  }
  if (m.rays < 1 || m.rays > 32) return "rays: must be 1..32 (got " + std::to_string(m.rays) + ")";
  if (m.min_range_mm == 0) return "min_range_mm: must be > 0";
  if (m.max_range_mm <= m.min_range_mm) {
    return "max_range_mm: must be > min_range_mm (got " + std::to_string(m.max_range_mm) + " <= " +
           std::to_string(m.min_range_mm) + ")";
  }
  if (!(m.noise_fraction >= 0.0 && m.noise_fraction <= 1.0)) {
    return "noise_fraction: must be in [0, 1] (got " + std::to_string(m.noise_fraction) + ")";
  }
  if (!(m.specular_angle_deg > 0.0 && m.specular_angle_deg <= 90.0)) {
    return "specular_angle_deg: must be in (0, 90] (got " + std::to_string(m.specular_angle_deg) + ")";
  }
  if (!(m.dropout >= 0.0 && m.dropout <= 1.0)) {
    return "dropout: must be in [0, 1] (got " + std::to_string(m.dropout) + ")";
  }
  const struct {
    const char* name;
    double v;
  } rates[] = {{"stuck", m.stuck}, {"zero_reading", m.zero_reading}, {"all_max", m.all_max}};
  for (const auto& r : rates) {
    if (!(r.v >= 0.0 && r.v <= 1.0)) return std::string(r.name) + ": must be in [0, 1] (got " + std::to_string(r.v) + ")";
  }
  if (m.stuck_ms < 1 || m.stuck_ms > 600000) {
    return "stuck_ms: must be 1..600000 (got " + std::to_string(m.stuck_ms) + ")";
  }
  return {};
}

void sonar_overrides::apply_to(sonar_model& m) const {
  if (cone_half_angle_deg) m.cone_half_angle_deg = *cone_half_angle_deg;
  if (rays) m.rays = *rays;
  if (min_range_mm) m.min_range_mm = *min_range_mm;
  if (max_range_mm) m.max_range_mm = *max_range_mm;
  if (noise_fraction) m.noise_fraction = *noise_fraction;
  if (specular) m.specular = *specular;
  if (specular_angle_deg) m.specular_angle_deg = *specular_angle_deg;
  if (dropout) m.dropout = *dropout;
  if (stuck) m.stuck = *stuck;
  if (stuck_ms) m.stuck_ms = *stuck_ms;
  if (zero_reading) m.zero_reading = *zero_reading;
  if (all_max) m.all_max = *all_max;
}

namespace {

bool within(const robot_config& r, hal::velocity v) {
  return std::abs(v.v_mm_s) <= r.max_speed_mm_s && std::abs(v.omega_deg_s) <= r.max_turn_deg_s;
}

}  // namespace

std::string validate(const robot_config& r) {
  if (!(r.radius_mm > 0.0) || !std::isfinite(r.radius_mm)) return "radius_mm: must be > 0";
  if (r.max_speed_mm_s <= 0) return "max_speed_mm_s: must be > 0";
  if (r.max_turn_deg_s <= 0) return "max_turn_deg_s: must be > 0";
  if (!(r.wheel_offset_mm > 0.0) || !std::isfinite(r.wheel_offset_mm)) return "wheel_offset_mm: must be > 0";
  if (r.control_period_ms == 0) return "control_period_ms: must be > 0";
  if (r.sonars.empty() || r.sonars.size() > max_sonars) {
    return "sonars: need 1.." + std::to_string(max_sonars) + " discs (got " + std::to_string(r.sonars.size()) + ")";
  }
  for (std::size_t i = 0; i < r.sonars.size(); ++i) {
    const sonar_pose& s = r.sonars[i];
    if (!std::isfinite(s.x_mm) || !std::isfinite(s.y_mm) || !std::isfinite(s.theta_deg) ||
        std::hypot(s.x_mm, s.y_mm) > r.radius_mm) {
      return "sonars[" + std::to_string(i) + "]: must lie inside the body circle (radius_mm)";
    }
  }
  const char* names[] = {"forward", "spin_right", "spin_left", "backward"};
  for (std::uint8_t a = 0; a < core::action_count; ++a) {
    if (!within(r, r.actions.of(static_cast<core::action>(a)))) {
      return std::string("actions.") + names[a] + ": exceeds max_speed_mm_s / max_turn_deg_s";
    }
  }
  sonar_model m{};
  r.sonar.apply_to(m);
  std::string err = validate(m);
  if (!err.empty()) return "sonar." + err;
  return {};
}

hal::velocity clamp(const robot_config& r, hal::velocity v) {
  auto lim = [](std::int16_t x, std::int16_t m) {
    return static_cast<std::int16_t>(x > m ? m : (x < -m ? -m : x));
  };
  return {lim(v.v_mm_s, r.max_speed_mm_s), lim(v.omega_deg_s, r.max_turn_deg_s)};
}

}  // namespace rprime::sim
