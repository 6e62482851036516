// Hand-made session steps for the tests of the step sinks (metrics and
// evaluation recorders).
#pragma once

#include "rprime/host/session.hpp"

namespace cli_test {

// A step of phase `p` with ground truth: action `a`, ending in contact when
// `bump`, `moved_mm` of path, and the pose after it at (x_mm, y_mm).
inline rprime::host::step_event truth_step(rprime::host::phase p, rprime::action a, bool bump, double moved_mm,
                                           double x_mm, double y_mm = 0.0) {
  rprime::host::step_event e;
  e.ph = p;
  e.act = a;
  e.bump_after = bump;
  e.has_truth = true;
  e.moved_mm = moved_mm;
  e.x_mm = x_mm;
  e.y_mm = y_mm;
  return e;
}

}  // namespace cli_test
