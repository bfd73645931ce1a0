#include "core/hq/response_type.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <unsupported/Eigen/MatrixFunctions>
#include <vector>

#include "core/analysis/brent.hpp"
#include "core/analysis/extrema.hpp"
#include "core/analysis/linear_response.hpp"

namespace rotorhq::hq {

void AttitudeHoldOptions::Validate() const {
  if (!(reach_fraction > 0.0 && reach_fraction <= 1.0))
    throw std::invalid_argument("the attitude-hold reach fraction must be in (0, 1].");
  if (!(tolerance_fraction > 0.0 && tolerance_fraction < 1.0))
    throw std::invalid_argument("the attitude-hold tolerance must be in (0, 1).");
  if (!(hold_s > 0.0 && hold_s <= 60.0))
    throw std::invalid_argument("the attitude-hold time must be in (0, 60] s.");
  if (!(max_reach_time_s > 0.0 && max_reach_time_s <= 60.0))
    throw std::invalid_argument("the attitude-hold reach time must be in (0, 60] s.");
  if (!(dt_s > 0.0 && dt_s <= 0.1 * hold_s))
    throw std::invalid_argument("the attitude-hold time step must be positive and small.");
}

AttitudeHoldResult CheckAttitudeHold(const LinearModel& model, int input, int attitude, int command,
                                     const AttitudeHoldOptions& o) {
  o.Validate();
  ValidateLinearModel(model);
  if (input < 0 || input >= model.NumInputs() || attitude < 0 || attitude >= model.NumOutputs() ||
      command < 0 || command >= model.NumOutputs()) {
    throw std::invalid_argument("CheckAttitudeHold: an input or output index is out of range.");
  }
  LinearModel two = model;
  two.C.resize(2, model.NumStates());
  two.C.row(0) = model.C.row(attitude);
  two.C.row(1) = model.C.row(command);
  two.D.resize(2, model.NumInputs());
  two.D.row(0) = model.D.row(attitude);
  two.D.row(1) = model.D.row(command);
  two.outputs.clear();
  const double duration = o.max_reach_time_s + o.hold_s;

  // The exact response to a unit step at 0+: z = [x; u] with z' = M z, M = [[A, B], [0, 0]],
  // z(0) = [0; e_input]; sampled every dt, refined between samples by exact propagation.
  const Eigen::Index n = two.NumStates(), m = two.NumInputs();
  Eigen::MatrixXd aug = Eigen::MatrixXd::Zero(n + m, n + m);
  aug.topLeftCorner(n, n) = two.A;
  aug.topRightCorner(n, m) = two.B;
  Eigen::MatrixXd out_rows(2, n + m), slope_row(1, n + m);
  out_rows << two.C, two.D;
  slope_row << two.C.row(0) * two.A, two.C.row(0) * two.B;
  const long steps = std::lround(duration / o.dt_s);
  std::vector<Eigen::VectorXd> z(static_cast<std::size_t>(steps) + 1);
  z[0] = Eigen::VectorXd::Zero(n + m);
  z[0][n + input] = 1.0;
  {
    const Eigen::MatrixXd step = (aug * o.dt_s).exp();
    for (long k = 1; k <= steps; ++k)
      z[static_cast<std::size_t>(k)] = step * z[static_cast<std::size_t>(k - 1)];
  }
  auto at = [&](double t) -> Eigen::VectorXd {  // the state at any t in [0, duration]
    const long k = std::clamp(static_cast<long>(std::floor(t / o.dt_s)), 0L, steps);
    const double tau = std::max(0.0, t - static_cast<double>(k) * o.dt_s);  // >= 0 despite rounding
    return PropagateExactly(aug, z[static_cast<std::size_t>(k)], tau);
  };
  auto attitude_of = [&](const Eigen::VectorXd& zz) { return out_rows.row(0).dot(zz); };

  AttitudeHoldResult res;
  const double commanded = out_rows.row(1).dot(z.back());
  if (!(std::abs(commanded) > 0.0) || !std::isfinite(commanded)) {
    res.summary = "the command model does not respond to the input";
    return res;
  }
  // The first time the attitude reaches the band: bracketed on the samples, then exact (Brent).
  const double target = o.reach_fraction * commanded;
  const long reach_steps = std::lround(o.max_reach_time_s / o.dt_s);
  for (long k = 1; k <= reach_steps && !res.t_reach_s; ++k) {
    const double a = attitude_of(z[static_cast<std::size_t>(k - 1)]) / commanded;
    const double b = attitude_of(z[static_cast<std::size_t>(k)]) / commanded;
    if (a < o.reach_fraction && b >= o.reach_fraction) {
      const double t0 = static_cast<double>(k - 1) * o.dt_s;
      res.t_reach_s =
          BrentRoot([&](double t) { return attitude_of(at(t)) - target; }, t0, t0 + o.dt_s,
                    (a - o.reach_fraction) * commanded, (b - o.reach_fraction) * commanded);
    }
  }
  if (!res.t_reach_s) {
    res.summary = fmt::format("the attitude never reaches {:.0f} % of the command within {:.3g} s",
                              100.0 * o.reach_fraction, o.max_reach_time_s);
    return res;
  }
  const double t0 = *res.t_reach_s, t_end = t0 + o.hold_s;
  res.end_ratio = attitude_of(at(t_end)) / commanded;
  // The lowest and highest attitude inside the window after the entry: at the end, or at an
  // interior local extremum. The lowest local minimum and the highest local maximum of the samples
  // are refined to the exact extremum (Brent on the attitude's derivative between the samples
  // around it).
  const long k_first = static_cast<long>(std::ceil(t0 / o.dt_s));
  const long k_last = static_cast<long>(std::floor(t_end / o.dt_s));
  auto ratio = [&](long k) { return attitude_of(z[static_cast<std::size_t>(k)]) / commanded; };
  long k_min = -1, k_max = -1;
  for (long k = k_first + 1; k < k_last; ++k) {
    const double r0 = ratio(k - 1), r = ratio(k), r1 = ratio(k + 1);
    if (r < r0 && r <= r1 && (k_min < 0 || r < ratio(k_min))) k_min = k;
    if (r > r0 && r >= r1 && (k_max < 0 || r > ratio(k_max))) k_max = k;
  }
  auto slope = [&](double t) { return slope_row.row(0).dot(at(t)); };
  auto refine = [&](long k) {
    const double ta = static_cast<double>(k) * o.dt_s;
    const double s0 = slope(ta - o.dt_s), s1 = slope(ta), s2 = slope(ta + o.dt_s);
    if (ExtremumKind(s0, s1) != 0)
      return attitude_of(at(BrentRoot(slope, ta - o.dt_s, ta, s0, s1))) / commanded;
    if (ExtremumKind(s1, s2) != 0)
      return attitude_of(at(BrentRoot(slope, ta, ta + o.dt_s, s1, s2))) / commanded;
    return ratio(k);
  };
  res.min_ratio = res.end_ratio;
  res.max_ratio = std::max(res.end_ratio, o.reach_fraction);
  if (k_min >= 0) res.min_ratio = std::min(res.min_ratio, refine(k_min));
  if (k_max >= 0) res.max_ratio = std::max(res.max_ratio, refine(k_max));
  const double tol = o.tolerance_fraction;
  res.margin = std::max(1.0 - tol - res.min_ratio, res.max_ratio - 1.0 - tol) / tol;
  res.holds = res.margin <= 0.0;
  res.summary =
      res.holds ? fmt::format(
                      "holds attitude: {:.1f} to {:.1f} % of the command for {:.3g} s after "
                      "reaching {:.0f} % of it at {:.2f} s ({:.1f} % at the end)",
                      100.0 * res.min_ratio, 100.0 * res.max_ratio, o.hold_s,
                      100.0 * o.reach_fraction, t0, 100.0 * res.end_ratio)
                : fmt::format(
                      "does not hold attitude: {:.1f} to {:.1f} % of the command within {:.3g} s "
                      "after reaching {:.0f} % of it at {:.2f} s (allowed {:.0f} to {:.0f} %)",
                      100.0 * res.min_ratio, 100.0 * res.max_ratio, o.hold_s,
                      100.0 * o.reach_fraction, t0, 100.0 * (1.0 - tol), 100.0 * (1.0 + tol));
  return res;
}

}  // namespace rotorhq::hq
