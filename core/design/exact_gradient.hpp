#pragma once
/// \file
/// Exact design derivatives of the full nonlinear model (GradientMethod::kExact): no finite
/// differences and no low-order model.
///  - Trim: dy/dX from the implicit function theorem on the trim equations (TrimSensitivities).
///  - Manoeuvre: CVODES forward sensitivities S = dx/dX of the closed-loop nonlinear manoeuvre
///    (blades at true azimuth), S(0) the trim state's sensitivities, dS/dt = (df/dx) S + df/dX
///    with both Jacobians exact (automatic differentiation, core/model/scalar.hpp).
///  - Quickness terms of Eq. (4): Delta_pk, Delta_min and p_pk are values of a signal s at an
///    extremum t*, where ds/dt = 0, so d s(t*(X), X)/dX = ds/dX at t* (envelope theorem): the
///    signal's weights times S(t*), minus the trim attitude's sensitivity for the attitude change.
///    Chart coordinates: x = Delta_min, y = p_pk / Delta_pk, so dy = (dp_pk - y dDelta_pk) /
///    Delta_pk.
///  - Non-smooth cases, where the derivative is one-sided: the largest extremum changes identity
///    (two peaks of equal height), a valley appears or disappears (Delta_min switches between the
///    valley and Delta_pk; ComputeQuickness keeps Delta_min continuous there, so the derivative
///    jumps but the value does not), an extremum at an input corner (t* fixed: its derivative is
///    S(t_corner), exact) and the quickness cap of the chart (in the geometry, not here). The method
///    returns the derivative of the branch the baseline is on, as finite differences of a small
///    step would.

#include <array>
#include <string>
#include <vector>

#include "core/analysis/simulate.hpp"
#include "core/analysis/trim.hpp"
#include "core/design/problem.hpp"
#include "core/hq/chart.hpp"

namespace rotorhq {

/// One manoeuvre of the baseline with its forward sensitivities.
struct ManeuverSensitivity {
  bool ok = false;
  std::string message;  ///< why not, when !ok
  int input = kLateral;
  std::vector<int> variables;  ///< the design variables differentiated (columns below)
  TrimSensitivity trim;
  SimulationResult simulation;  ///< with state, output and extremum sensitivities
  double seconds = 0;           ///< CPU time: trim sensitivities + sensitivity simulation
  double worker_seconds = 0;    ///< of which on threads other than the caller's
};

/// Flies the manoeuvre of pilot axis `input` (kLateral or kLongitudinal) from the baseline's trim
/// with forward sensitivities along every design variable not in `skip`, the variables split over
/// `threads` concurrent integrations (deterministic: the same groups every time; `seconds` counts
/// every thread's CPU time).
ManeuverSensitivity SimulateManeuverSensitivity(const Problem& problem, const Evaluation& baseline,
                                                int input,
                                                const std::array<bool, kNumDesignVariables>& skip,
                                                int threads = 2);

/// The quickness chart point of a sensitivity run and its exact derivatives.
struct QuicknessSensitivity {
  bool ok = false;
  std::string message;
  hq::ChartPoint point;   ///< (Delta_min rad, p_pk / Delta_pk 1/s), as ComputeQuickness finds it
  Eigen::RowVectorXd dx;  ///< d Delta_min / dX per differentiated variable
  Eigen::RowVectorXd dy;  ///< d (p_pk / Delta_pk) / dX
};
QuicknessSensitivity QuicknessDerivatives(const ManeuverSensitivity& run);

/// d J / dX of the manoeuvre's control effort (ManeuverControlEffort), exact on the sampled
/// history: ControlEffort differentiated through the controls' sensitivities.
Eigen::RowVectorXd ControlEffortDerivative(const ManeuverSensitivity& run, const TrimResult& trim,
                                           const ObjectiveSettings& settings);

}  // namespace rotorhq
