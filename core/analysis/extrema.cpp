#include "core/analysis/extrema.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <unsupported/Eigen/MatrixFunctions>

#include "core/analysis/brent.hpp"
#include "core/analysis/linear_response.hpp"

namespace rotorhq {

WatchedSignal WatchedSignal::State(int index, int num_states) {
  if (index < 0 || index >= num_states) {
    throw std::invalid_argument(fmt::format(
        "WatchedSignal: state {} is out of range (the model has {}).", index, num_states));
  }
  WatchedSignal s;
  s.state_weights = Eigen::RowVectorXd::Zero(num_states);
  s.state_weights[index] = 1.0;
  return s;
}

int ExtremumKind(double d_before, double d_after) {
  if (d_before > 0.0 && d_after < 0.0) return +1;
  if (d_before < 0.0 && d_after > 0.0) return -1;
  return 0;
}

std::vector<SignalExtrema> ExtremaOfLinearRampResponse(const LinearModel& model, int input,
                                                       double amplitude, double ramp_s,
                                                       double duration_s, double dt_s) {
  ValidateLinearModel(model);
  const Eigen::Index n = model.NumStates(), nu = model.NumInputs(), ny = model.NumOutputs();
  if (input < 0 || input >= nu) {
    throw std::invalid_argument(fmt::format(
        "Input index {} is out of range: the model has {} input(s) (0-based).", input, nu));
  }
  if (!(std::isfinite(dt_s) && dt_s > 0.0 && std::isfinite(duration_s) &&
        duration_s >= 3.0 * dt_s)) {
    throw std::invalid_argument(fmt::format(
        "The duration ({} s) must be at least three time steps ({} s each).", duration_s, dt_s));
  }
  if (!(std::isfinite(amplitude) && std::isfinite(ramp_s) && ramp_s >= 0.0)) {
    throw std::invalid_argument("The ramp's amplitude and time must be finite, the time >= 0.");
  }
  const long ramp_steps = std::lround(ramp_s / dt_s);
  if (std::abs(static_cast<double>(ramp_steps) * dt_s - ramp_s) > 1e-9 * std::max(1.0, ramp_s)) {
    throw std::invalid_argument(fmt::format(
        "The ramp time ({} s) must be a multiple of the time step ({} s).", ramp_s, dt_s));
  }
  const long steps = std::lround(duration_s / dt_s);

  // Input and its slope on interval k = [k dt, (k+1) dt]; an ideal step (ramp 0) is applied at 0+.
  const double slope = ramp_steps > 0 ? amplitude / ramp_s : 0.0;
  auto u_at_sample = [&](long k) {
    if (ramp_steps == 0) return k == 0 ? 0.0 : amplitude;
    return k >= ramp_steps ? amplitude : slope * static_cast<double>(k) * dt_s;
  };
  auto slope_on = [&](long k) { return k < ramp_steps ? slope : 0.0; };

  // The exact solution over one interval of constant input slope: z = [x; u; u'] evolves as z' = M
  // z with M = [[A, B, 0], [0, 0, I], [0, 0, 0]]; outputs and their derivatives are rows acting on
  // z.
  const Eigen::Index nz = n + 2 * nu;
  Eigen::MatrixXd aug = Eigen::MatrixXd::Zero(nz, nz);
  aug.topLeftCorner(n, n) = model.A;
  aug.block(0, n, n, nu) = model.B;
  aug.block(n, n + nu, nu, nu).setIdentity();
  const Eigen::MatrixXd step = (aug * dt_s).exp();
  Eigen::MatrixXd out_rows = Eigen::MatrixXd::Zero(ny, nz),
                  slope_rows = Eigen::MatrixXd::Zero(ny, nz);
  out_rows.leftCols(n) = model.C;
  out_rows.middleCols(n, nu) = model.D;
  slope_rows.leftCols(n) = model.C * model.A;
  slope_rows.middleCols(n, nu) = model.C * model.B;
  slope_rows.rightCols(nu) = model.D;
  auto at = [&](const Eigen::VectorXd& z0, double tau) -> Eigen::VectorXd {
    return PropagateExactly(aug, z0, tau);
  };

  std::vector<SignalExtrema> out(static_cast<std::size_t>(ny));
  // At rest before the input; at 0+ the input has its first value (ramp: 0; ideal step: the
  // amplitude).
  Eigen::VectorXd z = Eigen::VectorXd::Zero(nz), z1(nz), d_prev(ny), d1(ny), d_right(ny);
  z[n + input] = ramp_steps == 0 ? amplitude : 0.0;
  z[n + nu + input] = slope_on(0);
  {
    const Eigen::VectorXd y0 = out_rows * z;  // at 0+
    for (Eigen::Index i = 0; i < ny; ++i) out[static_cast<std::size_t>(i)].initial_value = y0[i];
  }
  d_prev.noalias() = slope_rows * z;
  for (long k = 0; k < steps; ++k) {
    const double t0 = static_cast<double>(k) * dt_s;
    z1.noalias() = step * z;
    d1.noalias() = slope_rows * z1;  // left limit at t0 + dt (the interval's input slope)
    for (Eigen::Index i = 0; i < ny; ++i) {
      const int kind = ExtremumKind(d_prev[i], d1[i]);
      if (kind == 0) continue;
      auto h = [&](double tau) { return slope_rows.row(i).dot(at(z, tau)); };
      const double tau = BrentRoot(h, 0.0, dt_s, d_prev[i], d1[i]);
      out[static_cast<std::size_t>(i)].extrema.push_back(
          {t0 + tau, out_rows.row(i).dot(at(z, tau)), kind > 0, false});
    }
    // The next interval: the input slope changes at a ramp corner, where the derivative of an
    // output with a direct input term jumps; a jump through zero is a corner extremum.
    const long next = k + 1;
    z.swap(z1);
    z[n + input] = u_at_sample(next);
    z[n + nu + input] = next < steps ? slope_on(next) : 0.0;
    d_right.noalias() = slope_rows * z;
    if (next < steps) {
      for (Eigen::Index i = 0; i < ny; ++i) {
        const int kind = ExtremumKind(d1[i], d_right[i]);
        if (kind != 0) {
          out[static_cast<std::size_t>(i)].extrema.push_back(
              {static_cast<double>(next) * dt_s, out_rows.row(i).dot(z), kind > 0, true});
        }
      }
    }
    d_prev = d_right;
  }
  const Eigen::VectorXd y_end = out_rows * z;
  for (Eigen::Index i = 0; i < ny; ++i) {
    auto& s = out[static_cast<std::size_t>(i)];
    s.final_value = y_end[i];
    s.final_slope = d_prev[i];
    s.t_end_s = static_cast<double>(steps) * dt_s;
  }
  return out;
}

namespace {

// Curvature (2a of the parabola) through samples k-1, k, k+1 (non-uniform steps allowed), and its
// slope at sample k.
double Curvature(const std::vector<double>& t, const std::vector<double>& y, std::size_t k,
                 double* slope) {
  const double h1 = t[k] - t[k - 1], h2 = t[k + 1] - t[k];
  const double a = ((y[k + 1] - y[k]) / h2 + (y[k - 1] - y[k]) / h1) / (h1 + h2);
  if (slope) *slope = (y[k + 1] - y[k]) / h2 - a * h2;
  return 2.0 * a;
}

}  // namespace

SignalExtrema ExtremaFromSamples(const std::vector<double>& t, const std::vector<double>& y) {
  const std::size_t n = t.size();
  if (y.size() != n || n < 3) {
    throw std::invalid_argument(fmt::format(
        "A sampled signal needs at least 3 samples and as many times as values, not {} and {}.", n,
        y.size()));
  }
  for (std::size_t k = 0; k < n; ++k) {
    if (!std::isfinite(t[k]) || !std::isfinite(y[k]))
      throw std::invalid_argument(fmt::format("Sample {} of the signal is not finite.", k));
    if (k > 0 && !(t[k] > t[k - 1]))
      throw std::invalid_argument(
          fmt::format("Time must be strictly increasing, but sample {} is at {} s after {} s.", k,
                      t[k], t[k - 1]));
  }
  SignalExtrema e;
  e.initial_value = y[0];
  e.final_value = y[n - 1];
  e.final_slope = (y[n - 1] - y[n - 2]) / (t[n - 1] - t[n - 2]);
  e.t_end_s = t[n - 1];
  for (std::size_t k = 1; k + 1 < n; ++k) {
    const bool max = y[k] > y[k - 1] && y[k] >= y[k + 1];
    const bool min = y[k] < y[k - 1] && y[k] <= y[k + 1];
    if (!max && !min) continue;
    double b = 0.0;
    const double c2 = Curvature(t, y, k, &b);
    double neighbour = 0.0;
    if (k >= 2) neighbour = std::max(neighbour, std::abs(Curvature(t, y, k - 1, nullptr)));
    if (k + 2 < n) neighbour = std::max(neighbour, std::abs(Curvature(t, y, k + 1, nullptr)));
    const bool corner = std::abs(c2) > 4.0 * neighbour || c2 == 0.0;
    if (corner) {
      e.extrema.push_back({t[k], y[k], max, true});
      continue;
    }
    const double a = 0.5 * c2;
    const double tau = std::clamp(-b / (2.0 * a), t[k - 1] - t[k], t[k + 1] - t[k]);
    e.extrema.push_back({t[k] + tau, y[k] + b * tau + a * tau * tau, max, false});
  }
  return e;
}

}  // namespace rotorhq
