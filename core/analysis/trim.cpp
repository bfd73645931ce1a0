#include "core/analysis/trim.hpp"

#include <fmt/format.h>

#include <array>
#include <cmath>
#include <stdexcept>

#include "core/analysis/azimuth_average.hpp"

namespace rotorhq {
namespace {

constexpr int kN = 17;
using Vec = Eigen::Matrix<double, kN, 1>;
using Mat = Eigen::Matrix<double, kN, kN>;

// Unknown k of the trim vector -> where it goes.
constexpr std::array<int, 10> kRotorUnknownStates = {
    kBeta0, kBeta1c, kBeta1s, kBeta2, kZeta0, kZeta1c, kZeta1s, kZeta2, kLambda0, kLambda1c};
constexpr std::array<int, kN> kResidualStates = {
    kU,         kV,         kW,         kP,        kQ,        kR,
    kBeta0Dot,  kBeta1cDot, kBeta1sDot, kBeta2Dot, kZeta0Dot, kZeta1cDot,
    kZeta1sDot, kZeta2Dot,  kLambda0,   kLambda1c, kLambda1s};

template <class S>
struct UnpackedT {
  StateVectorT<S> x;
  ControlsT<S> c;
};

template <class S>
UnpackedT<S> Unpack(const Eigen::Matrix<S, kN, 1>& y, double heading) {
  UnpackedT<S> u;
  u.x.setZero();
  u.c.theta0 = y[0];
  u.c.theta1c = y[1];
  u.c.theta1s = y[2];
  u.c.theta_tr = y[3];
  u.x[kPhi] = y[4];
  u.x[kTheta] = y[5];
  u.x[kPsi] = heading;
  for (std::size_t i = 0; i < kRotorUnknownStates.size(); ++i)
    u.x[kRotorUnknownStates[i]] = y[6 + static_cast<int>(i)];
  u.x[kLambda1s] = y[16];
  return u;
}

// The inverse of Unpack: the trim unknowns of a trim result.
Vec Pack(const TrimResult& trim) {
  Vec y;
  y[0] = trim.controls.theta0;
  y[1] = trim.controls.theta1c;
  y[2] = trim.controls.theta1s;
  y[3] = trim.controls.theta_tr;
  y[4] = trim.state[kPhi];
  y[5] = trim.state[kTheta];
  for (std::size_t i = 0; i < kRotorUnknownStates.size(); ++i)
    y[6 + static_cast<int>(i)] = trim.state[kRotorUnknownStates[i]];
  y[16] = trim.state[kLambda1s];
  return y;
}

Vec Scales(const ModelParameters& m) {
  Vec s;
  const double g = m.gravity, om2 = m.omega_rad_s * m.omega_rad_s;
  for (int i = 0; i < 3; ++i) s[i] = g;
  for (int i = 3; i < 6; ++i) s[i] = g / m.radius_m;
  for (int i = 6; i < 14; ++i) s[i] = om2;
  for (int i = 14; i < 17; ++i) s[i] = 0.01 * m.omega_rad_s;
  return s;
}

Vec Residual(const ModelParameters& m, const Vec& y, double heading, int samples,
             const Vec& scales) {
  const UnpackedT<double> u = Unpack<double>(y, heading);
  const StateVector f = AveragedAirframeDerivatives(m, u.x, u.c, samples);
  Vec r;
  for (int i = 0; i < kN; ++i) r[i] = f[kResidualStates[static_cast<std::size_t>(i)]] / scales[i];
  return r;
}

}  // namespace

void TrimOptions::Validate() const {
  if (max_iterations < 1) throw std::invalid_argument("trim max_iterations must be at least 1.");
  if (!(tolerance > 0.0 && tolerance < 1e-2))
    throw std::invalid_argument("trim tolerance must be in (0, 0.01).");
  if (azimuth_samples < 0 || azimuth_samples > 64)
    throw std::invalid_argument("trim azimuth_samples must be 0..64.");
}

TrimReference TrimResult::Reference() const {
  TrimReference ref;
  ref.controls = controls;
  ref.phi_rad = state[kPhi];
  ref.theta_rad = state[kTheta];
  ref.psi_rad = state[kPsi];
  ref.u_m_s = state[kU];
  ref.v_m_s = state[kV];
  return ref;
}

std::string_view ToString(TrimStatus status) {
  switch (status) {
    case TrimStatus::kConverged:
      return "converged";
    case TrimStatus::kMaxIterations:
      return "not converged (iteration limit)";
    case TrimStatus::kSingularJacobian:
      return "failed (singular Jacobian)";
    case TrimStatus::kNonFinite:
      return "failed (non-finite residual)";
    case TrimStatus::kLineSearchFailed:
      return "failed (no descent along the Newton step)";
  }
  return "?";
}

std::string TrimResult::Summary() const {
  return fmt::format("{} in {} iterations (normalized residual {:.2e})", ToString(status),
                     iterations, normalized_residual);
}

TrimResult Trim(const ModelParameters& m, const FlightCondition& condition,
                const TrimOptions& options) {
  // Hover is the only condition Validate accepts: the unknowns and equations below are hover's.
  condition.Validate();
  options.Validate();
  const int samples =
      options.azimuth_samples > 0 ? options.azimuth_samples : m.aircraft.azimuth_samples;
  const Vec scales = Scales(m);
  const double heading = options.heading_rad;

  // Cold start: momentum-theory inflow, collective from blade-element theory, blades at the
  // precone.
  const double weight = m.aircraft.fuselage.gross_mass_kg * m.gravity;
  const double cw = weight / m.force_coefficient_scale_N;
  const double lambda_h = std::sqrt(cw / 2.0);
  const double sigma = m.aircraft.rotor.solidity;
  Vec y = Vec::Zero();
  y[0] = 6.0 * cw / (sigma * m.lift_slope) + 1.5 * lambda_h;
  y[3] = 0.15;
  y[6] = m.precone_rad;
  y[14] = lambda_h;

  TrimResult result;
  Vec r = Residual(m, y, heading, samples, scales);
  double norm = r.lpNorm<Eigen::Infinity>();
  for (int it = 0; it <= options.max_iterations; ++it) {
    result.iterations = it;
    if (!r.allFinite()) {
      result.status = TrimStatus::kNonFinite;
      result.message =
          "trim failed: the model produced a non-finite residual; check the aircraft parameters.";
      break;
    }
    if (norm < options.tolerance) {
      result.status = TrimStatus::kConverged;
      break;
    }
    if (it == options.max_iterations) {
      result.status = TrimStatus::kMaxIterations;
      result.message = fmt::format(
          "trim did not converge in {} iterations (normalized residual {:.2e}); the design may be "
          "outside the "
          "model's trimmable range.",
          options.max_iterations, norm);
      break;
    }
    Mat jac;
    for (int j = 0; j < kN; ++j) {
      Vec yp = y;
      const double h = 1e-7;
      yp[j] += h;
      jac.col(j) = (Residual(m, yp, heading, samples, scales) - r) / h;
    }
    const Eigen::FullPivLU<Mat> lu(jac);
    if (!lu.isInvertible()) {
      result.status = TrimStatus::kSingularJacobian;
      result.message =
          "trim failed: the trim Jacobian is singular; the controls cannot balance the aircraft.";
      break;
    }
    const Vec step = lu.solve(-r);
    double alpha = 1.0;
    bool accepted = false;
    for (int ls = 0; ls < 12; ++ls) {
      const Vec y_try = y + alpha * step;
      const Vec r_try = Residual(m, y_try, heading, samples, scales);
      const double n_try = r_try.lpNorm<Eigen::Infinity>();
      if (r_try.allFinite() && n_try < (1.0 - 1e-4 * alpha) * norm) {
        y = y_try;
        r = r_try;
        norm = n_try;
        accepted = true;
        break;
      }
      alpha *= 0.5;
    }
    if (!accepted) {
      result.status = TrimStatus::kLineSearchFailed;
      result.message = fmt::format(
          "trim stalled at normalized residual {:.2e}: no descent along the Newton step.", norm);
      break;
    }
  }

  const UnpackedT<double> u = Unpack<double>(y, heading);
  result.state = u.x;
  result.controls = u.c;
  result.normalized_residual = norm;
  AirframeDiagnostics diag;
  AveragedAirframeDerivatives(m, u.x, u.c, samples, &diag);
  result.rotor_power_W = diag.rotor_power_W;
  result.rotor_thrust_N = diag.rotor_thrust_N;
  result.rotor_torque_Nm = diag.rotor_torque_Nm;
  result.thrust_coefficient = diag.thrust_coefficient;
  result.tail_rotor_thrust_N = diag.tail_rotor_thrust_N;
  return result;
}

namespace {

// A design-direction jet as a wide jet whose derivatives start at `offset`.
WideJet Widen(const DesignJet& a, int offset) {
  WideJet w(a.value(), Eigen::Matrix<double, kWideDirections, 1>::Zero());
  w.derivatives().segment<kDesignDirections>(offset) = a.derivatives();
  return w;
}

}  // namespace

TrimSensitivity TrimSensitivities(const ModelParameters& m, const DesignParametersT<DesignJet>& d,
                                  const TrimResult& trim, const TrimOptions& options) {
  static_assert(kN + kDesignDirections <= kWideDirections, "a wide jet holds y and the design");
  options.Validate();
  TrimSensitivity out;
  out.state.setZero();
  out.controls.setZero();
  if (!trim.converged()) {
    out.message = "the trim did not converge, so it has no sensitivities: " + trim.message;
    return out;
  }
  const int samples =
      options.azimuth_samples > 0 ? options.azimuth_samples : m.aircraft.azimuth_samples;
  // One evaluation of the averaged model with jets seeded on the 17 unknowns (directions 0..16)
  // and the design (directions 17..26) gives both Jacobians of the trim equations exactly.
  const Vec y = Pack(trim);
  Eigen::Matrix<WideJet, kN, 1> yj;
  for (int i = 0; i < kN; ++i) yj[i] = WideJet(y[i], kWideDirections, i);
  DesignParametersT<WideJet> dw;
  dw.k_p = Widen(d.k_p, kN);
  dw.k_phi = Widen(d.k_phi, kN);
  dw.k_q = Widen(d.k_q, kN);
  dw.k_theta = Widen(d.k_theta, kN);
  dw.k_r = Widen(d.k_r, kN);
  dw.k_psi = Widen(d.k_psi, kN);
  dw.a1 = Widen(d.a1, kN);
  dw.a2 = Widen(d.a2, kN);
  dw.a3 = Widen(d.a3, kN);
  dw.a4 = Widen(d.a4, kN);
  dw.a_r = Widen(d.a_r, kN);
  dw.k_beta = Widen(d.k_beta, kN);
  dw.k_zeta = Widen(d.k_zeta, kN);
  dw.coupling_r = Widen(d.coupling_r, kN);
  const UnpackedT<WideJet> u = Unpack<WideJet>(yj, trim.state[kPsi]);
  const StateVectorT<WideJet> f = AveragedAirframeDerivativesT<WideJet>(m, dw, u.x, u.c, samples);
  const Vec scales = Scales(m);
  Mat r_y;
  Eigen::Matrix<double, kN, kDesignDirections> r_x;
  for (int i = 0; i < kN; ++i) {
    const auto& fi = f[kResidualStates[static_cast<std::size_t>(i)]].derivatives();
    r_y.row(i) = fi.head<kN>().transpose() / scales[i];
    r_x.row(i) = fi.segment<kDesignDirections>(kN).transpose() / scales[i];
  }
  const Eigen::FullPivLU<Mat> lu(r_y);
  if (!lu.isInvertible()) {
    out.message = "the trim Jacobian is singular, so the trim has no sensitivities.";
    return out;
  }
  const Eigen::Matrix<double, kN, kDesignDirections> dy = -lu.solve(r_x);
  out.controls = dy.topRows<kNumControls>();
  out.state.row(kPhi) = dy.row(4);
  out.state.row(kTheta) = dy.row(5);
  for (std::size_t i = 0; i < kRotorUnknownStates.size(); ++i)
    out.state.row(kRotorUnknownStates[i]) = dy.row(6 + static_cast<int>(i));
  out.state.row(kLambda1s) = dy.row(16);
  out.ok = dy.allFinite();
  if (!out.ok) out.message = "the trim sensitivities are not finite.";
  return out;
}

TrimReferenceT<DesignJet> TrimSensitivity::Reference(const TrimResult& trim) const {
  const TrimReference ref = trim.Reference();
  auto jet = [](double v, const auto& row) { return DesignJet(v, row.transpose()); };
  TrimReferenceT<DesignJet> r;
  r.controls.theta0 = jet(ref.controls.theta0, controls.row(0));
  r.controls.theta1c = jet(ref.controls.theta1c, controls.row(1));
  r.controls.theta1s = jet(ref.controls.theta1s, controls.row(2));
  r.controls.theta_tr = jet(ref.controls.theta_tr, controls.row(3));
  r.phi_rad = jet(ref.phi_rad, state.row(kPhi));
  r.theta_rad = jet(ref.theta_rad, state.row(kTheta));
  r.psi_rad = jet(ref.psi_rad, state.row(kPsi));
  r.u_m_s = jet(ref.u_m_s, state.row(kU));
  r.v_m_s = jet(ref.v_m_s, state.row(kV));
  return r;
}

StateVectorT<DesignJet> TrimSensitivity::State(const TrimResult& trim) const {
  StateVectorT<DesignJet> x;
  for (int i = 0; i < kNumStates; ++i) x[i] = DesignJet(trim.state[i], state.row(i).transpose());
  return x;
}

}  // namespace rotorhq
