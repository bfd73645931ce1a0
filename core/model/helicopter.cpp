// The 14 x 14 mass matrix of TangentJet (jets of wide jets) takes 141 kB: above Eigen's default
// 128 kB limit for fixed-size objects on the stack, below every thread's stack (8 MB). Only this
// limit's static assertion reads the macro, so defining it here changes no layout.
#define EIGEN_STACK_ALLOCATION_LIMIT 262144
#include "core/model/helicopter.hpp"

#include <array>
#include <cmath>
#include <numbers>

#include "core/model/inflow.hpp"
#include "core/model/rotor.hpp"
#include "core/model/tail_rotor.hpp"

namespace rotorhq {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

double Alternating(int k) { return (k % 2 == 0) ? 1.0 : -1.0; }

// One motion's multiblade coordinates (0, 1c, 1s, 2: states `q`, their rates at q + 4 in the state
// table) from the blade sums of its accelerations `sum`: the displacements' rates are the rate
// states, and the rates' derivatives the multiblade transformation of the sums with the
// rotating-frame terms of the cyclic pair.
template <class S>
void MultibladeDerivatives(const StateVectorT<S>& x, const std::array<int, 4>& q,
                           const std::array<S, 4>& sum, double om, double om2,
                           StateVectorT<S>& xdot) {
  static_assert(kBeta0Dot == kBeta0 + 4 && kBeta2Dot == kBeta2 + 4 && kZeta0Dot == kZeta0 + 4 &&
                    kZeta2Dot == kZeta2 + 4,
                "each multiblade rate follows its displacements by four in the state table");
  const int d0 = q[0] + 4, dc = q[1] + 4, ds = q[2] + 4, d2 = q[3] + 4;
  xdot[q[0]] = x[d0];
  xdot[q[1]] = x[dc];
  xdot[q[2]] = x[ds];
  xdot[q[3]] = x[d2];
  xdot[d0] = sum[0] / 4.0;
  xdot[dc] = sum[1] / 2.0 - (2.0 * om) * x[ds] + om2 * x[q[1]];
  xdot[ds] = sum[2] / 2.0 + (2.0 * om) * x[dc] + om2 * x[q[2]];
  xdot[d2] = sum[3] / 4.0;
}

// z = M^-1 rhs. For jets the factorization is done once on the values and the derivatives follow
// from d(M z) = d rhs: M dz = d rhs - dM z, one solve with a right-hand side per direction.
template <class S>
SystemVectorT<S> SolveMass(const SystemMatrixT<S>& mass, const SystemVectorT<S>& rhs) {
  if constexpr (std::is_same_v<S, double>) {
    // Symmetric positive definite (kinetic energy): LDLT is exact and cheap at 14x14.
    return mass.ldlt().solve(rhs);
  } else if constexpr (kIsNestedJet<S>) {
    // Jets of jets: the same identity one level up, each part solved as the inner jet type.
    using Inner = typename S::Real;
    constexpr int n = kNumAccelerations;
    SystemMatrixT<Inner> mv;
    SystemVectorT<Inner> rv;
    for (int i = 0; i < n; ++i) {
      rv[i] = rhs[i].value();
      for (int j = 0; j < n; ++j) mv(i, j) = mass(i, j).value();
    }
    const SystemVectorT<Inner> z = SolveMass<Inner>(mv, rv);
    SystemVectorT<S> out;
    for (int i = 0; i < n; ++i) out[i].value() = z[i];
    for (Eigen::Index k = 0; k < S::DerType::RowsAtCompileTime; ++k) {
      SystemVectorT<Inner> dr;
      for (int i = 0; i < n; ++i) {
        dr[i] = rhs[i].derivatives()(k);
        for (int j = 0; j < n; ++j) dr[i] -= mass(i, j).derivatives()(k) * z[j];
      }
      const SystemVectorT<Inner> dz = SolveMass<Inner>(mv, dr);
      for (int i = 0; i < n; ++i) out[i].derivatives()(k) = dz[i];
    }
    return out;
  } else {
    constexpr int n = kNumAccelerations;
    constexpr int nd = S::DerType::RowsAtCompileTime;  // fixed-size jets: no allocation here
    Eigen::Matrix<double, n, n> mv;
    Eigen::Matrix<double, n, 1> rv;
    for (int i = 0; i < n; ++i) {
      rv[i] = rhs[i].value();
      for (int j = 0; j < n; ++j) mv(i, j) = mass(i, j).value();
    }
    const Eigen::LDLT<Eigen::Matrix<double, n, n>> ldlt(mv);
    const Eigen::Matrix<double, n, 1> z = ldlt.solve(rv);
    Eigen::Matrix<double, n, nd> dr;
    for (int i = 0; i < n; ++i) {
      dr.row(i) = rhs[i].derivatives().transpose();
      for (int j = 0; j < n; ++j) dr.row(i) -= z[j] * mass(i, j).derivatives().transpose();
    }
    const Eigen::Matrix<double, n, nd> dz = ldlt.solve(dr);
    SystemVectorT<S> out;
    for (int i = 0; i < n; ++i) {
      out[i].value() = z[i];
      out[i].derivatives() = dz.row(i).transpose();
    }
    return out;
  }
}

template <class S>
BladeCoordinatesT<S> BladeFromMultibladeT(const StateVectorT<S>& x, int k, double azimuth_rad,
                                          double om) {
  const double psi_k = azimuth_rad + kTwoPi * k / 4.0;
  const double c = std::cos(psi_k), s = std::sin(psi_k), alt = Alternating(k);
  BladeCoordinatesT<S> b;
  b.beta = x[kBeta0] + x[kBeta1c] * c + x[kBeta1s] * s + x[kBeta2] * alt;
  b.beta_dot = x[kBeta0Dot] + (x[kBeta1cDot] + om * x[kBeta1s]) * c +
               (x[kBeta1sDot] - om * x[kBeta1c]) * s + x[kBeta2Dot] * alt;
  b.zeta = x[kZeta0] + x[kZeta1c] * c + x[kZeta1s] * s + x[kZeta2] * alt;
  b.zeta_dot = x[kZeta0Dot] + (x[kZeta1cDot] + om * x[kZeta1s]) * c +
               (x[kZeta1sDot] - om * x[kZeta1c]) * s + x[kZeta2Dot] * alt;
  return b;
}

}  // namespace

BladeCoordinates BladeFromMultiblade(const StateVector& x, int k, double azimuth_rad, double om) {
  return BladeFromMultibladeT<double>(x, k, azimuth_rad, om);
}

template <class S>
StateVectorT<S> AirframeDerivativesT(const ModelParameters& m, const DesignParametersT<S>& d,
                                     const StateVectorT<S>& x, const ControlsT<S>& controls,
                                     double azimuth_rad, AirframeDiagnostics* diagnostics) {
  using std::cos;
  using std::sin;
  using V3 = Vector3T<S>;
  const double om = m.omega_rad_s;
  const V3 V(x[kU], x[kV], x[kW]);
  const V3 w(x[kP], x[kQ], x[kR]);
  const S phi = x[kPhi], theta = x[kTheta];
  const S cphi = cos(phi), sphi = sin(phi), cth = cos(theta), sth = sin(theta);
  const S g_x = -sth, g_y = sphi * cth, g_z = cphi * cth;
  const V3 g = V3(g_x, g_y, g_z) * S(m.gravity);

  SystemMatrixT<S> mass = SystemMatrixT<S>::Zero();
  SystemVectorT<S> rhs = SystemVectorT<S>::Zero();

  // Rigid fuselage (Newton-Euler about its c.g., body axes).
  const Matrix3T<S> J = m.fuselage_inertia_kg_m2.cast<S>();
  mass.template block<3, 3>(0, 0) += Matrix3T<S>::Identity() * S(m.fuselage_mass_kg);
  mass.template block<3, 3>(3, 3) += J;
  const V3 w_x_V = w.cross(V);
  rhs.template segment<3>(0) += (g - w_x_V) * S(m.fuselage_mass_kg);
  const V3 Jw = J * w;
  rhs.template segment<3>(3) += -w.cross(Jw);

  // Tail rotor.
  TailRotorInputsT<S> tri;
  tri.collective_rad = controls.theta_tr;
  tri.velocity_m_s = V;
  tri.rates_rad_s = w;
  const TailRotorOutputT<S> tr = EvaluateTailRotorT<S>(m, tri);
  rhs.template segment<3>(0) += tr.force_N;
  rhs.template segment<3>(3) += tr.moment_about_cg_Nm;

  // Blades, each at its own azimuth.
  BladeInputsT<S> bi;
  bi.velocity_m_s = V;
  bi.rates_rad_s = w;
  bi.gravity_m_s2 = g;
  bi.controls = controls;
  bi.lambda0 = x[kLambda0];
  bi.lambda1c = x[kLambda1c];
  bi.lambda1s = x[kLambda1s];
  S thrust = S(0.0), thrust_sin = S(0.0), thrust_cos = S(0.0), torque = S(0.0);
  V3 rotor_force = V3::Zero();
  std::array<double, 4> cos_k{}, sin_k{};
  for (int k = 0; k < 4; ++k) {
    const BladeCoordinatesT<S> b = BladeFromMultibladeT<S>(x, k, azimuth_rad, om);
    bi.index = k;
    bi.azimuth_rad = azimuth_rad + kTwoPi * k / 4.0;
    cos_k[static_cast<std::size_t>(k)] = std::cos(bi.azimuth_rad);
    sin_k[static_cast<std::size_t>(k)] = std::sin(bi.azimuth_rad);
    bi.beta = b.beta;
    bi.beta_dot = b.beta_dot;
    bi.zeta = b.zeta;
    bi.zeta_dot = b.zeta_dot;
    const BladeAerodynamicsT<S> a = AddBladeTermsT<S>(m, d, bi, mass, rhs);
    thrust += a.thrust_N;
    thrust_sin += a.thrust_sin_moment_Nm;
    thrust_cos += a.thrust_cos_moment_Nm;
    torque += a.shaft_torque_Nm;
    rotor_force += a.force_N;
  }

  const SystemVectorT<S> z = SolveMass<S>(mass, rhs);

  StateVectorT<S> xdot = StateVectorT<S>::Zero();
  xdot[kU] = z[0];
  xdot[kV] = z[1];
  xdot[kW] = z[2];
  xdot[kP] = z[3];
  xdot[kQ] = z[4];
  xdot[kR] = z[5];
  // Euler-angle kinematics (3-2-1), exact.
  const S tth = sth / cth;
  const S qs_rc = x[kQ] * sphi + x[kR] * cphi;
  xdot[kPhi] = x[kP] + qs_rc * tth;
  xdot[kTheta] = x[kQ] * cphi - x[kR] * sphi;
  xdot[kPsi] = qs_rc / cth;

  // Blade accelerations back to multiblade coordinates.
  std::array<S, 4> beta_sum, zeta_sum;
  beta_sum.fill(S(0.0));
  zeta_sum.fill(S(0.0));
  for (int k = 0; k < 4; ++k) {
    const auto kk = static_cast<std::size_t>(k);
    const double alt = Alternating(k);
    const S bdd = z[6 + k], zdd = z[10 + k];
    beta_sum[0] += bdd;
    beta_sum[1] += bdd * cos_k[kk];
    beta_sum[2] += bdd * sin_k[kk];
    beta_sum[3] += bdd * alt;
    zeta_sum[0] += zdd;
    zeta_sum[1] += zdd * cos_k[kk];
    zeta_sum[2] += zdd * sin_k[kk];
    zeta_sum[3] += zdd * alt;
  }
  const double om2 = om * om;
  MultibladeDerivatives<S>(x, {kBeta0, kBeta1c, kBeta1s, kBeta2}, beta_sum, om, om2, xdot);
  MultibladeDerivatives<S>(x, {kZeta0, kZeta1c, kZeta1s, kZeta2}, zeta_sum, om, om2, xdot);

  // Pitt-Peters inflow, driven by the aerodynamic thrust and its first harmonics.
  const V3 hub_arm = m.hub_position_m.cast<S>();
  const V3 hub_motion = V + w.cross(hub_arm);
  const V3 hub_velocity = m.hub_to_body.transpose().cast<S>() * hub_motion;
  InflowInputsT<S> ii;
  ii.lambda0 = x[kLambda0];
  ii.lambda1c = x[kLambda1c];
  ii.lambda1s = x[kLambda1s];
  const double scale = m.force_coefficient_scale_N;
  ii.thrust_coefficient = thrust / scale;
  ii.sin_moment_coefficient = thrust_sin / (scale * m.radius_m);
  ii.cos_moment_coefficient = thrust_cos / (scale * m.radius_m);
  ii.climb_inflow = hub_velocity.z() / m.tip_speed_m_s;
  ii.advance_ratio = Hypot<S>(hub_velocity.x(), hub_velocity.y()) / m.tip_speed_m_s;
  ii.omega_rad_s = om;
  const InflowDerivativesT<S> id = PittPetersDerivativesT<S>(ii);
  xdot[kLambda0] = id.lambda0_dot;
  xdot[kLambda1c] = id.lambda1c_dot;
  xdot[kLambda1s] = id.lambda1s_dot;

  if constexpr (std::is_same_v<S, double>) {
    if (diagnostics != nullptr) {
      diagnostics->rotor_thrust_N = thrust;
      diagnostics->rotor_torque_Nm = torque;
      diagnostics->rotor_power_W = torque * om;
      diagnostics->thrust_coefficient = ii.thrust_coefficient;
      diagnostics->tail_rotor_thrust_N = tr.thrust_N;
      diagnostics->rotor_aero_force_N = rotor_force;
    }
  } else {
    (void)diagnostics;
  }
  return xdot;
}

template <class S>
StateVectorT<S> ClosedLoopDerivativesT(const ModelParameters& m, const DesignParametersT<S>& d,
                                       const TrimReferenceT<S>& ref, const StateVectorT<S>& x,
                                       const PilotInputsT<S>& pilot, double azimuth_rad,
                                       AirframeDiagnostics* diagnostics) {
  const FcsOutputT<S> fcs = EvaluateFcsT<S>(m, d, ref, x, pilot);
  StateVectorT<S> xdot = AirframeDerivativesT<S>(m, d, x, fcs.controls, azimuth_rad, diagnostics);
  for (int i = 0; i < kNumFcsStates; ++i)
    xdot[kNumAirframeStates + i] = fcs.state_dot[static_cast<std::size_t>(i)];
  return xdot;
}

StateVector AirframeDerivatives(const ModelParameters& m, const StateVector& x,
                                const Controls& controls, double azimuth_rad,
                                AirframeDiagnostics* diagnostics) {
  return AirframeDerivativesT<double>(m, m.design, x, controls, azimuth_rad, diagnostics);
}

StateVector ClosedLoopDerivatives(const ModelParameters& m, const TrimReference& ref,
                                  const StateVector& x, const PilotInputs& pilot,
                                  double azimuth_rad, AirframeDiagnostics* diagnostics) {
  return ClosedLoopDerivativesT<double>(m, m.design, ref, x, pilot, azimuth_rad, diagnostics);
}

#define ROTORHQ_INSTANTIATE_HELICOPTER(S)                                                    \
  template StateVectorT<S> AirframeDerivativesT<S>(                                          \
      const ModelParameters&, const DesignParametersT<S>&, const StateVectorT<S>&,           \
      const ControlsT<S>&, double, AirframeDiagnostics*);                                    \
  template StateVectorT<S> ClosedLoopDerivativesT<S>(                                        \
      const ModelParameters&, const DesignParametersT<S>&, const TrimReferenceT<S>&,         \
      const StateVectorT<S>&, const PilotInputsT<S>&, double, AirframeDiagnostics*);
ROTORHQ_INSTANTIATE_HELICOPTER(double)
ROTORHQ_INSTANTIATE_HELICOPTER(DesignJet)
ROTORHQ_INSTANTIATE_HELICOPTER(WideJet)
ROTORHQ_INSTANTIATE_HELICOPTER(HalfJet)
ROTORHQ_INSTANTIATE_HELICOPTER(TangentJet)
#undef ROTORHQ_INSTANTIATE_HELICOPTER

}  // namespace rotorhq
