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

#include "core/analysis/linearization_sensitivity.hpp"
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

/// Flies the quickness manoeuvre of pilot axis `input` (kLateral, kLongitudinal: the attitude
/// step; kPedal: the pedal pulse of the yaw quickness) from the baseline's trim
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

/// Exact gradients of the constraints that read the closed-loop linearization (bandwidth, phase
/// delay, rotor and closed-loop stability, attitude hold), from the linearization's exact design
/// derivatives (ClosedLoopLinearizationSensitivity: the trim moving by its sensitivities):
///  - an eigenvalue constraint (Re lambda of a selected mode plus a margin): d lambda =
///    w^H dA v / (w^H v) for every mode (DifferentiateEigenvalues), then the constraint evaluated on
///    the modes moved by +-h d lambda (its value is linear in the eigenvalues, so this is exact to
///    round-off; it keeps the constraint's own selection of the mode). A constraint whose value a
///    mode without derivative (a double root) decides has none;
///  - a bandwidth chart: d omega_BW and d tau_p by the implicit crossings (DifferentiateBandwidth),
///    composed with the Level 1 boundary's dg/dx, dg/dy as the finite-difference path does;
///  - any other (the attitude hold): the criterion differenced along the exact linearization,
///    (g(L + h dL) - g(L - h dL)) / 2h with L the baseline's closed loop: no trim and no model
///    evaluation in the difference, only the criterion's own truncation error.
struct LinearizationGradients {
  bool ok = false;
  std::string message;  ///< why none (the trim sensitivities or the jets failed), when !ok
  std::vector<int> variables;  ///< the design variables differentiated
  /// Per constraint of the registry: whether its row is exact here, the row (dg/dX_i per SI unit,
  /// zero for skipped variables), how it was obtained, or why not (`method` empty then).
  std::vector<bool> exact;
  std::vector<std::array<double, kNumDesignVariables>> rows;
  std::vector<std::string> method;
  std::vector<std::string> failure;
  double seconds = 0;  ///< CPU time of all of it (every thread)
};

/// The exact rows of every constraint whose gradient path is kLinearization or kBandwidthChart.
/// `trim` (the baseline trim's sensitivities, e.g. of a sensitivity run) saves recomputing them.
LinearizationGradients ExactLinearizationGradients(
    const Problem& problem, const Evaluation& baseline,
    const std::array<bool, kNumDesignVariables>& skip, const TrimSensitivity* trim = nullptr,
    int threads = 2);

}  // namespace rotorhq
