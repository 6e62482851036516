// The simulated Rover R7: kinematics, a ray-cast ultrasonic ring and a
// stalling bumper in a 4 m x 4 m room with a 0.8 m square pillar.
#include "my_robot/rover.hpp"

#include <algorithm>
#include <cmath>

namespace my_robot {
namespace {

constexpr double pi = 3.14159265358979323846;
constexpr double max_echo_mm = 4000.0;
constexpr std::uint32_t fire_period_ms = 20;
constexpr double transducer_deg[rover_sonar_count] = {-90, -50, -25, 0, 25, 50, 90};

struct segment {
  double x0, y0, x1, y1;
};
constexpr segment walls[] = {
    {0, 0, 4000, 0},       {4000, 0, 4000, 4000}, {4000, 4000, 0, 4000}, {0, 4000, 0, 0},  // room
    {2400, 1600, 3200, 1600}, {3200, 1600, 3200, 2400},
    {3200, 2400, 2400, 2400}, {2400, 2400, 2400, 1600},  // pillar
};

// Distance along the ray (x, y, dx, dy unit) to segment s; < 0 if missed.
double ray_hit(double x, double y, double dx, double dy, const segment& s) {
  const double ex = s.x1 - s.x0, ey = s.y1 - s.y0;
  const double den = dx * ey - dy * ex;
  if (std::fabs(den) < 1e-12) return -1;
  const double t = ((s.x0 - x) * ey - (s.y0 - y) * ex) / den;
  const double u = ((s.x0 - x) * dy - (s.y0 - y) * dx) / den;
  return (t >= 0 && u >= 0 && u <= 1) ? t : -1;
}

struct nearest {
  double dist = 1e18;
  double px = 0, py = 0;  // the nearest obstacle point
};

nearest clearance(double x, double y) {
  nearest n;
  for (const segment& s : walls) {
    const double ex = s.x1 - s.x0, ey = s.y1 - s.y0;
    const double u = std::clamp(((x - s.x0) * ex + (y - s.y0) * ey) / (ex * ex + ey * ey), 0.0, 1.0);
    const double px = s.x0 + u * ex, py = s.y0 + u * ey;
    const double d = std::hypot(x - px, y - py);
    if (d < n.dist) n = {d, px, py};
  }
  return n;
}

}  // namespace

rover::rover(pose start) : pose_(start) {}

void rover::set_wheel_speeds(std::int32_t left_mm_s, std::int32_t right_mm_s) {
  left_mm_s_ = std::clamp(left_mm_s, -rover_max_wheel_mm_s, rover_max_wheel_mm_s);
  right_mm_s_ = std::clamp(right_mm_s, -rover_max_wheel_mm_s, rover_max_wheel_mm_s);
}

void rover::advance(std::uint32_t ms) {
  for (std::uint32_t done = 0; done < ms;) {
    const std::uint32_t dt = std::min<std::uint32_t>(10, ms - done);
    move(dt / 1000.0);
    ticks_ms_ += dt;
    done += dt;
    while (static_cast<std::int32_t>(ticks_ms_ - next_fire_ms_) >= 0) {
      fire(next_transducer_);
      next_transducer_ = static_cast<std::uint8_t>((next_transducer_ + 1) % rover_sonar_count);
      next_fire_ms_ += fire_period_ms;
    }
  }
}

void rover::move(double dt_s) {
  const double v = (left_mm_s_ + right_mm_s_) / 2.0;
  const double omega = (right_mm_s_ - left_mm_s_) / double{rover_track_mm};  // rad/s
  pose_.heading_deg = std::fmod(pose_.heading_deg + omega * dt_s * 180.0 / pi + 360.0, 360.0);
  const double h = pose_.heading_deg * pi / 180.0;
  const double nx = pose_.x_mm + v * dt_s * std::cos(h);
  const double ny = pose_.y_mm + v * dt_s * std::sin(h);
  const nearest before = clearance(pose_.x_mm, pose_.y_mm);
  const nearest after = clearance(nx, ny);
  const bool blocked = after.dist < rover_radius_mm && after.dist < before.dist;
  if (!blocked) {
    odometer_mm_ += std::hypot(nx - pose_.x_mm, ny - pose_.y_mm);
    pose_.x_mm = nx;
    pose_.y_mm = ny;
  }
  // Bumper: pressed while touching something in the front half.
  const nearest now = blocked ? before : after;
  bumper_ = 0;
  if (now.dist < rover_radius_mm + 5.0) {
    double rel = std::atan2(now.py - pose_.y_mm, now.px - pose_.x_mm) * 180.0 / pi - pose_.heading_deg;
    rel = std::remainder(rel, 360.0);
    if (rel >= 0 && rel <= 100) bumper_ |= 1u;   // left
    if (rel <= 0 && rel >= -100) bumper_ |= 2u;  // right
    if (blocked && bumper_ == 0) bumper_ = 3u;   // rear contact while pushing: both (stall)
  }
}

void rover::fire(std::uint8_t transducer) {
  double best = max_echo_mm + 1;
  for (double spread : {-7.5, 0.0, 7.5}) {  // a 15 deg cone, three rays
    const double a = (pose_.heading_deg + transducer_deg[transducer] + spread) * pi / 180.0;
    const double sx = pose_.x_mm + rover_radius_mm * std::cos(a), sy = pose_.y_mm + rover_radius_mm * std::sin(a);
    for (const segment& s : walls) {
      const double t = ray_hit(sx, sy, std::cos(a), std::sin(a), s);
      if (t >= 0) best = std::min(best, t);
    }
  }
  range_cm_[transducer] = best > max_echo_mm ? 0 : static_cast<std::uint16_t>(std::max(1.0, std::round(best / 10.0)));
  stamp_ms_[transducer] = ticks_ms_;
}

}  // namespace my_robot
