#pragma once
/// \file
/// Pitt-Peters three-state dynamic inflow (helicopter-model.md section 4), hover form:
/// [M]{lambda}' + [V][L]^-1 {lambda} = {C_T, C_s, C_c}, with M = diag(8/(3 pi), 16/(45 pi), 16/(45
/// pi)), L = diag(1/2, 2, 2), V = diag(V_T, V_m, V_m), ()' = d/d(Omega t). The moment forcings are
/// the thrust-weighted first harmonics C_s = sum dT (r/R) sin(psi) / (rho A (Omega R)^2) and
/// likewise C_c with cos(psi), so a lift excess on the psi = 90 deg side raises lambda1s (steady
/// hover: lambda1s = C_s / lambda0, the differential-momentum result).

#include "core/model/scalar.hpp"

namespace rotorhq {

/// S is the scalar type (core/model/scalar.hpp); omega is a constant of the model.
template <class S = double>
struct InflowInputsT {
  S lambda0 = S(0), lambda1c = S(0), lambda1s = S(0);
  S thrust_coefficient = S(0);      ///< C_T (aerodynamic)
  S sin_moment_coefficient = S(0);  ///< C_s
  S cos_moment_coefficient = S(0);  ///< C_c
  S climb_inflow = S(0);            ///< lambda_c = hub velocity up the shaft / (Omega R)
  S advance_ratio = S(0);           ///< mu = in-plane hub speed / (Omega R)
  double omega_rad_s = 0;
};
using InflowInputs = InflowInputsT<double>;

template <class S = double>
struct InflowDerivativesT {
  S lambda0_dot = S(0), lambda1c_dot = S(0), lambda1s_dot = S(0);  ///< 1/s
};
using InflowDerivatives = InflowDerivativesT<double>;

InflowDerivatives PittPetersDerivatives(const InflowInputs& in);
template <class S>
InflowDerivativesT<S> PittPetersDerivativesT(const InflowInputsT<S>& in);

}  // namespace rotorhq
