#include "core/model/rotor.hpp"

#include <cmath>

#include "core/model/flap_lag_spring.hpp"

namespace rotorhq {
namespace {

template <class S>
Matrix3T<S> Skew(const Vector3T<S>& a) {
  Matrix3T<S> s;
  s << S(0.0), S(-a.z()), a.y(), a.z(), S(0.0), S(-a.x()), S(-a.y()), a.x(), S(0.0);
  return s;
}

}  // namespace

template <class S>
S RootPitchT(const ModelParameters& m, const ControlsT<S>& c, double azimuth_rad) {
  const double e = m.aircraft.rotor.hinge_offset_ratio;
  return S(c.theta0 + m.twist_rad * (e - 0.75) + c.theta1c * std::cos(azimuth_rad) +
           c.theta1s * std::sin(azimuth_rad));
}

double RootPitch(const ModelParameters& m, const Controls& c, double azimuth_rad) {
  return RootPitchT<double>(m, c, azimuth_rad);
}

// Written once for every scalar type S: every intermediate is a named S (an AutoDiffScalar
// expression must not outlive its operands), and the model's double constants enter as
// constants of S.
template <class S>
BladeAerodynamicsT<S> AddBladeTermsT(const ModelParameters& m, const DesignParametersT<S>& d,
                                     const BladeInputsT<S>& in, SystemMatrixT<S>& mass,
                                     SystemVectorT<S>& rhs) {
  using std::atan2;
  using std::cos;
  using std::sin;
  using std::sqrt;
  using V3 = Vector3T<S>;
  using M3 = Matrix3T<S>;
  const double om = m.omega_rad_s;
  const double cpsi = std::cos(in.azimuth_rad), spsi = std::sin(in.azimuth_rad);
  const S cb = cos(in.beta), sb = sin(in.beta);
  const S cz = cos(in.zeta), sz = sin(in.zeta);
  const Eigen::Matrix3d& T = m.hub_to_body;

  // Rotating-frame directions, in body axes (constants: the shaft turns at constant Omega).
  const Eigen::Vector3d x_rd = T * Eigen::Vector3d(cpsi, spsi, 0.0);
  const Eigen::Vector3d y_rd = T * Eigen::Vector3d(-spsi, cpsi, 0.0);
  const V3 x_r = x_rd.cast<S>();
  const V3 y_r = y_rd.cast<S>();
  const V3 z_h = T.col(2).cast<S>();
  // Blade axis and its partial derivatives (lag rotation, then flap, from the rotating frame).
  const S cbcz = cb * cz, cbsz = cb * sz, sbcz = sb * cz, sbsz = sb * sz;
  const V3 e_b = x_r * cbcz - y_r * cbsz + z_h * sb;
  const V3 e_beta = -x_r * sbcz + y_r * sbsz + z_h * cb;  // also the section normal
  const V3 e_zeta = -x_r * cbsz - y_r * cbcz;
  const V3 e_lead = x_r * sz + y_r * cz;     // section chordwise, to the LE
  const V3 e_bz = x_r * sbsz + y_r * sbcz;   // d2 e_b / d beta d zeta
  const V3 e_zz = -x_r * cbcz + y_r * cbsz;  // d2 e_b / d zeta^2
  // d2 e_b / d beta^2 = -e_b.

  const V3& V = in.velocity_m_s;
  const V3& w = in.rates_rad_s;
  const S bd = in.beta_dot, zd = in.zeta_dot;

  // Hinge point and its motion relative to the body.
  const double eR = m.hinge_offset_m;
  const Eigen::Vector3d d0d = m.hub_position_m + eR * x_rd;
  const V3 d0 = d0d.cast<S>();
  const V3 d0_dot = (eR * om * y_rd).cast<S>();
  const V3 d0_ddot = (-eR * om * om * x_rd).cast<S>();
  // Blade axis motion relative to the body.
  const V3 hinge_rate_part = e_beta * bd + e_zeta * zd;
  // (Operations in the order the double model always used, so that its values do not change.)
  const V3 e_b_dot = z_h.cross(e_b) * S(om) + hinge_rate_part;
  const S bd2 = bd * bd, bzd = bd * zd, zd2 = zd * zd;
  const V3 e_b_ddot_rest = z_h.cross(e_b_dot) * S(om) + z_h.cross(hinge_rate_part) * S(om) -
                           e_b * bd2 + (e_bz * S(2.0)) * bzd + e_zz * zd2;

  // Absolute acceleration of the point at span rho = J0 z + rho J1 z + a_r0 + rho a_r1.
  const V3 w_x_d0 = w.cross(d0);
  const V3 a_r0 = w.cross(V) + w.cross(w_x_d0) + S(2.0) * w.cross(d0_dot) + d0_ddot;
  const V3 w_x_eb = w.cross(e_b);
  const V3 a_r1 = w.cross(w_x_eb) + S(2.0) * w.cross(e_b_dot) + e_b_ddot_rest;
  // Velocity of the point at rho = v0 + rho v1.
  const V3 v0 = V + w_x_d0 + d0_dot;
  const V3 v1 = w_x_eb + e_b_dot;

  // Quasi-steady blade-element aerodynamics along the span.
  BladeAerodynamicsT<S> aero;
  V3 force = V3::Zero();
  V3 first_moment = V3::Zero();
  const double R = m.radius_m;
  const double half_rho_c = 0.5 * m.air_density * m.chord_m;
  const S inflow_cyclic = in.lambda1s * spsi + in.lambda1c * cpsi;
  const S theta_base = in.controls.theta0 + in.controls.theta1c * cpsi + in.controls.theta1s * spsi;
  const double tip_speed = m.tip_speed_m_s;
  S thrust = S(0.0), thrust_sin = S(0.0), thrust_cos = S(0.0);
  for (int j = 0; j < m.gauss_points; ++j) {
    const double rho = m.gauss_rho_m[static_cast<std::size_t>(j)];
    const double wq = m.gauss_weight_m[static_cast<std::size_t>(j)];
    const S r_over_R = (eR + rho * cb * cz) / R;
    const S lambda = in.lambda0 + r_over_R * inflow_cyclic;
    // Velocity of the blade section relative to the air (induced flow is down the shaft).
    const S inflow_speed = lambda * tip_speed;
    const V3 rel = v0 + v1 * S(rho) + z_h * inflow_speed;
    const S ut = rel.dot(e_lead);
    const S up = rel.dot(e_beta);
    const S speed = sqrt(ut * ut + up * up);
    const S theta = theta_base + m.twist_rad * (r_over_R - 0.75);
    const S alpha = theta - atan2(up, ut);
    // Lift perpendicular to the relative wind, drag along it.
    const S k = half_rho_c * speed;
    const S lift = k * m.lift_slope * alpha;
    const S drag = k * m.cd0;
    const S f_lead = lift * (-up) - drag * ut, f_normal = lift * ut - drag * up;
    const V3 f = e_lead * f_lead + e_beta * f_normal;
    force += f * S(wq);
    first_moment += f * S(wq * rho);
    const S dT = wq * f.dot(z_h);
    thrust += dT;
    thrust_sin += dT * r_over_R * spsi;
    thrust_cos += dT * r_over_R * cpsi;
  }

  // Root springs (Ormiston-Hodges) and structural dampers: generalized forces on beta, zeta.
  const Eigen::Matrix<S, 2, 2> K = FlapLagStiffnessT<S>(
      d.k_beta, d.k_zeta, d.coupling_r, RootPitchT<S>(m, in.controls, in.azimuth_rad));
  S flap_damping, lag_damping;
  if constexpr (std::is_same_v<S, double>) {
    flap_damping = m.flap_damping_Nms;  // the same value, computed once by BuildModelParameters
    lag_damping = m.lag_damping_Nms;
  } else {
    flap_damping = FlapDamping(m, d.k_beta);
    lag_damping = LagDamping(m, d.k_zeta);
  }
  const S db = in.beta - m.precone_rad;
  const S q_spring_beta = -(K(0, 0) * db + K(0, 1) * in.zeta) - flap_damping * bd;
  const S q_spring_zeta = -(K(1, 0) * db + K(1, 1) * in.zeta) - lag_damping * zd;

  const double Mb = m.blade_mass_kg, Sb = m.blade_first_moment_kg_m, Ib = m.blade_inertia_kg_m2;
  const V3& g = in.gravity_m_s2;
  const V3 F0 = (g - a_r0) * S(Mb) - a_r1 * S(Sb) + force;
  const V3 F1 = (g - a_r0) * S(Sb) - a_r1 * S(Ib) + first_moment;

  const int ib = 6 + in.index;
  const int iz = 10 + in.index;
  rhs.template segment<3>(0) += F0;
  rhs.template segment<3>(3) += d0.cross(F0) + e_b.cross(F1);
  rhs(ib) += e_beta.dot(F1) + q_spring_beta;
  rhs(iz) += e_zeta.dot(F1) + q_spring_zeta;

  // Mass matrix: integral of P^T P dm with P = J0 + rho J1, J0 = [I, -[d0x], 0, 0],
  // J1 = [0, -[e_b x], e_beta (col ib), e_zeta (col iz)].
  const M3 D0 = Skew<S>(d0);
  const M3 E = Skew<S>(e_b);
  mass.template block<3, 3>(0, 0) += M3::Identity() * S(Mb);
  const M3 v_w = D0 * S(-Mb) - E * S(Sb);
  mass.template block<3, 3>(0, 3) += v_w;
  mass.template block<3, 3>(3, 0) += v_w.transpose();
  const M3 mb_d0 = D0 * S(-Mb), ib_e = E * S(Ib), d0e = D0 * E + E * D0;
  mass.template block<3, 3>(3, 3) += mb_d0 * D0 - d0e * S(Sb) - ib_e * E;
  const V3 w_b = d0.cross(e_beta) * S(Sb) + e_b.cross(e_beta) * S(Ib);
  const V3 w_z = d0.cross(e_zeta) * S(Sb) + e_b.cross(e_zeta) * S(Ib);
  mass.template block<3, 1>(0, ib) += e_beta * S(Sb);
  mass.template block<1, 3>(ib, 0) += (e_beta * S(Sb)).transpose();
  mass.template block<3, 1>(0, iz) += e_zeta * S(Sb);
  mass.template block<1, 3>(iz, 0) += (e_zeta * S(Sb)).transpose();
  mass.template block<3, 1>(3, ib) += w_b;
  mass.template block<1, 3>(ib, 3) += w_b.transpose();
  mass.template block<3, 1>(3, iz) += w_z;
  mass.template block<1, 3>(iz, 3) += w_z.transpose();
  mass(ib, ib) += Ib;
  mass(iz, iz) += Ib * cb * cb;

  aero.force_N = force;
  aero.moment_about_cg_Nm = d0.cross(force) + e_b.cross(first_moment);
  aero.thrust_N = thrust;
  aero.thrust_sin_moment_Nm = thrust_sin * R;
  aero.thrust_cos_moment_Nm = thrust_cos * R;
  const V3 arm = d0 - m.hub_position_m.cast<S>();
  const V3 hub_arm_moment = arm.cross(force) + e_b.cross(first_moment);
  aero.shaft_torque_Nm = -hub_arm_moment.dot(z_h);
  return aero;
}

BladeAerodynamics AddBladeTerms(const ModelParameters& m, const BladeInputs& in, SystemMatrix& mass,
                                SystemVector& rhs) {
  return AddBladeTermsT<double>(m, m.design, in, mass, rhs);
}

#define ROTORHQ_INSTANTIATE_ROTOR(S)                                                          \
  template S RootPitchT<S>(const ModelParameters&, const ControlsT<S>&, double);              \
  template BladeAerodynamicsT<S> AddBladeTermsT<S>(const ModelParameters&,                    \
                                                   const DesignParametersT<S>&,               \
                                                   const BladeInputsT<S>&, SystemMatrixT<S>&, \
                                                   SystemVectorT<S>&);
ROTORHQ_INSTANTIATE_ROTOR(double)
ROTORHQ_INSTANTIATE_ROTOR(DesignJet)
ROTORHQ_INSTANTIATE_ROTOR(WideJet)
ROTORHQ_INSTANTIATE_ROTOR(HalfJet)
ROTORHQ_INSTANTIATE_ROTOR(TangentJet)
#undef ROTORHQ_INSTANTIATE_ROTOR

}  // namespace rotorhq
