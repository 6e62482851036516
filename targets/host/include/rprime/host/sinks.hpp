// Step sinks used by the commands: the per-step CSV log (--log), periodic
// checkpoints (--checkpoint-every), a progress bar, trajectory capture and
// a fan-out to several sinks.
#pragma once

#include <cstdint>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "rprime/experiment/csv.hpp"
#include "rprime/host/progress.hpp"
#include "rprime/experiment/runner.hpp"
#include "rprime/experiment/phase_runner.hpp"

namespace rprime::host {

// --log FILE: one CSV row per step. Columns: step, phase, r0..r6 (mm),
// valid_mask, bump_in, state, phi, action, explored, reward,
// weighted_reward, rho, bump_after, and with a simulator x_mm, y_mm,
// theta_deg (empty otherwise).
class csv_log_sink final : public experiment::step_sink {
 public:
  // Opens `path` for writing. ok() false (with error()) when it cannot.
  explicit csv_log_sink(const std::string& path);
  // false when the file could not be opened or written.
  [[nodiscard]] bool ok() const { return ok_; }
  // What failed, when !ok().
  [[nodiscard]] const std::string& error() const { return error_; }
  bool on_step(const experiment::step_event& e) override;
  // Flushes; returns false (error() set) if any write failed.
  bool close();

 private:
  std::ofstream file_;
  std::unique_ptr<experiment::csv_writer> csv_;
  std::string path_;
  std::string error_;
  bool ok_ = false;
};

// Saves the controller to `path` every `every` steps (atomically).
class checkpoint_sink final : public experiment::step_sink {
 public:
  // Of controller `c` (which must outlive it) to `path` every `every` steps.
  checkpoint_sink(const experiment::runtime_controller& c, std::string path, std::uint64_t every)
      : ctrl_(&c), path_(std::move(path)), every_(every) {}
  bool on_step(const experiment::step_event& e) override;
  // Checkpoints written.
  [[nodiscard]] std::uint32_t saved() const { return generation_; }
  // The last save failure, "" if none.
  [[nodiscard]] const std::string& last_error() const { return error_; }

 private:
  const experiment::runtime_controller* ctrl_;
  std::string path_;
  std::uint64_t every_;
  std::uint64_t count_ = 0;
  std::uint32_t generation_ = 0;
  std::string error_;
};

// A step_sink that draws a progress bar.
class progress_sink final : public experiment::step_sink {
 public:
  // For `total` steps labelled `label`.
  progress_sink(std::string label, std::uint64_t total) : bar_(std::move(label), total) {}
  bool on_step(const experiment::step_event&) override {
    bar_.update(++done_);
    return true;
  }
  // Erases the bar.
  void finish() { bar_.finish(); }

 private:
  progress_bar bar_;
  std::uint64_t done_ = 0;
};

// A step_sink that keeps every ground-truth position.
class trajectory_capture final : public experiment::step_sink {
 public:
  bool on_step(const experiment::step_event& e) override {
    if (e.has_truth) points.push_back(experiment::trajectory_point_of(e));
    return true;
  }
  std::vector<experiment::trajectory_point> points;  // one per step with ground truth
};

// A step_sink that forwards every step to several sinks.
class fanout_sink final : public experiment::step_sink {
 public:
  // Adds `s` (which must outlive this; nullptr is ignored).
  void add(experiment::step_sink* s) {
    if (s != nullptr) sinks_.push_back(s);
  }
  bool on_step(const experiment::step_event& e) override {
    bool keep = true;
    for (experiment::step_sink* s : sinks_) keep = s->on_step(e) && keep;
    return keep;
  }

 private:
  std::vector<experiment::step_sink*> sinks_;
};

}  // namespace rprime::host
