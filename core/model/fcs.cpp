#include "core/model/fcs.hpp"

namespace rotorhq {

template <class S>
FcsOutputT<S> EvaluateFcsT(const ModelParameters& m, const DesignParametersT<S>& d,
                           const TrimReferenceT<S>& ref, const StateVectorT<S>& x,
                           const PilotInputsT<S>& pilot) {
  const auto& p = m.aircraft.fcs;
  FcsOutputT<S> out;

  const S a1 = d.a1, a2 = d.a2;
  const S phi_m = x[kPhiCmd], p_m = x[kPCmd];
  const S p_m_dot = a1 * a2 * (p.roll_sensitivity * pilot.lateral - phi_m) - (a1 + a2) * p_m;
  const S a3 = d.a3, a4 = d.a4;
  const S theta_m = x[kThetaCmd], q_m = x[kQCmd];
  const S q_m_dot =
      a3 * a4 * (p.pitch_sensitivity * pilot.longitudinal - theta_m) - (a3 + a4) * q_m;
  const S ar = d.a_r;
  const S psi_m = x[kPsiCmd], r_m = x[kRCmd];
  const S r_m_dot = ar * (p.yaw_sensitivity * pilot.pedal - r_m);

  out.state_dot = {p_m, p_m_dot, q_m, q_m_dot, r_m, r_m_dot};

  const S dphi = x[kPhi] - ref.phi_rad;
  const S dtheta = x[kTheta] - ref.theta_rad;
  const S dpsi = x[kPsi] - ref.psi_rad;
  // Velocity compensation: the cyclic pair that cancels the baseline's velocity moments (2x2
  // solve).
  const S du = x[kU] - ref.u_m_s, dv = x[kV] - ref.v_m_s;
  const double f = p.velocity_compensation_fraction;
  const S roll_moment = f * (p.roll_u_per_m_s * du + p.roll_v_per_m_s * dv);
  const S pitch_moment = f * (p.pitch_u_per_m_s * du + p.pitch_v_per_m_s * dv);
  const double det = p.roll_control_per_s2 * p.pitch_control_per_s2 -
                     p.roll_theta1s_per_s2 * p.pitch_theta1c_per_s2;
  const S comp_1c =
      -(p.pitch_control_per_s2 * roll_moment - p.roll_theta1s_per_s2 * pitch_moment) / det;
  const S comp_1s =
      -(p.roll_control_per_s2 * pitch_moment - p.pitch_theta1c_per_s2 * roll_moment) / det;
  out.controls.theta1c = ref.controls.theta1c +
                         (p_m_dot - p.roll_damping_per_s * p_m) / p.roll_control_per_s2 +
                         d.k_phi * (phi_m - dphi) + d.k_p * (p_m - x[kP]) + comp_1c;
  out.controls.theta1s = ref.controls.theta1s +
                         (q_m_dot - p.pitch_damping_per_s * q_m) / p.pitch_control_per_s2 +
                         d.k_theta * (theta_m - dtheta) + d.k_q * (q_m - x[kQ]) + comp_1s;
  out.controls.theta_tr = ref.controls.theta_tr +
                          (r_m_dot - p.yaw_damping_per_s * r_m) / p.yaw_control_per_s2 +
                          d.k_psi * (psi_m - dpsi) + d.k_r * (r_m - x[kR]);
  out.controls.theta0 = ref.controls.theta0 + p.collective_sensitivity * pilot.collective;
  return out;
}

FcsOutput EvaluateFcs(const ModelParameters& m, const TrimReference& ref, const StateVector& x,
                      const PilotInputs& pilot) {
  return EvaluateFcsT<double>(m, m.design, ref, x, pilot);
}

#define ROTORHQ_INSTANTIATE_FCS(S)                                                             \
  template FcsOutputT<S> EvaluateFcsT(const ModelParameters&, const DesignParametersT<S>&,     \
                                      const TrimReferenceT<S>&, const StateVectorT<S>&,          \
                                      const PilotInputsT<S>&);
ROTORHQ_INSTANTIATE_FCS(double)
ROTORHQ_INSTANTIATE_FCS(DesignJet)
ROTORHQ_INSTANTIATE_FCS(HalfJet)
ROTORHQ_INSTANTIATE_FCS(WideJet)
ROTORHQ_INSTANTIATE_FCS(TangentJet)
#undef ROTORHQ_INSTANTIATE_FCS

}  // namespace rotorhq
