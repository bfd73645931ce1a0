#include "core/model/inflow.hpp"

#include <cmath>
#include <numbers>

namespace rotorhq {

template <class S>
InflowDerivativesT<S> PittPetersDerivativesT(const InflowInputsT<S>& in) {
  using std::sqrt;
  const S lambda_total = in.climb_inflow + in.lambda0;
  // Mass-flow parameters; the floor keeps the equations regular through zero thrust.
  const S vt =
      AtLeast<S>(S(sqrt(in.advance_ratio * in.advance_ratio + lambda_total * lambda_total)), 1e-3);
  const S vm =
      (in.advance_ratio * in.advance_ratio + lambda_total * (lambda_total + in.lambda0)) / vt;
  const double m0_inv = 3.0 * std::numbers::pi / 8.0;
  const double m1_inv = 45.0 * std::numbers::pi / 16.0;
  InflowDerivativesT<S> d;
  d.lambda0_dot = in.omega_rad_s * m0_inv * (in.thrust_coefficient - 2.0 * vt * in.lambda0);
  d.lambda1s_dot = in.omega_rad_s * m1_inv * (in.sin_moment_coefficient - 0.5 * vm * in.lambda1s);
  d.lambda1c_dot = in.omega_rad_s * m1_inv * (in.cos_moment_coefficient - 0.5 * vm * in.lambda1c);
  return d;
}

InflowDerivatives PittPetersDerivatives(const InflowInputs& in) {
  return PittPetersDerivativesT<double>(in);
}

template InflowDerivativesT<double> PittPetersDerivativesT(const InflowInputsT<double>&);
template InflowDerivativesT<DesignJet> PittPetersDerivativesT(const InflowInputsT<DesignJet>&);
template InflowDerivativesT<WideJet> PittPetersDerivativesT(const InflowInputsT<WideJet>&);
template InflowDerivativesT<HalfJet> PittPetersDerivativesT(const InflowInputsT<HalfJet>&);
template InflowDerivativesT<TangentJet> PittPetersDerivativesT(const InflowInputsT<TangentJet>&);

}  // namespace rotorhq
