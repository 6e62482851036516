#include "rprime/experiment/reflex_link.hpp"

namespace rprime::host {

reflex_link::reflex_link(std::unique_ptr<robot_link> inner, control::reflex_config cfg)
    : inner_(std::move(inner)), reflex_(inner_->sonar(), inner_->bump(), inner_->motor(), inner_->clock(), cfg) {}

reflex_link::~reflex_link() { inner_->close(); }

}  // namespace rprime::host
