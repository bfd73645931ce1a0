#pragma once
/// \file
/// Time simulation with SUNDIALS CVODE (BDF, dense linear solver): the full nonlinear,
/// time-periodic model for a pilot-input time history, and any linear model through the same API.
/// Output is sampled at a fixed rate. Numerical failure is a status with a message, never a crash
/// or a silent NaN.

#include <Eigen/Dense>
#include <string>
#include <vector>

#include "core/analysis/extrema.hpp"
#include "core/analysis/linear_model.hpp"
#include "core/analysis/trim.hpp"
#include "core/model/progress.hpp"
#include "core/model/scalar.hpp"

namespace rotorhq {

/// A step-like input on one channel: zero until start_s, a linear ramp to `amplitude` over ramp_s,
/// then a hold (ADS-33's "rapid ramp to a hold"). For the nonlinear model the channel is a
/// PilotAxis and the amplitude is in that axis's unit (rad or rad/s); for a linear model it is the
/// input index.
struct StepInput {
  int channel = kLateral;
  double amplitude = 0.0;
  double start_s = 0.0;
  double ramp_s = 0.2;
  double Value(double t) const;
};

/// Options with documented defaults; Validate() throws std::invalid_argument with one sentence.
struct SimulationOptions {
  double duration_s = 6.0;
  double sample_rate_hz = 100.0;
  double relative_tolerance = 1e-6;
  /// Scales the per-state absolute tolerances (1e-8 rad, 1e-7 rad/s and m/s, 1e-9 inflow at scale
  /// 1).
  double absolute_tolerance_scale = 1.0;
  double initial_azimuth_rad = 0.0;  ///< azimuth of blade 0 at t = 0 (nonlinear model)
  /// Use the linearization about trim as CVODE's Newton-iteration matrix (faster; accuracy
  /// unchanged).
  bool use_trim_jacobian = true;
  /// Called at every output sample with the time reached and duration_s (both in s); return
  /// false to cancel (status kCancelled).
  Progress progress;
  /// Signals whose local extrema are located exactly by CVODE's root finding on their derivatives
  /// (SimulationResult::extrema); the integration restarts at input corners when any are watched.
  /// Nonlinear model: weights on the 34 states and the 4 pilot inputs; linear: its states and
  /// inputs.
  std::vector<WatchedSignal> watch;
  /// Nonlinear model: give CVODE the exact Jacobian of the closed loop (automatic differentiation
  /// of the right-hand side, core/model/scalar.hpp) instead of the constant trim Jacobian; a
  /// trim_jacobian passed to SimulateNonlinear is then not used.
  bool exact_jacobian = false;
  void Validate() const;
};

/// Forward sensitivity analysis of a nonlinear simulation (CVODES): the derivatives of the
/// trajectory along design directions, dS/dt = (df/dx) S + df/dp with both terms exact (the
/// right-hand side differentiated by jets seeded with S's rows and the design's directions).
struct SensitivityRequest {
  DesignParametersT<DesignJet> design;   ///< the model's design parameters, seeded per direction
  TrimReferenceT<DesignJet> reference;   ///< the FCS's trim reference and its sensitivities
  /// d x(0) / d direction: the trim state's sensitivities (the run starts at trim).
  Eigen::Matrix<double, kNumStates, kDesignDirections> initial =
      Eigen::Matrix<double, kNumStates, kDesignDirections>::Zero();
  /// The directions integrated (0..kDesignDirections-1), in the order of the results' columns.
  std::vector<int> directions;
  /// Typical magnitude of each integrated direction's parameter (e.g. |X_i|): the absolute
  /// tolerance of a sensitivity is its state's divided by it, so that X_i dx/dX_i is controlled
  /// like x. Empty: 1.
  std::vector<double> direction_scales;
  /// Sensitivities in CVODES's error test. Off (the default), the steps are the state's alone, so
  /// that the trajectory does not depend on which directions are integrated with it (runs over
  /// groups of directions share it), at no loss of accuracy on this model (README "Exact
  /// gradients": against Richardson-extrapolated differences at tight tolerances, 1e-7 relative).
  bool error_control = false;
};

enum class SimulationStatus { kOk, kIntegratorFailure, kCancelled, kInvalidInput };

struct SimulationResult {
  SimulationStatus status = SimulationStatus::kOk;
  std::string message;  ///< empty when ok
  std::vector<double> time_s;
  Eigen::MatrixXd states;  ///< samples x states
  Eigen::MatrixXd
      outputs;  ///< samples x outputs (linear: y = Cx + Du; nonlinear: the 4 controls, rad)
  Eigen::MatrixXd inputs;              ///< samples x inputs (nonlinear: the 4 pilot inputs)
  std::vector<SignalExtrema> extrema;  ///< one per SimulationOptions::watch entry, when ok
  /// Sensitivity runs only, per sample: d outputs / d direction (the 4 controls x directions; the
  /// states' sensitivities are kept only where they are read, at the watched extrema and ends).
  std::vector<Eigen::MatrixXd> output_sensitivities;
  long steps = 0;
  long rhs_evaluations = 0;
  long sensitivity_rhs_evaluations = 0;
  bool ok() const { return status == SimulationStatus::kOk; }
  /// Column of states/outputs as std::vector.
  std::vector<double> StateColumn(int state) const;
  std::vector<double> OutputColumn(int output) const;
};

/// Nonlinear closed-loop simulation from trim. `inputs` are summed. If `trim_jacobian` is non-null
/// and options.use_trim_jacobian, it is the 34x34 closed-loop A used as CVODE's Newton matrix.
/// With `sensitivities`, the run also integrates the forward sensitivities (SimulationResult's
/// *_sensitivities, and every extremum's value_sensitivity).
SimulationResult SimulateNonlinear(const ModelParameters& m, const TrimResult& trim,
                                   const std::vector<StepInput>& inputs,
                                   const SimulationOptions& options,
                                   const Eigen::MatrixXd* trim_jacobian = nullptr,
                                   const SensitivityRequest* sensitivities = nullptr);

/// The exact closed-loop Jacobian df/dx (34 x 34) at (x, t) of a simulation from `trim` (automatic
/// differentiation), as CVODE uses it with SimulationOptions::exact_jacobian.
Eigen::MatrixXd ClosedLoopJacobian(const ModelParameters& m, const TrimReference& ref,
                                   const StateVector& x, const PilotInputs& pilot,
                                   double azimuth_rad);

/// Linear simulation x' = Ax + Bu from x(0) = x0 (zero if empty); uses the exact A as the Jacobian.
SimulationResult SimulateLinear(const LinearModel& model, const std::vector<StepInput>& inputs,
                                const SimulationOptions& options, const Eigen::VectorXd& x0 = {});

std::string_view ToString(SimulationStatus status);

}  // namespace rotorhq
