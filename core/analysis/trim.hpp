#pragma once
/// \file
/// Trim at a flight condition (FlightCondition; hover only today): Newton's method (Eigen LU,
/// finite-difference Jacobian, backtracking line search) on the azimuth-averaged equations, from a
/// cold start. Unknowns (17): theta0, theta1c, theta1s, theta_tr, phi, theta, the eight flap/lag
/// multiblade displacements and the three inflow states; equations (17): zero mean body
/// accelerations, zero mean multiblade accelerations, zero mean inflow rates. Velocities, rates,
/// multiblade rates and FCS states are zero; heading is `heading_rad`.

#include <string>

#include "core/analysis/flight_condition.hpp"
#include "core/model/controls.hpp"
#include "core/model/fcs.hpp"
#include "core/model/model_parameters.hpp"
#include "core/model/scalar.hpp"
#include "core/model/state.hpp"

namespace rotorhq {

/// Options with documented defaults (Ceres style); Validate() throws std::invalid_argument.
struct TrimOptions {
  int max_iterations = 50;
  double tolerance = 1e-8;  ///< on the normalized residual (max norm), see TrimResult
  double heading_rad = 0.0;
  int azimuth_samples = 0;  ///< 0: use the aircraft's azimuth_samples
  void Validate() const;
};

enum class TrimStatus {
  kConverged,
  kMaxIterations,
  kSingularJacobian,
  kNonFinite,
  kLineSearchFailed
};

struct TrimResult {
  TrimStatus status = TrimStatus::kMaxIterations;
  std::string message;  ///< one sentence a user can act on
  int iterations = 0;
  /// Max over the 17 equations of |residual| / scale: body accelerations over g, angular
  /// accelerations over g/R, multiblade accelerations over Omega^2, inflow rates over 0.01 Omega.
  double normalized_residual = 0;
  StateVector state = StateVector::Zero();  ///< trim state (FCS states zero)
  Controls controls;
  double rotor_power_W = 0;
  double rotor_thrust_N = 0;
  double rotor_torque_Nm = 0;
  double thrust_coefficient = 0;
  double tail_rotor_thrust_N = 0;

  bool converged() const { return status == TrimStatus::kConverged; }
  TrimReference Reference() const;
  /// One-line report, e.g. "converged in 6 iterations (residual 3e-12)".
  std::string Summary() const;
};

/// Trims `m` at `condition`. Throws std::invalid_argument for invalid options or a condition that
/// FlightCondition::Validate refuses (anything but hover today); numerical failure is the status.
TrimResult Trim(const ModelParameters& m, const FlightCondition& condition,
                const TrimOptions& options = {});

std::string_view ToString(TrimStatus status);

/// Derivatives of a converged trim with respect to the design, by the implicit function theorem on
/// the trim equations R(y, X) = 0 (the 17 unknowns y of Trim): dy/dX = -(dR/dy)^-1 dR/dX, with both
/// Jacobians exact (automatic differentiation of the azimuth-averaged model, core/model/scalar.hpp)
/// and one LU factorization for every direction.
struct TrimSensitivity {
  bool ok = false;
  std::string message;  ///< why not, when !ok
  /// d state / d direction (34 x 10; the states trim does not solve for have zero rows).
  Eigen::Matrix<double, kNumStates, kDesignDirections> state;
  /// d (theta0, theta1c, theta1s, theta_tr) / d direction.
  Eigen::Matrix<double, kNumControls, kDesignDirections> controls;
  /// The trim reference as jets: value the trim's, derivatives these sensitivities.
  TrimReferenceT<DesignJet> Reference(const TrimResult& trim) const;
  /// The trim state as jets.
  StateVectorT<DesignJet> State(const TrimResult& trim) const;
};

/// The sensitivities of `trim` (converged, of model `m`) along the directions of `design`: each
/// design parameter's jet derivatives say how it moves along each direction (e.g. unit vectors of
/// the design variables, linked parameters moving together). `options` as given to Trim (its
/// azimuth samples). A singular trim Jacobian is a failure with a message.
TrimSensitivity TrimSensitivities(const ModelParameters& m, const DesignParametersT<DesignJet>& design,
                                  const TrimResult& trim, const TrimOptions& options = {});

}  // namespace rotorhq
