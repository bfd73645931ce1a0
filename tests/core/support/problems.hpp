#pragma once
// The default design problem of the core tests, its evaluation at the default design, and the
// published anomaly design.

#include "core/design/problem.hpp"
#include "sessions/spec_file.hpp"

namespace rotorhq::testing {

/// The default problem: the built-in ADS-33 charts, default settings, the paper's constraints.
inline Problem DefaultProblem() {
  Problem p;
  p.charts = sessions::LoadBuiltInSpec();
  return p;
}

/// DefaultProblem() with StandardConstraints(): the paper's and the criteria beyond it.
inline Problem StandardProblem() {
  Problem p = DefaultProblem();
  p.constraints = StandardConstraints();
  return p;
}

/// DefaultProblem() and its evaluation at DefaultDesign(), computed once per test executable.
struct DefaultCase {
  Problem problem = DefaultProblem();
  Evaluation ev = Evaluate(problem, DefaultDesign());
};
inline const DefaultCase& DefaultEvaluated() {
  static const DefaultCase c;
  return c;
}

/// The published anomaly design of the rotor-mode identification (README), in DesignVariable order.
/// The tenth value is a_r: the yaw pole was fixed at 2.5 rad/s when the design was published.
inline Design PublishedAnomalyDesign() {
  Design d;
  d.values = {-0.026655645355465912,
              0.3559865057271467,
              1.0,
              -0.1808241212592549,
              4.1371875597819985,
              5.427079721081211,
              52268.18249945107,
              74225.2426821974,
              0.5152175478111124,
              2.5};
  return d;
}

}  // namespace rotorhq::testing
