#pragma once
/// \file
/// A chart's scaled axes, u = x / s_x and v = y / s_y (the axes as drawn, in which Eq. (3)'s
/// distance is Euclidean), and the outward normal of a boundary segment in them: the geometry that
/// the distance and the normalization share.

#include <cmath>

#include "core/hq/chart.hpp"

namespace rotorhq::hq {

/// A point or a direction in a chart's scaled axes (dimensionless).
struct ScaledPoint {
  double u = 0.0;
  double v = 0.0;
};

/// `p` (SI) in the scaled axes of `chart`.
inline ScaledPoint ToScaled(const Chart& chart, ChartPoint p) {
  return {p.x / chart.x.distance_scale, p.y / chart.y.distance_scale};
}

/// `p` (scaled axes of `chart`) in SI.
inline ChartPoint ToSi(const Chart& chart, ScaledPoint p) {
  return {p.u * chart.x.distance_scale, p.v * chart.y.distance_scale};
}

/// Unit normal of the boundary segment a -> c (scaled axes, a before c in the boundary's order)
/// pointing to the worse side: below for quickness (y = f(x)), left for bandwidth (x = f(y)).
/// Precondition: a != c.
inline ScaledPoint OutwardNormal(ChartKind kind, ScaledPoint a, ScaledPoint c) {
  const double du = c.u - a.u, dv = c.v - a.v, len = std::hypot(du, dv);
  // Quickness: the segment runs rightwards (du > 0), so (dv, -du) points down. Bandwidth: it runs
  // upwards (dv > 0), so (-dv, du) points left.
  return kind == ChartKind::kQuickness ? ScaledPoint{dv / len, -du / len}
                                       : ScaledPoint{-dv / len, du / len};
}

}  // namespace rotorhq::hq
