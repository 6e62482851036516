// The one check of a learner's settings (experiment/learner_check.hpp) and
// the sweep planner's refusal worded from it.
#include <catch2/catch.hpp>

#include <cstring>
#include <string>

#include "rprime/experiment/experiment.hpp"
#include "rprime/experiment/learner_check.hpp"

using namespace rprime;
using rprime::experiment::check_learner;
using rprime::experiment::learner_fault;

namespace {

core::band_config overlapping_bands() {
  core::band_config b;
  b.half_width_mm[1] = 400;  // 500..1300 mm overlaps band 0's 375..525 mm
  return b;
}

}  // namespace

TEST_CASE("check_learner accepts the defaults and names the first refused part with core's reason",
          "[cli][experiment]") {
  CHECK_FALSE(check_learner(core::agent_config{}, core::band_config{}));
  CHECK(check_learner(core::agent_config{}, core::band_config{}).why == nullptr);

  core::agent_config bad_agent;
  bad_agent.alpha = core::q30{};  // alpha 0
  REQUIRE(core::describe_invalid(bad_agent) != nullptr);
  const learner_fault a = check_learner(bad_agent, core::band_config{});
  CHECK(a.where == learner_fault::part::agent);
  CHECK(std::strcmp(a.why, core::describe_invalid(bad_agent)) == 0);

  REQUIRE(core::describe_invalid(overlapping_bands()) != nullptr);
  const learner_fault b = check_learner(core::agent_config{}, overlapping_bands());
  CHECK(b.where == learner_fault::part::bands);
  CHECK(std::strcmp(b.why, core::describe_invalid(overlapping_bands())) == 0);

  // Both wrong: the agent configuration is reported first.
  CHECK(check_learner(bad_agent, overlapping_bands()).where == learner_fault::part::agent);
}

TEST_CASE("plan_experiment refuses a condition whose scaled bands core refuses, naming the condition",
          "[cli][experiment]") {
  experiment::experiment_spec spec;
  spec.seeds = 1;
  spec.conditions[0].band_scale = 4.0;  // half-widths 300/600/1000 mm: core refuses them
  experiment::experiment_result plan;
  const auto planned = experiment::plan_experiment(spec, plan);
  REQUIRE_FALSE(planned);
  const std::string error = planned.error().message;
  CHECK(error.rfind("bands for " + spec.conditions[0].label() + " (half-widths 300/600/1000 mm): ", 0) == 0);
  core::band_config scaled;
  scaled.half_width_mm[0] = 300;
  scaled.half_width_mm[1] = 600;
  scaled.half_width_mm[2] = 1000;
  CHECK(error.substr(error.find("): ") + 3) == core::describe_invalid(scaled));
}
