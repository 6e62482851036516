// Hand-made session steps for the tests of the step sinks (metrics and
// evaluation recorders).
#pragma once

#include "rprime/experiment/phase_runner.hpp"

namespace cli_test {

// A step of phase `p` with ground truth: action `a`, ending in contact when
// `bump`, `moved_mm` of path, and the pose after it at (x_mm, y_mm).
inline rprime::experiment::step_event truth_step(rprime::experiment::phase p, rprime::core::action a, bool bump, double moved_mm,
                                           double x_mm, double y_mm = 0.0) {
  return {.ph = p, .act = a, .bump_after = bump, .has_truth = true, .moved_mm = moved_mm, .x_mm = x_mm, .y_mm = y_mm};
}

}  // namespace cli_test
