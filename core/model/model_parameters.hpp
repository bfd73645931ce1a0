#pragma once
/// \file
/// Derived constants of the model for one (aircraft, design) pair: built once, then read by every
/// right-hand-side evaluation. A plain value object, not a cache.

#include <Eigen/Dense>
#include <array>

#include "core/model/aircraft.hpp"

namespace rotorhq {

/// The design-variable values the model reads (SI units), as the design layer hands them over
/// (core/design/design_model.hpp maps a Design onto them; linked variables appear under both
/// names).
template <class S = double>
struct DesignParametersT {
  S k_p = S(0);         ///< roll rate feedback gain, rad/(rad/s)
  S k_phi = S(0);       ///< roll attitude feedback gain, rad/rad
  S k_q = S(0);         ///< pitch rate feedback gain, rad/(rad/s)
  S k_theta = S(0);     ///< pitch attitude feedback gain, rad/rad
  S k_r = S(0);         ///< yaw rate feedback gain, rad/(rad/s)
  S k_psi = S(0);       ///< heading feedback gain, rad/rad
  S a1 = S(0), a2 = S(0);  ///< roll command-model poles, rad/s
  S a3 = S(0), a4 = S(0);  ///< pitch command-model poles, rad/s
  S a_r = S(0);         ///< yaw-rate command-model pole, rad/s
  S k_beta = S(0);      ///< flap root spring, N·m/rad
  S k_zeta = S(0);      ///< lag root spring, N·m/rad
  S coupling_r = S(0);  ///< Ormiston-Hodges flap-lag structural coupling R, -
};
using DesignParameters = DesignParametersT<double>;
/// Every parameter of d mapped by f (one scalar type to another), in the fields' order.
template <class S, class T, class F>
DesignParametersT<S> MapDesignParameters(const DesignParametersT<T>& d, F f) {
  return {f(d.k_p), f(d.k_phi), f(d.k_q),  f(d.k_theta), f(d.k_r),    f(d.k_psi),     f(d.a1),
          f(d.a2),  f(d.a3),    f(d.a4),   f(d.a_r),     f(d.k_beta), f(d.k_zeta), f(d.coupling_r)};
}
/// The design parameters as another scalar type, with no derivatives (constants).
template <class S>
DesignParametersT<S> CastDesign(const DesignParameters& d) {
  return MapDesignParameters<S>(d, [](double v) { return S(v); });
}

struct ModelParameters {
  Aircraft aircraft;
  DesignParameters design;

  // Main rotor.
  int num_blades = 4;
  double radius_m = 0;
  double omega_rad_s = 0;
  double hinge_offset_m = 0;  ///< e R
  double blade_length_m = 0;  ///< (1 - e) R, hinge to tip
  double chord_m = 0;
  double blade_mass_kg = 0;            ///< M_b
  double blade_first_moment_kg_m = 0;  ///< S_b about the hinge
  double blade_inertia_kg_m2 = 0;      ///< I_b about the hinge
  double flap_damping_Nms = 0;         ///< structural viscous damping about the flap hinge
  double lag_damping_Nms = 0;
  double lift_slope = 0;
  double cd0 = 0;
  double twist_rad = 0;
  double precone_rad = 0;
  int gauss_points = 0;
  std::array<double, 12> gauss_rho_m{};     ///< span stations measured from the hinge
  std::array<double, 12> gauss_weight_m{};  ///< quadrature weights (m)
  double disc_area_m2 = 0;
  double tip_speed_m_s = 0;
  double force_coefficient_scale_N = 0;  ///< rho A (Omega R)^2: thrust coefficient denominator
  Eigen::Matrix3d hub_to_body =
      Eigen::Matrix3d::Identity();  ///< columns: hub x (aft), y (right), z (up)
  Eigen::Vector3d hub_position_m =
      Eigen::Vector3d::Zero();  ///< hub relative to the c.g., body axes

  // Fuselage (aircraft minus blades).
  double fuselage_mass_kg = 0;
  Eigen::Matrix3d fuselage_inertia_kg_m2 = Eigen::Matrix3d::Identity();

  // Tail rotor.
  Eigen::Vector3d tail_rotor_position_m = Eigen::Vector3d::Zero();
  double tail_rotor_area_m2 = 0;
  double tail_rotor_tip_speed_m_s = 0;

  double air_density = 0;
  double gravity = 0;
};

/// Builds the derived constants. Validates the aircraft (throws std::invalid_argument with one
/// sentence on bad values); the design's values are the caller's to validate (the overload taking a
/// Design in core/design/design_model.hpp does).
ModelParameters BuildModelParameters(const Aircraft& aircraft, const DesignParameters& design);

/// Nominal (uncoupled, zero-pitch) rotating flap and lag frequencies of the blade, rad/s:
/// nu^2 Omega^2 = (k + Omega^2 (I_b [flap only] + e R S_b)) / I_b. Used to scale structural
/// damping.
double NominalFlapFrequency(const ModelParameters& m);
double NominalLagFrequency(const ModelParameters& m);

/// The structural flap and lag dampers, N·m·s/rad: 2 zeta I_b nu Omega with the nominal rotating
/// frequencies above, which depend on the root springs (so the dampers are functions of the design
/// variables k_beta and k_zeta, differentiated through S).
template <class S>
S FlapDamping(const ModelParameters& m, const S& k_beta) {
  using std::sqrt;
  const double om2 = m.omega_rad_s * m.omega_rad_s;
  const S nu = sqrt((k_beta + om2 * (m.blade_inertia_kg_m2 +
                                     m.hinge_offset_m * m.blade_first_moment_kg_m)) /
                    m.blade_inertia_kg_m2);
  return S(2.0 * m.aircraft.rotor.flap_structural_damping_ratio * m.blade_inertia_kg_m2 * nu);
}
template <class S>
S LagDamping(const ModelParameters& m, const S& k_zeta) {
  using std::sqrt;
  const double om2 = m.omega_rad_s * m.omega_rad_s;
  const S nu = sqrt((k_zeta + om2 * m.hinge_offset_m * m.blade_first_moment_kg_m) /
                    m.blade_inertia_kg_m2);
  return S(2.0 * m.aircraft.rotor.lag_structural_damping_ratio * m.blade_inertia_kg_m2 * nu);
}

}  // namespace rotorhq
