#include "core/analysis/azimuth_average.hpp"

#include <numbers>

namespace rotorhq {

StateVector AveragedAirframeDerivatives(const ModelParameters& m, const StateVector& x,
                                        const Controls& controls, int samples,
                                        AirframeDiagnostics* diagnostics) {
  StateVector sum = StateVector::Zero();
  AirframeDiagnostics acc, one;
  for (int j = 0; j < samples; ++j) {
    const double psi = 2.0 * std::numbers::pi * j / samples;
    sum += AirframeDerivatives(m, x, controls, psi, diagnostics ? &one : nullptr);
    if (diagnostics) {
      acc.rotor_thrust_N += one.rotor_thrust_N;
      acc.rotor_torque_Nm += one.rotor_torque_Nm;
      acc.rotor_power_W += one.rotor_power_W;
      acc.thrust_coefficient += one.thrust_coefficient;
      acc.tail_rotor_thrust_N += one.tail_rotor_thrust_N;
      acc.rotor_aero_force_N += one.rotor_aero_force_N;
    }
  }
  if (diagnostics) {
    const double inv = 1.0 / samples;
    diagnostics->rotor_thrust_N = acc.rotor_thrust_N * inv;
    diagnostics->rotor_torque_Nm = acc.rotor_torque_Nm * inv;
    diagnostics->rotor_power_W = acc.rotor_power_W * inv;
    diagnostics->thrust_coefficient = acc.thrust_coefficient * inv;
    diagnostics->tail_rotor_thrust_N = acc.tail_rotor_thrust_N * inv;
    diagnostics->rotor_aero_force_N = acc.rotor_aero_force_N * inv;
  }
  return sum / samples;
}

template <class S>
StateVectorT<S> AveragedAirframeDerivativesT(const ModelParameters& m,
                                             const DesignParametersT<S>& d,
                                             const StateVectorT<S>& x, const ControlsT<S>& controls,
                                             int samples) {
  StateVectorT<S> sum = StateVectorT<S>::Zero();
  for (int j = 0; j < samples; ++j) {
    const double psi = 2.0 * std::numbers::pi * j / samples;
    sum += AirframeDerivativesT<S>(m, d, x, controls, psi);
  }
  return sum / S(samples);
}

template StateVectorT<WideJet> AveragedAirframeDerivativesT(const ModelParameters&,
                                                            const DesignParametersT<WideJet>&,
                                                            const StateVectorT<WideJet>&,
                                                            const ControlsT<WideJet>&, int);

StateVector AveragedClosedLoopDerivatives(const ModelParameters& m, const TrimReference& ref,
                                          const StateVector& x, const PilotInputs& pilot,
                                          int samples) {
  StateVector sum = StateVector::Zero();
  for (int j = 0; j < samples; ++j) {
    sum += ClosedLoopDerivatives(m, ref, x, pilot, 2.0 * std::numbers::pi * j / samples);
  }
  return sum / samples;
}

}  // namespace rotorhq
