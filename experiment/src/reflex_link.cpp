#include "rprime/experiment/reflex_link.hpp"

namespace rprime::experiment {
namespace {

control::reflex_config with_actions(control::reflex_config cfg, const robot_link& inner) {
  cfg.actions = inner.actions();
  return cfg;
}

}  // namespace

reflex_link::reflex_link(std::unique_ptr<robot_link> inner, control::reflex_config cfg)
    : inner_(std::move(inner)),
      reflex_(inner_->sonar(), inner_->bump(), inner_->motor(), inner_->clock(), with_actions(cfg, *inner_)) {}

reflex_link::~reflex_link() { inner_->close(); }

}  // namespace rprime::experiment
