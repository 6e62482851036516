// Named learner variants: the arms of `rprime experiment --variant`.
//
// A variant is a base algorithm plus changes to a run_spec (agent fields,
// encoder, safety reflex). Every plain algorithm (core::algorithms) is a
// variant too, with its rule as published, so `--algo r,rprime` and
// `--variant r,rprime` run the same arms. Any name may carry the
// suffix "+reflex": the same learner with the HAL-side safety reflex on
// (control/safety_reflex.hpp); such arms are reported separately and never
// enter the win rule's family.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "rprime/experiment/runner.hpp"

namespace rprime::experiment {

// What an arm is to the win rule (experiment.hpp, win_rule).
enum class arm_role : std::uint8_t {
  candidate,  // judged against the baseline
  baseline,   // a published learner the candidates must beat (the better of those in the sweep)
  reference,  // reported beside the others (ratios to it), never judged: the scripted teacher
};

// One registered variant.
struct variant_def {
  const char* name = nullptr;         // e.g. "rprime-acted"
  const char* description = nullptr;  // one line, for --help and docs
  void (*apply)(run_spec&) = nullptr;  // changes the run (after the condition is applied)
  arm_role role = arm_role::candidate;  // its part in the win rule
  // A research arm of `rprime experiment` only (its run_spec needs the
  // runner, e.g. a shield plan): `rprime train --variant` refuses it.
  bool experiment_only = false;
};

// Every registered variant, in a stable order.
const std::vector<variant_def>& variants();

// A parsed arm name: a registered variant, optionally with the reflex.
struct arm_def {
  std::string name;  // as given, e.g. "q+reflex"
  const variant_def* variant = nullptr;  // never nullptr after parse_arm() succeeds
  bool reflex = false;  // "+reflex" suffix
  // Applies the variant (and the reflex) to `r`.
  void apply(run_spec& r) const;
  // A reference arm (the variant's role; "teacher": the scripted teacher
  // drives every phase); never a win-rule candidate.
  [[nodiscard]] bool is_reference() const;
  // A win-rule baseline: a baseline variant without the reflex.
  [[nodiscard]] bool is_baseline() const;
  // A win-rule candidate: a candidate variant without the reflex (arms
  // with the reflex are reported, never judged).
  [[nodiscard]] bool is_candidate() const;
};

// Fills `out` for a known name (with optional "+reflex"); otherwise fails
// naming the known variants (out.name is `name` either way).
posix::result<void> parse_arm(std::string_view name, arm_def& out);

// The names of every registered variant, comma-separated (for messages).
std::string variant_names();

}  // namespace rprime::experiment
