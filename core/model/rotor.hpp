#pragma once
/// \file
/// Main rotor: N rigid blades, each evaluated at its own azimuth, with an offset flap/lag hinge,
/// root springs with Ormiston-Hodges coupling, quasi-steady blade-element aerodynamics integrated
/// by Gauss quadrature, and the blades' inertial coupling with the fuselage.
///
/// The equations of the whole rotor-fuselage system are written with Kane's method in the
/// generalized speeds z = (V, omega, beta_dot_k, zeta_dot_k): sum over bodies of (dv/dz)^T (f - a
/// dm) = 0. Each blade is a straight line of mass from the hinge point d0 along the unit vector
/// e_b, so its contribution reduces to the mass integrals M_b, S_b, I_b and two force resultants
/// (the aerodynamic force and its first moment about the hinge). This routine adds one blade's
/// terms to the system mass matrix and right-hand side.

#include <Eigen/Dense>

#include "core/model/controls.hpp"
#include "core/model/model_parameters.hpp"
#include "core/model/scalar.hpp"

namespace rotorhq {

/// Size of the acceleration vector solved for: body V_dot (3), omega_dot (3), blade beta_ddot (4),
/// blade zeta_ddot (4).
inline constexpr int kNumAccelerations = 14;
template <class S>
using SystemMatrixT = Eigen::Matrix<S, kNumAccelerations, kNumAccelerations>;
template <class S>
using SystemVectorT = Eigen::Matrix<S, kNumAccelerations, 1>;
using SystemMatrix = SystemMatrixT<double>;
using SystemVector = SystemVectorT<double>;

/// Kinematic state of one blade and of the body it is attached to, SI units, body axes; S is the
/// scalar type (core/model/scalar.hpp).
template <class S = double>
struct BladeInputsT {
  int index = 0;                   ///< blade k = 0..N-1
  double azimuth_rad = 0;          ///< psi_k
  S beta = S(0), beta_dot = S(0);  ///< flap angle (up) and rate
  S zeta = S(0), zeta_dot = S(0);  ///< lag angle (positive lagging) and rate
  Vector3T<S> velocity_m_s = Vector3T<S>::Zero();  ///< V = (u, v, w)
  Vector3T<S> rates_rad_s = Vector3T<S>::Zero();   ///< omega = (p, q, r)
  Vector3T<S> gravity_m_s2 = Vector3T<S>::Zero();  ///< g in body axes
  ControlsT<S> controls;                            ///< swashplate pitch (theta_tr unused here)
  S lambda0 = S(0), lambda1c = S(0), lambda1s = S(0);  ///< Pitt-Peters inflow
};
using BladeInputs = BladeInputsT<double>;

/// Aerodynamic resultants of one blade (body axes), for hub loads, inflow forcing and reports.
template <class S = double>
struct BladeAerodynamicsT {
  Vector3T<S> force_N = Vector3T<S>::Zero();  ///< integral of f
  Vector3T<S> moment_about_cg_Nm = Vector3T<S>::Zero();
  S thrust_N = S(0);              ///< force along the shaft (up)
  S thrust_sin_moment_Nm = S(0);  ///< sum of dT (r/R) sin(psi_k) * R, for the lambda1s forcing
  S thrust_cos_moment_Nm = S(0);  ///< sum of dT (r/R) cos(psi_k) * R, for the lambda1c forcing
  S shaft_torque_Nm = S(0);       ///< aerodynamic moment about the shaft opposing rotation (>0)
};
using BladeAerodynamics = BladeAerodynamicsT<double>;

/// Adds blade `in.index`'s inertial, gravitational, aerodynamic and spring/damper terms to the
/// system mass matrix `mass` and right-hand side `rhs` (rows as described above), and returns its
/// aerodynamic resultants.
BladeAerodynamics AddBladeTerms(const ModelParameters& m, const BladeInputs& in, SystemMatrix& mass,
                                SystemVector& rhs);
/// The same for any scalar type, with the design's root springs and dampers `d` (the double
/// overload reads m.design).
template <class S>
BladeAerodynamicsT<S> AddBladeTermsT(const ModelParameters& m, const DesignParametersT<S>& d,
                                     const BladeInputsT<S>& in, SystemMatrixT<S>& mass,
                                     SystemVectorT<S>& rhs);

/// Blade pitch at the root (the hinge), rad, for blade azimuth psi: the angle the blade springs
/// rotate with in the Ormiston-Hodges model.
double RootPitch(const ModelParameters& m, const Controls& c, double azimuth_rad);
template <class S>
S RootPitchT(const ModelParameters& m, const ControlsT<S>& c, double azimuth_rad);

}  // namespace rotorhq
