// A robot_link whose HAL goes through control::safety_reflex: the same
// robot, with forward commands gated (rules: control/safety_reflex.hpp).
#pragma once

#include <memory>

#include "rprime/control/safety_reflex.hpp"
#include "rprime/experiment/robot_link.hpp"

namespace rprime::experiment {

// Wraps `inner` (not nullptr). The reflex substitutes inner's actions()
// (cfg.actions is replaced by them). Its counters: reflex().
class reflex_link final : public robot_link {
 public:
  // Over `inner`, with the reflex's settings `cfg`.
  explicit reflex_link(std::unique_ptr<robot_link> inner, control::reflex_config cfg = {});
  ~reflex_link() override;
  reflex_link(const reflex_link&) = delete;
  reflex_link& operator=(const reflex_link&) = delete;
  reflex_link(reflex_link&&) = delete;
  reflex_link& operator=(reflex_link&&) = delete;

  hal::sonar& sonar() override { return reflex_.sonar(); }
  hal::motor& motor() override { return reflex_.motor(); }
  hal::bump& bump() override { return reflex_.bump(); }
  const hal::clock& clock() const override { return inner_->clock(); }
  control::action_profile actions() const override { return inner_->actions(); }
  core::status next_period() override { return inner_->next_period(); }
  void close() override { inner_->close(); }
  std::string describe() const override { return inner_->describe() + " (safety reflex on)"; }
  sim::simulator* simulator() override { return inner_->simulator(); }

  // The supervisor (counters, settings).
  [[nodiscard]] const control::safety_reflex& reflex() const { return reflex_; }

 private:
  std::unique_ptr<robot_link> inner_;
  control::safety_reflex reflex_;
};

}  // namespace rprime::experiment
