// Named learner variants: the arms of `rprime experiment --variant`.
//
// A variant is a base algorithm plus changes to a run_spec (agent fields,
// encoder, safety reflex). The four plain algorithms are variants too
// (r, rprime, q, qprime: exactly the paper's rules), so `--algo r,rprime`
// and `--variant r,rprime` run the same arms. Any name may carry the
// suffix "+reflex": the same learner with the HAL-side safety reflex on
// (control/safety_reflex.hpp); such arms are reported separately and never
// enter the win rule's family.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "rprime/experiment/runner.hpp"

namespace rprime::host {

// One registered variant.
struct variant_def {
  const char* name;         // e.g. "rprime-acted"
  const char* description;  // one line, for --help and docs
  void (*apply)(run_spec&);  // changes the run (after the condition is applied)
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
  // The reference arm "teacher": the scripted teacher drives every phase;
  // never a win-rule candidate.
  [[nodiscard]] bool is_reference() const;
};

// Returns: true and `out` for a known name (with optional "+reflex");
// false with `error` naming the known variants otherwise.
bool parse_arm(std::string_view name, arm_def& out, std::string& error);

// The names of every registered variant, comma-separated (for messages).
std::string variant_names();

}  // namespace rprime::host
