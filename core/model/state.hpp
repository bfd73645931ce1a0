#pragma once
/// \file
/// The 34-state layout of the coupled rotor-fuselage-inflow-FCS model (the paper's Eq. (10)), as a
/// table used everywhere states are named: linearization output, condensation, reports and the UI.

#include <Eigen/Dense>
#include <array>
#include <optional>
#include <string_view>

namespace rotorhq {

/// Index of each state in the state vector, in the order of the paper's Eq. (10).
/// Rotor states are multiblade coordinates (N = 4): beta_k = beta0 + beta1c cos(psi_k) + beta1s
/// sin(psi_k)
/// + beta2 (-1)^k for blades k = 0..3 at azimuth psi_k = psi + k*pi/2; likewise zeta (lag, positive
/// lagging). Inflow is Pitt-Peters lambda = lambda0 + lambda1s (r/R) sin(psi) + lambda1c (r/R)
/// cos(psi). FCS states are the command-model states (perturbations from trim).
enum StateIndex : int {
  kU = 0,
  kV,
  kW,  // body velocities, m/s
  kP,
  kQ,
  kR,  // body angular rates, rad/s
  kPhi,
  kTheta,
  kPsi,  // Euler angles (3-2-1), rad
  kBeta0,
  kBeta1c,
  kBeta1s,
  kBeta2,
  kBeta0Dot,
  kBeta1cDot,
  kBeta1sDot,
  kBeta2Dot,
  kZeta0,
  kZeta1c,
  kZeta1s,
  kZeta2,
  kZeta0Dot,
  kZeta1cDot,
  kZeta1sDot,
  kZeta2Dot,
  kLambda0,
  kLambda1c,
  kLambda1s,
  kPhiCmd,
  kPCmd,
  kThetaCmd,
  kQCmd,
  kPsiCmd,
  kRCmd,  // FCS x_c(1..6)
  kNumStates
};

/// Number of airframe states (everything but the six FCS states): the bare-airframe model's size.
inline constexpr int kNumAirframeStates = kPhiCmd;
inline constexpr int kNumFcsStates = kNumStates - kNumAirframeStates;

enum class StateGroup { kRigidBody, kFlap, kLag, kInflow, kFcs };

/// One row of the state table.
struct StateInfo {
  std::string_view name;  ///< short ASCII name used in files and on the command line, e.g. "beta1c"
  std::string_view symbol;  ///< display symbol, e.g. "β1c"
  std::string_view unit;    ///< SI unit, e.g. "rad/s"
  StateGroup group;
  std::string_view description;  ///< one line for reports
};

using StateVector = Eigen::Matrix<double, kNumStates, 1>;
/// The state vector of another scalar type (core/model/scalar.hpp).
template <class S>
using StateVectorT = Eigen::Matrix<S, kNumStates, 1>;

/// The table, indexed by StateIndex.
const std::array<StateInfo, kNumStates>& StateTable();

/// Name of a state group for reports ("rigid body", "flap", ...).
std::string_view GroupName(StateGroup group);

/// Looks a state up by its short name (as in StateInfo::name); nullopt if unknown.
std::optional<int> FindState(std::string_view name);

}  // namespace rotorhq
