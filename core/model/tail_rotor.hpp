#pragma once
/// \file
/// Tail rotor: quasi-static thrust from blade-element theory with uniform inflow from momentum
/// theory, C_T = (sigma a / 2)(theta / 3 - (lambda_c + lambda_i) / 2) = 2 lambda_i |lambda_i +
/// lambda_c|, thrust along +y body (to starboard). The inflow is solved to convergence at every
/// call (no state).

#include <Eigen/Dense>

#include "core/model/model_parameters.hpp"
#include "core/model/scalar.hpp"

namespace rotorhq {

/// S is the scalar type (core/model/scalar.hpp).
template <class S = double>
struct TailRotorInputsT {
  S collective_rad = S(0);
  Vector3T<S> velocity_m_s = Vector3T<S>::Zero();  ///< body V
  Vector3T<S> rates_rad_s = Vector3T<S>::Zero();   ///< body omega
};
using TailRotorInputs = TailRotorInputsT<double>;

template <class S = double>
struct TailRotorOutputT {
  S thrust_N = S(0);
  S induced_inflow = S(0);  ///< lambda_i
  Vector3T<S> force_N = Vector3T<S>::Zero();
  Vector3T<S> moment_about_cg_Nm = Vector3T<S>::Zero();
};
using TailRotorOutput = TailRotorOutputT<double>;

TailRotorOutput EvaluateTailRotor(const ModelParameters& m, const TailRotorInputs& in);
/// The same for any scalar type: the inflow is solved in double, then one Newton step in S from the
/// converged value gives its exact derivative (implicit function theorem: -F_p / F_lambda).
template <class S>
TailRotorOutputT<S> EvaluateTailRotorT(const ModelParameters& m, const TailRotorInputsT<S>& in);

}  // namespace rotorhq
