#include "core/hq/response_type.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <unsupported/Eigen/MatrixFunctions>

#include "core/analysis/brent.hpp"
#include "core/analysis/extrema.hpp"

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

  // The exact response to a unit step at 0+: z = [x; u] with z' = [[A, B], [0, 0]] z, z(0) = [0; e].
  const Eigen::Index n = two.NumStates(), m = two.NumInputs();
  Eigen::MatrixXd aug = Eigen::MatrixXd::Zero(n + m, n + m);
  aug.topLeftCorner(n, n) = two.A;
  aug.topRightCorner(n, m) = two.B;
  Eigen::VectorXd z0 = Eigen::VectorXd::Zero(n + m);
  z0[n + input] = 1.0;
  auto outputs_at = [&](double t) -> Eigen::Vector2d {
    const Eigen::VectorXd z = (aug * t).exp() * z0;
    return two.C * z.head(n) + two.D * z.tail(m);
  };

  AttitudeHoldResult res;
  const double commanded = outputs_at(duration)[1];
  if (!(std::abs(commanded) > 0.0) || !std::isfinite(commanded)) {
    res.summary = "the command model does not respond to the input";
    return res;
  }
  // The first time the attitude reaches the band: bracketed on samples, then exact (Brent).
  const double target = o.reach_fraction * commanded;
  const Eigen::MatrixXd step = (aug * o.dt_s).exp();
  Eigen::VectorXd z = z0;
  double prev = (two.C.row(0) * z.head(n) + two.D.row(0) * z.tail(m))(0) - target;
  const long steps = std::lround(o.max_reach_time_s / o.dt_s);
  for (long k = 1; k <= steps && !res.t_reach_s; ++k) {
    z = step * z;
    const double cur = (two.C.row(0) * z.head(n) + two.D.row(0) * z.tail(m))(0) - target;
    if ((prev - 0.0) * (commanded > 0 ? 1 : -1) < 0.0 && cur * (commanded > 0 ? 1 : -1) >= 0.0) {
      const double a = static_cast<double>(k - 1) * o.dt_s, b = static_cast<double>(k) * o.dt_s;
      res.t_reach_s = BrentRoot([&](double t) { return outputs_at(t)[0] - target; }, a, b, prev, cur);
    }
    prev = cur;
  }
  if (!res.t_reach_s) {
    res.summary = fmt::format("the attitude never reaches {:.0f} % of the command within {:.3g} s",
                              100.0 * o.reach_fraction, o.max_reach_time_s);
    return res;
  }
  const double t0 = *res.t_reach_s, t_end = t0 + o.hold_s;
  res.end_ratio = outputs_at(t_end)[0] / commanded;
  // Extrema of the attitude inside the window, located exactly.
  LinearModel att = two;
  att.C = two.C.topRows(1).eval();
  att.D = two.D.topRows(1).eval();
  const SignalExtrema ex = ExtremaOfLinearRampResponse(att, input, 1.0, 0.0, t_end, o.dt_s / 2)[0];
  res.min_ratio = res.end_ratio;
  res.max_ratio = std::max(res.end_ratio, o.reach_fraction);
  for (const Extremum& e : ex.extrema) {
    if (e.t_s <= t0 || e.t_s > t_end) continue;
    const double r = e.value / commanded;
    res.min_ratio = std::min(res.min_ratio, r);
    res.max_ratio = std::max(res.max_ratio, r);
  }
  const double tol = o.tolerance_fraction;
  res.margin = std::max(1.0 - tol - res.min_ratio, res.max_ratio - 1.0 - tol) / tol;
  res.holds = res.margin <= 0.0;
  res.summary =
      res.holds
          ? fmt::format("holds attitude: {:.1f} to {:.1f} % of the command for {:.3g} s after "
                        "reaching {:.0f} % of it at {:.2f} s ({:.1f} % at the end)",
                        100.0 * res.min_ratio, 100.0 * res.max_ratio, o.hold_s,
                        100.0 * o.reach_fraction, t0, 100.0 * res.end_ratio)
          : fmt::format("does not hold attitude: {:.1f} to {:.1f} % of the command within {:.3g} s "
                        "after reaching {:.0f} % of it at {:.2f} s (allowed {:.0f} to {:.0f} %)",
                        100.0 * res.min_ratio, 100.0 * res.max_ratio, o.hold_s,
                        100.0 * o.reach_fraction, t0, 100.0 * (1.0 - tol), 100.0 * (1.0 + tol));
  return res;
}

}  // namespace rotorhq::hq
