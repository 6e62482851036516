#include "rprime/sim/simulator.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <new>
#include <stdexcept>

namespace rprime::sim {
namespace {

// Gap left between the robot and what stopped it, mm. Far below
// contact_tolerance_mm, so a stopped robot always reads as bumped.
constexpr double skin_mm = 0.05;
// Longest straight chord of one collision sub-step, mm, and largest turn.
constexpr double max_chord_mm = 10.0;
constexpr double max_turn_rad = deg_to_rad(2.0);
constexpr int max_start_draws = 1000;

sonar_model resolve(const world& w, const robot_config& r) {
  sonar_model m{};
  w.sonar.apply_to(m);
  r.sonar.apply_to(m);
  return m;
}

}  // namespace

rprime::core::observation sonar_scan::to_observation(bool bump) const {
  rprime::core::observation o{};
  for (std::uint8_t i = 0; i < core::sonar_count; ++i) {
    if (i < count) {
      o.range_mm[i] = range_mm[i];
      if (valid(i)) o.valid_mask = static_cast<std::uint8_t>(o.valid_mask | (1u << i));
    } else {
      o.range_mm[i] = 0;
    }
  }
  o.bump = bump;
  return o;
}

stream_seeds stream_seeds::from(std::uint64_t seed) {
  std::uint64_t s = seed;
  stream_seeds out;
  out.noise = rng::splitmix(s);
  out.dynamics = rng::splitmix(s);
  out.start = rng::splitmix(s);
  return out;
}

std::string simulator::check(const world& w, const robot_config& r) {
  std::string err = validate(r);
  if (!err.empty()) return "robot: " + err;
  err = validate(resolve(w, r));
  if (!err.empty()) return "sonar: " + err;
  return {};
}

simulator::simulator(world w, robot_config r, std::uint64_t seed)
    : world_(std::move(w)), robot_(std::move(r)) {
  const std::string err = check(world_, robot_);
  if (!err.empty()) throw std::invalid_argument(err);
  sonar_ = resolve(world_, robot_);
  free_ = free_space(world_, robot_.radius_mm);
  grid_ = spatial_grid(world_.shared_edges(), world_.circles());
  const double half = deg_to_rad(sonar_.cone_half_angle_deg);
  for (const sonar_pose& disc : robot_.sonars) {
    for (std::uint8_t k = 0; k < sonar_.rays; ++k) {
      const double off = sonar_.rays == 1 ? 0.0 : -half + 2.0 * half * k / (sonar_.rays - 1);
      ray_dirs_.push_back(direction(deg_to_rad(disc.theta_deg) + off));
    }
  }
  people_.resize(world_.dynamics().size());
  walkers_.resize(world_.dynamics().size());
  reset(seed);
}

void simulator::reset(std::uint64_t seed) { reset(stream_seeds::from(seed)); }

void simulator::reset(const stream_seeds& seeds) {
  seeds_ = seeds;
  noise_rng_.reseed(seeds.noise);
  dynamics_rng_.reseed(seeds.dynamics);
  start_rng_.reseed(seeds.start);
  std::uint64_t fault_seed = seeds.noise ^ 0x5EED'FA17'5EED'FA17ull;
  fault_rng_.reseed(rng::splitmix(fault_seed));
  stuck_until_ms_.fill(0);
  stuck_valid_ = 0;
  time_ms_ = 0;
  odometry_mm_ = 0.0;
  cmd_ = {};
  wheels_ = {};
  actual_v_ = actual_omega_ = 0.0;
  reset_people();
  const core::result<pose> p = sample_start_pose();
  start_found_ = p.ok();
  if (p.ok()) {
    pose_ = p.value();
  } else {
    const rect b = world_.bounds();
    pose_ = {(b.min.x + b.max.x) / 2, (b.min.y + b.max.y) / 2, 0.0};
  }
  update_bump(false, {});
}

void simulator::reset_people() {
  const auto& specs = world_.dynamics();
  for (std::size_t i = 0; i < specs.size(); ++i) {
    const dynamic_obstacle& d = specs[i];
    walker& w = walkers_[i];
    w = walker{};
    if (d.kind == dynamic_obstacle::motion::path) {
      people_[i] = {d.waypoints[0], d.radius_mm};
    } else {
      people_[i] = {d.start, d.radius_mm};
    }
  }
}

core::status simulator::set_pose(double x_mm, double y_mm, double theta_rad) {
  if (!std::isfinite(x_mm) || !std::isfinite(y_mm) || !std::isfinite(theta_rad)) return core::status::invalid_argument;
  const vec2 p{x_mm, y_mm};
  if (clearance_at(p) - robot_.radius_mm <= 0.0 || world_.inside_solid(p)) {
    return core::status::out_of_range;
  }
  pose_ = {x_mm, y_mm, wrap_angle(theta_rad)};
  update_bump(false, {});
  return core::status::ok;
}

core::result<pose> simulator::sample_start_pose(double clearance_mm) {
  const auto& cells = free_.start_cells();
  if (cells.empty()) return core::status::not_found;
  const double half = free_.cell_mm() / 2;
  for (int i = 0; i < max_start_draws; ++i) {
    const auto k = static_cast<std::size_t>(start_rng_.uniform() * static_cast<double>(cells.size()));
    const vec2 p = cells[std::min(k, cells.size() - 1)] +
                   vec2{start_rng_.uniform(-half, half), start_rng_.uniform(-half, half)};
    const double th = start_rng_.uniform(-pi, pi);
    if (!free_.in_start_region(p)) continue;
    if (clearance_at(p) - robot_.radius_mm < clearance_mm) continue;
    if (world_.inside_solid(p)) continue;
    return pose{p.x, p.y, wrap_angle(th)};
  }
  return core::status::not_found;
}

void simulator::command(hal::velocity v) { cmd_ = clamp(robot_, v); }

double simulator::clearance_at(vec2 p) const {
  double best = world_.static_clearance(p);
  for (const circle& c : people_) best = std::min(best, length(p - c.center) - c.radius);
  return best;
}

double simulator::clearance() const {
  const double c = clearance_at({pose_.x_mm, pose_.y_mm});
  return c == no_hit ? no_hit : std::max(0.0, c - robot_.radius_mm);
}

double simulator::robot_sweep(vec2 p, vec2 dir, double len) const {
  const double r = robot_.radius_mm;
  double best = no_hit;
  const double reach = r + len + 1.0;
  const auto& edges = grid_.edges();
  const auto& circles = grid_.circles();
  grid_.for_each_near({p - vec2{reach, reach}, p + vec2{reach, reach}}, [&](std::uint32_t item) {
    const double t = (item & spatial_grid::circle_bit) != 0
                         ? sweep_circle_circle(p, dir, r, circles[item & ~spatial_grid::circle_bit])
                         : sweep_circle_segment(p, dir, r, edges[item]);
    best = std::min(best, t);
  });
  for (const circle& c : people_) best = std::min(best, sweep_circle_circle(p, dir, r, c));
  return best;
}

bool simulator::static_within(vec2 p, double r) const {
  bool hit = false;
  const auto& edges = grid_.edges();
  const auto& circles = grid_.circles();
  grid_.for_each_near({p - vec2{r, r}, p + vec2{r, r}}, [&](std::uint32_t item) {
    if (hit) return;
    if ((item & spatial_grid::circle_bit) != 0) {
      const circle& c = circles[item & ~spatial_grid::circle_bit];
      hit = std::fabs(length(p - c.center) - c.radius) < r;
    } else {
      hit = distance(p, edges[item]) < r;
    }
  });
  return hit;
}

step_info simulator::advance(hal::millis dt) {
  step_info info;
  if (dt == 0) {
    info.bumped = bumped();
    return info;
  }
  const double dt_s = static_cast<double>(dt) / 1000.0;
  move_people(dt_s);

  const double v = cmd_.v_mm_s;
  const double w = deg_to_rad(cmd_.omega_deg_s);
  const int n = std::max({1, static_cast<int>(std::ceil(std::fabs(v) * dt_s / max_chord_mm)),
                          static_cast<int>(std::ceil(std::fabs(w) * dt_s / max_turn_rad))});
  const double h = dt_s / n;
  vec2 p{pose_.x_mm, pose_.y_mm};
  double th = pose_.theta_rad;
  double moved = 0.0;
  bool blocked = false;
  vec2 blocked_dir{};
  for (int i = 0; i < n; ++i) {
    const double th1 = th + w * h;
    if (!blocked && v != 0.0) {
      vec2 target;
      if (std::fabs(w) > 1e-12) {
        const double k = v / w;
        target = p + vec2{k * (std::sin(th1) - std::sin(th)), -k * (std::cos(th1) - std::cos(th))};
      } else {
        target = p + direction(th) * (v * h);
      }
      const vec2 d = target - p;
      const double len = length(d);
      if (len > 0.0) {
        const vec2 dir = d * (1.0 / len);
        const double room = robot_sweep(p, dir, len);
        if (room < len + skin_mm) {
          const double go = std::max(0.0, room - skin_mm);
          p = p + dir * go;
          moved += go;
          blocked = true;
          blocked_dir = dir;
        } else {
          p = target;
          moved += len;
        }
      }
    }
    th = th1;
  }
  pose_ = {p.x, p.y, wrap_angle(th)};
  odometry_mm_ += moved;
  time_ms_ += dt;
  actual_v_ = (v < 0 ? -moved : moved) / dt_s;
  actual_omega_ = cmd_.omega_deg_s;
  const double wr = deg_to_rad(actual_omega_) * robot_.wheel_offset_mm;
  wheels_ = {actual_v_ - wr, actual_v_ + wr};
  update_bump(blocked, blocked_dir);
  info.blocked = blocked;
  info.bumped = bumped();
  info.moved_mm = moved;
  return info;
}

void simulator::update_bump(bool blocked, vec2 blocked_dir) {
  const vec2 p{pose_.x_mm, pose_.y_mm};
  // Nearest contact direction: the blocked motion, else the closest point.
  vec2 toward = blocked_dir;
  double gap = no_hit;
  vec2 nearest{};
  auto consider_circle = [&](const circle& c) {
    const vec2 to = c.center - p;
    const double d = length(to);
    if (d - c.radius < gap) {
      gap = d - c.radius;
      nearest = to;
    }
  };
  const double reach = robot_.radius_mm + 2 * contact_tolerance_mm;
  const auto& edges = grid_.edges();
  const auto& circles = grid_.circles();
  grid_.for_each_near({p - vec2{reach, reach}, p + vec2{reach, reach}}, [&](std::uint32_t item) {
    if ((item & spatial_grid::circle_bit) != 0) {
      consider_circle(circles[item & ~spatial_grid::circle_bit]);
      return;
    }
    const vec2 q = closest_point(p, edges[item]);
    const double d = length(q - p);
    if (d < gap) {
      gap = d;
      nearest = q - p;
    }
  });
  for (const circle& c : people_) consider_circle(c);
  const bool touching = gap != no_hit && gap - robot_.radius_mm < contact_tolerance_mm;
  if (!blocked && !touching) {
    bump_ = {};
    return;
  }
  if (touching) toward = nearest;
  const vec2 local = rotate(toward, -pose_.theta_rad);
  const double a = std::atan2(local.y, local.x);
  const double side = deg_to_rad(20.0);
  if (std::fabs(a) < side || std::fabs(a) > pi - side) {
    bump_ = {true, true};
  } else {
    bump_ = {a > 0.0, a < 0.0};
  }
}

void simulator::move_people(double dt_s) {
  const auto& specs = world_.dynamics();
  const vec2 robot{pose_.x_mm, pose_.y_mm};
  for (std::size_t i = 0; i < specs.size(); ++i) {
    const dynamic_obstacle& d = specs[i];
    walker& w = walkers_[i];
    circle& me = people_[i];
    const circle body{robot, robot_.radius_mm + d.keep_away_mm};  // the robot plus this person's margin
    double travel = d.speed_mm_s * dt_s;
    if (d.kind == dynamic_obstacle::motion::path) {
      const std::size_t count = d.waypoints.size();
      for (int guard = 0; travel > 0.0 && guard < 64; ++guard) {
        const vec2 to = d.waypoints[w.next] - me.center;
        const double dist = length(to);
        if (dist <= 0.0) break;
        const vec2 dir = to * (1.0 / dist);
        const double leg = std::min(dist, travel);
        const double room = sweep_circle_circle(me.center, dir, me.radius, body);
        if (room < leg + skin_mm) {  // wait for the robot to get out of the way
          me.center = me.center + dir * std::max(0.0, room - skin_mm);
          break;
        }
        me.center = me.center + dir * leg;
        travel -= leg;
        if (leg < dist) break;
        if (d.loop) {
          w.next = (w.next + 1) % count;
        } else {
          if (w.next + 1 >= count && w.step > 0) w.step = -1;
          if (w.next == 0 && w.step < 0) w.step = 1;
          w.next = static_cast<std::size_t>(static_cast<long>(w.next) + w.step);
        }
      }
    } else {
      w.leg_left_s -= dt_s;
      if (w.leg_left_s <= 0.0) {
        w.heading = direction(dynamics_rng_.uniform(-pi, pi));
        w.leg_left_s = -d.mean_leg_s * std::log(1.0 - dynamics_rng_.uniform());
      }
      const vec2 next = me.center + w.heading * travel;
      const rect inner{d.area.min + vec2{me.radius, me.radius}, d.area.max - vec2{me.radius, me.radius}};
      const bool blocked = !inner.contains(next) || static_within(next, me.radius) ||
                           world_.inside_solid(next) ||
                           sweep_circle_circle(me.center, w.heading, me.radius, body) < travel + skin_mm;
      if (blocked) {
        w.leg_left_s = 0.0;  // turn next step
      } else {
        me.center = next;
      }
    }
  }
}

double simulator::cast(const ray& r) const {
  ray_hit best = grid_.cast(r, sonar_.max_range_mm + 1.0);
  for (const circle& c : people_) {
    const ray_hit h = ray_circle(r, c);
    if (h.distance < best.distance) best = h;
  }
  if (!best.hit()) return no_hit;
  if (sonar_.specular && incidence(r, best) > deg_to_rad(sonar_.specular_angle_deg)) return no_hit;
  return best.distance;
}

double simulator::true_range(std::size_t i) const {
  const sonar_pose& s = robot_.sonars[i];
  const double c = std::cos(pose_.theta_rad), sn = std::sin(pose_.theta_rad);
  auto to_world = [&](vec2 v) { return vec2{c * v.x - sn * v.y, sn * v.x + c * v.y}; };
  const vec2 origin = vec2{pose_.x_mm, pose_.y_mm} + to_world({s.x_mm, s.y_mm});
  double best = no_hit;
  const std::size_t first = i * sonar_.rays;
  for (std::size_t k = first; k < first + sonar_.rays; ++k) best = std::min(best, cast({origin, to_world(ray_dirs_[k])}));
  return best;
}

namespace {

// Rounds and clamps a measured range; `echo` false when beyond max range.
std::uint16_t quantise(double mm, const sonar_model& m, bool& echo) {
  if (!(mm <= m.max_range_mm)) {
    echo = false;
    return m.max_range_mm;
  }
  const double r = std::max<double>(m.min_range_mm, std::round(mm));
  return static_cast<std::uint16_t>(std::min<double>(r, m.max_range_mm));
}

}  // namespace

sonar_scan simulator::sense() {
  sonar_scan scan;
  scan.count = static_cast<std::uint8_t>(robot_.sonars.size());
  scan.taken_ms = clock_ms();
  for (std::size_t i = 0; i < scan.count; ++i) {
    const double g = noise_rng_.normal();
    const double u = noise_rng_.uniform();
    const double truth = true_range(i);
    bool echo = truth <= sonar_.max_range_mm;
    std::uint16_t out = sonar_.max_range_mm;
    if (echo && !(u < sonar_.dropout)) {
      out = quantise(truth * (1.0 + sonar_.noise_fraction * g), sonar_, echo);
    } else {
      echo = false;
    }
    scan.range_mm[i] = out;
    if (echo) scan.valid_mask = static_cast<std::uint16_t>(scan.valid_mask | (1u << i));
  }
  apply_faults(scan);
  return scan;
}

void simulator::apply_faults(sonar_scan& scan) {
  const sonar_model& m = sonar_;
  if (m.stuck > 0.0 || m.zero_reading > 0.0) {
    for (std::size_t i = 0; i < scan.count; ++i) {
      const auto bit = static_cast<std::uint16_t>(1u << i);
      if (time_ms_ < stuck_until_ms_[i]) {  // repeats the reading it stuck at
        scan.range_mm[i] = stuck_mm_[i];
        scan.valid_mask = static_cast<std::uint16_t>((scan.valid_mask & ~bit) | (stuck_valid_ & bit));
        continue;
      }
      if (m.stuck > 0.0 && fault_rng_.uniform() < m.stuck) {
        stuck_until_ms_[i] = time_ms_ + m.stuck_ms;
        stuck_mm_[i] = scan.range_mm[i];
        stuck_valid_ = static_cast<std::uint16_t>((stuck_valid_ & ~bit) | (scan.valid_mask & bit));
        continue;
      }
      if (m.zero_reading > 0.0 && fault_rng_.uniform() < m.zero_reading) {
        scan.range_mm[i] = 0;
        scan.valid_mask = static_cast<std::uint16_t>(scan.valid_mask | bit);
      }
    }
  }
  if (m.all_max > 0.0 && fault_rng_.uniform() < m.all_max) {
    for (std::size_t i = 0; i < scan.count; ++i) scan.range_mm[i] = m.max_range_mm;
    scan.valid_mask = static_cast<std::uint16_t>((1u << scan.count) - 1u);
  }
}

sonar_scan simulator::sense_ideal() const {
  sonar_scan scan;
  scan.count = static_cast<std::uint8_t>(robot_.sonars.size());
  scan.taken_ms = clock_ms();
  for (std::size_t i = 0; i < scan.count; ++i) {
    const double truth = true_range(i);
    bool echo = truth <= sonar_.max_range_mm;
    std::uint16_t out = sonar_.max_range_mm;
    if (echo) out = quantise(truth, sonar_, echo);
    scan.range_mm[i] = out;
    if (echo) scan.valid_mask = static_cast<std::uint16_t>(scan.valid_mask | (1u << i));
  }
  return scan;
}

posix::result<std::unique_ptr<simulator>> make_simulator(world w, robot_config r, std::uint64_t seed) {
  if (std::string why = simulator::check(w, r); !why.empty()) return posix::error{std::move(why)};
  try {
    return std::make_unique<simulator>(std::move(w), std::move(r), seed);
  } catch (const std::bad_alloc&) {
    throw;  // the program's entry point reports it
  } catch (const std::exception& e) {
    return posix::error{e.what()};
  }
}

std::string describe_unplaceable(const simulator& s) {
  const world& w = s.get_world();
  char radius[32];
  std::snprintf(radius, sizeof radius, "%.0f mm", s.robot().radius_mm);
  if (w.home && s.free().home_blocked()) {
    char at[64];
    std::snprintf(at, sizeof at, "(%.0f, %.0f) mm", w.home->x, w.home->y);
    return "world '" + w.name + "': home " + at + " is not a free place for robot '" + s.robot().name +
           "' (radius " + radius + "): it is inside a wall or box, or outside the world";
  }
  if (!s.start_pose_found()) {
    return "world '" + w.name + "': no free start pose with " + radius + " clearance (robot '" + s.robot().name +
           "' fits nowhere in it)";
  }
  return {};
}

}  // namespace rprime::sim
