#pragma once
/// \file
/// Exact local extrema of scalar signals of a simulated response. The quickness terms of the
/// paper's Eq. (4) (peak rate, peak attitude change, the attitude at the first valley) are values
/// of a signal where its time derivative vanishes. Locating those instants exactly, instead of at
/// output samples, makes the chart point a smooth function of the design, so that finite
/// differences of it converge as the step shrinks. Nonlinear simulations locate them with the
/// integrator's root finding (CVODE CVodeRootInit on the signals' derivatives,
/// SimulationOptions::watch); low-order linear models with their exact solution
/// (ExtremaOfLinearRampResponse). Both give SignalExtrema, from which hq::QuicknessFromExtrema
/// derives the quickness: one extraction for every model.

#include <Eigen/Dense>
#include <vector>

#include "core/analysis/linear_model.hpp"

namespace rotorhq {

/// A scalar signal s = state_weights x + input_weights u of a simulation with state x and input u.
/// Its derivative, whose zeros are the extrema, is state_weights x' + input_weights u'.
struct WatchedSignal {
  Eigen::RowVectorXd state_weights;  ///< size = number of states
  Eigen::RowVectorXd input_weights;  ///< size = number of inputs, or empty (no direct input term)
  /// The signal that is simply state `index` of an n-state model.
  static WatchedSignal State(int index, int num_states);
};

/// A local maximum or minimum of a signal.
struct Extremum {
  double t_s = 0.0;
  double value = 0.0;
  bool maximum = true;  ///< false: a local minimum
  /// At an input corner where the derivative jumps through zero (not a root of a smooth
  /// derivative).
  bool corner = false;
  /// Sensitivity runs only (SimulationOptions with a SensitivityRequest): d value / d p along each
  /// direction integrated, the signal's weights times the state sensitivities at t_s. At a root of
  /// the signal's derivative this is the total derivative of the extremum's value (the envelope
  /// theorem: the shift of t_s does not change the value to first order); at a corner t_s is fixed.
  Eigen::RowVectorXd value_sensitivity = {};
};

/// Every local extremum of one signal over a record [0, t_end], in time order, and its end values.
struct SignalExtrema {
  std::vector<Extremum> extrema;
  double initial_value = 0.0;  ///< at 0+ (after an ideal step's jump, if any)
  double final_value = 0.0;
  double final_slope = 0.0;  ///< ds/dt at the end of the record
  double t_end_s = 0.0;
  /// Sensitivity runs only: d initial_value / d p and d final_value / d p.
  Eigen::RowVectorXd initial_value_sensitivity = {}, final_value_sensitivity = {};
};

/// Classifies a sign change of a derivative d (from d_before to d_after) as an extremum of the
/// signal: +1 a maximum (d falls through zero), -1 a minimum (d rises), 0 none.
int ExtremumKind(double d_before, double d_after);

/// Response of `model` (from rest) to a ramp-to-hold of `amplitude` on input `input` (zero until 0,
/// linear to the amplitude over ramp_s, then held), over [0, duration_s]: the extrema of every
/// output y_i = C_i x + D_i u, located exactly. The exact solution is sampled every dt_s
/// (first-order-hold discretization; the ramp corner must be a multiple of dt_s); where the
/// derivative of an output, C_i (A x + B u) + D_i u', changes sign between two samples, the root is
/// found by Brent's method on the exact solution inside the interval (to machine precision); at the
/// ramp corners, where u' jumps, a sign change of the derivative is a corner extremum.
/// Preconditions (std::invalid_argument): a valid model, 0 <= input < inputs, dt_s > 0, duration_s
/// >= 3 dt_s, ramp_s a multiple of dt_s.
std::vector<SignalExtrema> ExtremaOfLinearRampResponse(const LinearModel& model, int input,
                                                       double amplitude, double ramp_s,
                                                       double duration_s, double dt_s);

/// Extrema of a sampled signal (t strictly increasing, at least 3 samples), for time histories that
/// come without a model (recorded data, a plotted curve): each interior local extremum of the
/// samples refined by the parabola through it and its two neighbours, so accurate to O(dt^3), not
/// exact. A sample extremum whose curvature is more than 4 times its neighbours' is a corner and is
/// not refined. Throws std::invalid_argument for malformed input.
SignalExtrema ExtremaFromSamples(const std::vector<double>& t_s, const std::vector<double>& values);

}  // namespace rotorhq
