#pragma once
/// \file
/// The coupled rotor-fuselage-inflow-FCS model x' = f(x, u, t) of the paper's Eq. (1): wiring of
/// the sub-models (rotor blades, Pitt-Peters inflow, tail rotor, rigid fuselage, FCS). Stateless:
/// every function is a pure function of (parameters, state, inputs, rotor azimuth). The rotor
/// azimuth of blade 0 is psi = Omega t (+ an initial phase); the model is periodic in it.

#include "core/model/controls.hpp"
#include "core/model/fcs.hpp"
#include "core/model/model_parameters.hpp"
#include "core/model/scalar.hpp"
#include "core/model/state.hpp"

namespace rotorhq {

/// Loads and rotor quantities at one evaluation, for reports and checks (SI, body axes).
struct AirframeDiagnostics {
  double rotor_thrust_N = 0;      ///< aerodynamic thrust along the shaft
  double rotor_torque_Nm = 0;     ///< aerodynamic shaft torque
  double rotor_power_W = 0;       ///< torque * Omega
  double thrust_coefficient = 0;  ///< C_T
  double tail_rotor_thrust_N = 0;
  Eigen::Vector3d rotor_aero_force_N = Eigen::Vector3d::Zero();
};

/// Derivatives of the 28 airframe states (FCS states' entries are left zero) for given swashplate
/// and tail-rotor controls at rotor azimuth `azimuth_rad`.
StateVector AirframeDerivatives(const ModelParameters& m, const StateVector& x,
                                const Controls& controls, double azimuth_rad,
                                AirframeDiagnostics* diagnostics = nullptr);

/// Derivatives of all 34 states with the FCS closing the loop about `ref` for the pilot's inputs.
StateVector ClosedLoopDerivatives(const ModelParameters& m, const TrimReference& ref,
                                  const StateVector& x, const PilotInputs& pilot,
                                  double azimuth_rad, AirframeDiagnostics* diagnostics = nullptr);

/// The same right-hand sides for any scalar type S of core/model/scalar.hpp, with the design's
/// parameters `d` and the trim reference as S (the double overloads above read m.design): with
/// jets, the derivatives of x' with respect to whatever the inputs were seeded with, exact.
/// Diagnostics are the double overloads' only.
template <class S>
StateVectorT<S> AirframeDerivativesT(const ModelParameters& m, const DesignParametersT<S>& d,
                                     const StateVectorT<S>& x, const ControlsT<S>& controls,
                                     double azimuth_rad, AirframeDiagnostics* diagnostics = nullptr);
template <class S>
StateVectorT<S> ClosedLoopDerivativesT(const ModelParameters& m, const DesignParametersT<S>& d,
                                       const TrimReferenceT<S>& ref, const StateVectorT<S>& x,
                                       const PilotInputsT<S>& pilot, double azimuth_rad,
                                       AirframeDiagnostics* diagnostics = nullptr);

/// Individual-blade flap and lag angles and rates of blade k from the multiblade states (N = 4).
template <class S = double>
struct BladeCoordinatesT {
  S beta, beta_dot, zeta, zeta_dot;
};
using BladeCoordinates = BladeCoordinatesT<double>;
BladeCoordinates BladeFromMultiblade(const StateVector& x, int k, double azimuth_rad,
                                     double omega_rad_s);

}  // namespace rotorhq
