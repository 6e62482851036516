#include "rprime/experiment/metrics.hpp"

#include <cmath>

namespace rprime::experiment {

metrics_recorder::metrics_recorder(std::uint32_t window, std::uint32_t tail)
    : window_(window == 0 ? 1 : window), tail_(tail) {}

void metrics_recorder::close_window() {
  if (!open_active_) return;
  const auto n = open_.step_end - open_.step_begin;
  open_.mean_phi = n ? open_phi_sum_ / static_cast<double>(n) : 0.0;
  open_.cumulative_collisions = cumulative_;
  windows_.push_back(open_);
  open_active_ = false;
}

bool metrics_recorder::on_step(const step_event& e) {
  if (open_active_ && (open_.ph != e.ph || open_.step_end - open_.step_begin >= window_)) close_window();
  if (!open_active_) {
    open_ = window_row{};
    open_.ph = e.ph;
    open_.step_begin = e.step;
    open_.step_end = e.step;
    open_phi_sum_ = 0.0;
    open_active_ = true;
  }
  const double phi = e.rec->phi.to_double();
  const double rho = e.rec->rho.to_double();
  const bool contact = e.bump_after && !prev_bump_;
  prev_bump_ = e.bump_after;

  phase_counts& t = totals_[static_cast<int>(e.ph)];
  ++t.steps;
  t.collisions += e.bump_after ? 1 : 0;
  t.contacts += contact ? 1 : 0;
  t.forward += e.act == core::action::forward ? 1 : 0;
  t.explored += e.rec->explored && e.ph == phase::learn ? 1 : 0;
  t.distance_mm += e.moved_mm;
  t.phi_sum += phi;
  if (e.rec->bump) {
    ++t.bump_states;
    t.phi_bump_sum += phi;
  }
  t.rho_end = rho;
  if (e.ph == phase::learn) learn_bumps_.push_back(e.bump_after ? 1 : 0);

  cumulative_ += e.bump_after ? 1 : 0;
  open_.step_end = e.step + 1;
  open_.collisions += e.bump_after ? 1 : 0;
  open_.contacts += contact ? 1 : 0;
  open_.forward += e.act == core::action::forward ? 1 : 0;
  open_.distance_mm += e.moved_mm;
  open_.rho = rho;
  open_phi_sum_ += phi;
  return true;
}

void metrics_recorder::finish() { close_window(); }

std::uint64_t metrics_recorder::learn_tail_collisions() const {
  const std::size_t n = learn_bumps_.size();
  const std::size_t from = n > tail_ ? n - tail_ : 0;
  std::uint64_t c = 0;
  for (std::size_t i = from; i < n; ++i) c += learn_bumps_[i];
  return c;
}

std::uint64_t metrics_recorder::learn_head_collisions() const {
  const std::size_t n = learn_bumps_.size() < tail_ ? learn_bumps_.size() : tail_;
  std::uint64_t c = 0;
  for (std::size_t i = 0; i < n; ++i) c += learn_bumps_[i];
  return c;
}

void eval_recorder::window_extreme::push(std::uint64_t at, double v, bool is_min) {
  while (!q.empty() && (is_min ? q.back().v >= v : q.back().v <= v)) q.pop_back();
  q.push_back({at, v});
}

void eval_recorder::window_extreme::expire(std::uint64_t first_kept) {
  while (!q.empty() && q.front().at < first_kept) q.pop_front();
}

eval_recorder::eval_recorder(const eval_rules& rules, bool end_when_stuck)
    : rules_(rules), end_when_stuck_(end_when_stuck) {}

bool eval_recorder::on_step(const step_event& e) {
  ++ep_.steps;
  const bool contact = e.bump_after && !prev_bump_;
  prev_bump_ = e.bump_after;
  ep_.collisions += e.bump_after ? 1 : 0;
  ep_.contacts += contact ? 1 : 0;
  ep_.forward += e.act == core::action::forward ? 1 : 0;
  const bool reversal = (e.act == core::action::spin_left && prev_act_ == core::action::spin_right) ||
                        (e.act == core::action::spin_right && prev_act_ == core::action::spin_left);
  ep_.dither += has_prev_act_ && reversal ? 1 : 0;
  prev_act_ = e.act;
  has_prev_act_ = true;
  ep_.distance_mm += e.moved_mm;

  bump_streak_ = e.bump_after ? bump_streak_ + 1 : 0;
  if (bump_streak_ > ep_.longest_collision_run) ep_.longest_collision_run = bump_streak_;
  if (!ep_.pinned && rules_.pinned_run > 0 && bump_streak_ >= rules_.pinned_run) {
    ep_.pinned = true;
    ep_.pinned_step = ep_.steps;
  }

  if (e.has_truth) {
    const double cell = rules_.cell_mm > 0.0 ? rules_.cell_mm : 500.0;
    const auto ix = static_cast<std::int64_t>(std::floor(e.x_mm / cell));
    const auto iy = static_cast<std::int64_t>(std::floor(e.y_mm / cell));
    const std::uint64_t key = (static_cast<std::uint64_t>(ix) << 32) ^ (static_cast<std::uint64_t>(iy) & 0xFFFFFFFFull);
    cells_.insert(key);
    ep_.coverage_cells = cells_.size();

    const std::uint64_t at = truth_steps_++;
    min_x_.push(at, e.x_mm, true);
    max_x_.push(at, e.x_mm, false);
    min_y_.push(at, e.y_mm, true);
    max_y_.push(at, e.y_mm, false);
    const std::uint64_t w = rules_.park_window;
    if (w > 0 && at + 1 >= w) {
      const std::uint64_t first = at + 1 - w;
      for (window_extreme* q : {&min_x_, &max_x_, &min_y_, &max_y_}) q->expire(first);
      const bool boxed = max_x_.value() - min_x_.value() <= rules_.park_extent_mm &&
                         max_y_.value() - min_y_.value() <= rules_.park_extent_mm;
      if (boxed && !ep_.parked) {
        ep_.parked = true;
        ep_.parked_step = ep_.steps;
      }
    }
  }

  if (!ep_.stuck && ep_.pinned) {
    ep_.stuck = true;
    ep_.stuck_step = ep_.steps;
    return !end_when_stuck_;
  }
  return true;
}

}  // namespace rprime::experiment
