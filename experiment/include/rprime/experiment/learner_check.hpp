// The one check of a learner's settings before anything learns with them:
// core's rules for the agent configuration, then for the fuzzy bands
// (core::describe_invalid of each). `rprime train|run|teleop|experiment`
// (build_agent) and the sweep's planner (plan_experiment) both call it and
// word the refusal for their callers.
#pragma once

#include <cstdint>

#include "rprime/core/agent.hpp"
#include "rprime/core/fuzzy.hpp"

namespace rprime::experiment {

// What check_learner() refuses, and why.
struct learner_fault {
  // Which of the two settings is refused.
  enum class part : std::uint8_t {
    none,   // both are valid
    agent,  // core::describe_invalid(agent_config) refuses the configuration
    bands,  // core::describe_invalid(band_config) refuses the bands
  };
  part where = part::none;    // the first part refused
  const char* why = nullptr;  // core's reason; nullptr when where is none
  // true when something is refused.
  explicit operator bool() const { return where != part::none; }
};

// Checks `ac`, then `bc`: the first fault, or part::none.
learner_fault check_learner(const core::agent_config& ac, const core::band_config& bc);

}  // namespace rprime::experiment
