#include "rprime/experiment/learner_check.hpp"

namespace rprime::experiment {

learner_fault check_learner(const core::agent_config& ac, const core::band_config& bc) {
  if (const char* why = core::describe_invalid(ac)) return {learner_fault::part::agent, why};
  if (const char* why = core::describe_invalid(bc)) return {learner_fault::part::bands, why};
  return {};
}

}  // namespace rprime::experiment
