#pragma once
/// \file
/// Azimuth averaging of the time-periodic model: the mean of f over `samples` equally spaced rotor
/// azimuths of one revolution. Trim and linearization work on these averaged (time-invariant)
/// equations.

#include "core/model/helicopter.hpp"

namespace rotorhq {

/// Mean of AirframeDerivatives over the azimuths 2 pi j / samples, j = 0..samples-1. If
/// `diagnostics` is given it receives the mean diagnostics.
StateVector AveragedAirframeDerivatives(const ModelParameters& m, const StateVector& x,
                                        const Controls& controls, int samples,
                                        AirframeDiagnostics* diagnostics = nullptr);

/// The same for any scalar type of core/model/scalar.hpp (exact derivatives with jets).
template <class S>
StateVectorT<S> AveragedAirframeDerivativesT(const ModelParameters& m,
                                             const DesignParametersT<S>& d,
                                             const StateVectorT<S>& x, const ControlsT<S>& controls,
                                             int samples);

/// Mean of ClosedLoopDerivatives over the same azimuths.
StateVector AveragedClosedLoopDerivatives(const ModelParameters& m, const TrimReference& ref,
                                          const StateVector& x, const PilotInputs& pilot,
                                          int samples);

}  // namespace rotorhq
