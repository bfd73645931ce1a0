#pragma once
/// \file
/// Model-following flight control system (ADOCS-like), six states (helicopter-model.md section 5):
/// per axis a command model gives the desired attitude and rate; an inverse of a first-order rate
/// model of the baseline aircraft gives the feed-forward control; feedback acts on the
/// model-following errors.
///   roll:  phi_m'' = a1 a2 (K_phi d_lat - phi_m) - (a1 + a2) phi_m'     (a2 = a1, linked)
///          theta1c = theta1c_trim + (p_m' - L_p p_m) / L_theta1c + k_phi (phi_m - dphi) + k_p (p_m
///          - p)
///                    + dtheta1c_comp   (velocity compensation, FcsParameters: attitude hold)
///   pitch: the same with a3 = a4, M_q, M_theta1s, k_theta, k_q on theta1s (+ dtheta1s_comp)
///   yaw:   r_m' = a_r (K_r d_ped - r_m), psi_m' = r_m (rate command, heading hold; a_r is the
///          design variable X10)
///          theta_tr = theta_tr_trim + (r_m' - N_r r_m) / N_theta0TR + k_psi (psi_m - dpsi) + k_r
///          (r_m - r)
///   collective: theta0 = theta0_trim + K_col d_col.
/// d* are pilot inputs, dphi = phi - phi_trim, etc. Linear in states and inputs by construction.

#include <array>

#include "core/model/controls.hpp"
#include "core/model/model_parameters.hpp"
#include "core/model/scalar.hpp"
#include "core/model/state.hpp"

namespace rotorhq {

/// The trim point the FCS acts about: trim controls and attitudes (S: the scalar type, whose
/// derivatives are the trim's sensitivities when the design is differentiated).
template <class S = double>
struct TrimReferenceT {
  ControlsT<S> controls;
  S phi_rad = S(0), theta_rad = S(0), psi_rad = S(0);
  S u_m_s = S(0),
    v_m_s = S(0);  ///< trim body velocities (the velocity compensation acts on changes)
};
using TrimReference = TrimReferenceT<double>;
/// Every quantity of r mapped by f (one scalar type to another).
template <class S, class T, class F>
TrimReferenceT<S> MapReference(const TrimReferenceT<T>& r, F f) {
  TrimReferenceT<S> c;
  c.controls = {f(r.controls.theta0), f(r.controls.theta1c), f(r.controls.theta1s),
                f(r.controls.theta_tr)};
  c.phi_rad = f(r.phi_rad);
  c.theta_rad = f(r.theta_rad);
  c.psi_rad = f(r.psi_rad);
  c.u_m_s = f(r.u_m_s);
  c.v_m_s = f(r.v_m_s);
  return c;
}
/// The reference as another scalar type, with no derivatives (constants).
template <class S>
TrimReferenceT<S> CastReference(const TrimReference& r) {
  return MapReference<S>(r, [](double v) { return S(v); });
}

template <class S = double>
struct FcsOutputT {
  ControlsT<S> controls;                     ///< swashplate and tail-rotor commands, rad
  std::array<S, kNumFcsStates> state_dot{};  ///< derivatives of x_c(1..6)
};
using FcsOutput = FcsOutputT<double>;

FcsOutput EvaluateFcs(const ModelParameters& m, const TrimReference& ref, const StateVector& x,
                      const PilotInputs& pilot);
/// The same for any scalar type, with the design's gains and poles `d` (the double overload reads
/// m.design).
template <class S>
FcsOutputT<S> EvaluateFcsT(const ModelParameters& m, const DesignParametersT<S>& d,
                           const TrimReferenceT<S>& ref, const StateVectorT<S>& x,
                           const PilotInputsT<S>& pilot);

}  // namespace rotorhq
