#include "rprime/host/sinks.hpp"

#include <cmath>
#include <numbers>

#include "rprime/host/policy_file.hpp"

namespace rprime::host {

csv_log_sink::csv_log_sink(const std::string& path) : path_(path) {
  file_.open(path, std::ios::out | std::ios::trunc);
  if (!file_) {
    error_ = "--log: cannot open '" + path + "' for writing";
    return;
  }
  csv_ = std::make_unique<experiment::csv_writer>(file_);
  csv_->header({"step", "phase", "r0", "r1", "r2", "r3", "r4", "r5", "r6", "valid_mask", "bump_in", "state", "phi",
                "action", "explored", "reward", "weighted_reward", "rho", "bump_after", "x_mm", "y_mm", "theta_deg"});
  ok_ = true;
}

bool csv_log_sink::on_step(const experiment::step_event& e) {
  if (!ok_) return true;
  experiment::csv_writer& w = *csv_;
  w.field(e.step).field(to_string(e.ph));
  for (int i = 0; i < core::sonar_count; ++i) w.field(static_cast<unsigned>(e.obs->range_mm[i]));
  w.field(static_cast<unsigned>(e.obs->valid_mask)).field(e.obs->bump);
  w.field(static_cast<unsigned>(e.rec->state)).field(e.rec->phi.to_double()).field(to_string(e.act));
  w.field(e.rec->explored).field(e.rec->reward.to_double()).field(e.rec->weighted_reward.to_double());
  w.field(e.rec->rho.to_double()).field(e.bump_after);
  if (e.has_truth) {
    w.field(e.x_mm).field(e.y_mm).field(e.theta_rad * 180.0 / std::numbers::pi);
  } else {
    w.field("").field("").field("");
  }
  w.end_row();
  return true;
}

bool csv_log_sink::close() {
  if (!ok_) return false;
  file_.flush();
  if (!file_) {
    error_ = "--log: writing '" + path_ + "' failed";
    return false;
  }
  file_.close();
  return true;
}

bool checkpoint_sink::on_step(const experiment::step_event&) {
  if (every_ == 0 || ++count_ % every_ != 0) return true;
  const auto s = save_policy(path_, *ctrl_, ++generation_);
  if (!s) error_ = s.error().message;
  return true;
}

}  // namespace rprime::host
