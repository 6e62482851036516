#include "rprime/host/metrics.hpp"

#include <cmath>

namespace rprime::host {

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
  t.forward += e.act == action::forward ? 1 : 0;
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
  open_.forward += e.act == action::forward ? 1 : 0;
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

eval_recorder::eval_recorder(std::uint32_t bump_run, std::uint32_t displacement_window, double min_displacement_mm,
                             bool end_when_stuck)
    : bump_run_(bump_run),
      window_(displacement_window),
      min_disp_(min_displacement_mm),
      end_when_stuck_(end_when_stuck),
      xs_(displacement_window + 1u),
      ys_(displacement_window + 1u) {}

bool eval_recorder::on_step(const step_event& e) {
  ++ep_.steps;
  const bool contact = e.bump_after && !prev_bump_;
  prev_bump_ = e.bump_after;
  ep_.collisions += e.bump_after ? 1 : 0;
  ep_.contacts += contact ? 1 : 0;
  ep_.forward += e.act == action::forward ? 1 : 0;
  const bool reversal = (e.act == action::spin_left && prev_act_ == action::spin_right) ||
                        (e.act == action::spin_right && prev_act_ == action::spin_left);
  ep_.dither += has_prev_act_ && reversal ? 1 : 0;
  prev_act_ = e.act;
  has_prev_act_ = true;
  ep_.distance_mm += e.moved_mm;
  bump_streak_ = e.bump_after ? bump_streak_ + 1 : 0;
  if (!ep_.stuck && bump_run_ > 0 && bump_streak_ >= bump_run_) {
    ep_.stuck = true;
    ep_.stuck_bumping = true;
    ep_.stuck_step = ep_.steps;
    return !end_when_stuck_;
  }
  if (e.has_truth && window_ > 0) {
    const std::size_t slots = xs_.size();
    const std::size_t at = static_cast<std::size_t>(seen_ % slots);
    xs_[at] = e.x_mm;
    ys_[at] = e.y_mm;
    ++seen_;
    if (seen_ >= slots) {
      const std::size_t oldest = static_cast<std::size_t>(seen_ % slots);  // window_ steps ago
      if (!ep_.stuck && std::hypot(e.x_mm - xs_[oldest], e.y_mm - ys_[oldest]) < min_disp_) {
        ep_.stuck = true;
        ep_.stuck_step = ep_.steps;
        return !end_when_stuck_;
      }
    }
  }
  return true;
}

}  // namespace rprime::host
