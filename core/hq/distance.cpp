#include "core/hq/distance.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/hq/scaled_axes.hpp"

namespace rotorhq::hq {
namespace {

using Vec = ScaledPoint;

}  // namespace

std::string_view ToString(FootElement element) {
  switch (element) {
    case FootElement::kSegmentInterior:
      return "segment";
    case FootElement::kVertex:
      return "vertex";
    case FootElement::kFirstPoint:
      return "first-point";
    case FootElement::kLastPoint:
      return "last-point";
    case FootElement::kCap:
      return "cap";
  }
  return "unknown";
}

BoundaryDistance SignedDistance(const Chart& chart, ChartPoint point, BoundaryId which) {
  const Boundary& b = chart.boundary(which);
  const double sx = chart.x.distance_scale, sy = chart.y.distance_scale;
  const Vec q = ToScaled(chart, point);
  const std::size_t n = b.points.size();
  auto scaled = [&](std::size_t i) { return ToScaled(chart, b.points[i]); };

  BoundaryDistance r;
  double best = std::numeric_limits<double>::infinity();
  Vec foot{0, 0};
  // Outward (towards the worse side) unit normal of the nearest element, in scaled axes; used on
  // the curve.
  Vec normal{0, 0};
  const bool quickness = chart.kind == ChartKind::kQuickness;
  for (std::size_t i = 0; i + 1 < n; ++i) {
    const Vec a = scaled(i), c = scaled(i + 1);
    const double du = c.u - a.u, dv = c.v - a.v;
    const double t =
        std::clamp(((q.u - a.u) * du + (q.v - a.v) * dv) / (du * du + dv * dv), 0.0, 1.0);
    const Vec f{a.u + t * du, a.v + t * dv};
    const double d2 = (q.u - f.u) * (q.u - f.u) + (q.v - f.v) * (q.v - f.v);
    if (d2 < best) {
      best = d2;
      foot = f;
      normal = OutwardNormal(chart.kind, a, c);
      if (t > 0.0 && t < 1.0) {
        r.element = FootElement::kSegmentInterior;
        r.index = static_cast<int>(i);
      } else {
        const std::size_t v = t <= 0.0 ? i : i + 1;
        r.element = v == 0       ? FootElement::kFirstPoint
                    : v + 1 == n ? FootElement::kLastPoint
                                 : FootElement::kVertex;
        r.index = static_cast<int>(v);
      }
    }
  }
  if (quickness) {
    // The vertical cap closes the Level 1 region on the left, where the moderate-amplitude domain
    // ends: it is a domain limit, not a handling-qualities boundary. Inside the domain (right of
    // the cap) the margin is measured to the curve alone (the paper's Fig. 1); left of it, to the
    // cap or the curve.
    const Vec p0 = scaled(0);
    if (q.v > p0.v && q.u < p0.u) {
      const double d2 = (q.u - p0.u) * (q.u - p0.u);
      if (d2 < best) {
        best = d2;
        foot = {p0.u, q.v};
        normal = {-1.0, 0.0};  // left of the cap is worse
        r.element = FootElement::kCap;
        r.index = -1;
      }
    }
  }
  if (!quickness) {
    // Bandwidth boundaries continue vertically below their first point (see Side()).
    const Vec p0 = scaled(0);
    if (q.v < p0.v) {
      const double d2 = (q.u - p0.u) * (q.u - p0.u);
      if (d2 < best) {
        best = d2;
        foot = {p0.u, q.v};
        normal = {-1.0, 0.0};  // left of the vertical part is worse
        r.element = FootElement::kCap;
        r.index = -1;
      }
    }
  }
  const SideResult side = Side(chart, point, which);
  r.alpha = side.better ? -1 : 1;
  r.outside_domain = side.outside_domain;
  r.reason = side.reason;
  r.distance = std::sqrt(best);
  r.g = r.alpha * r.distance;
  r.foot = ToSi(chart, foot);
  if (r.distance > 0.0) {
    r.dD_dx = (q.u - foot.u) / r.distance / sx;
    r.dD_dy = (q.v - foot.v) / r.distance / sy;
  } else {
    r.dD_dx = normal.u / sx;
    r.dD_dy = normal.v / sy;
  }
  r.dg_dx = r.distance > 0.0 ? r.alpha * r.dD_dx : r.dD_dx;
  r.dg_dy = r.distance > 0.0 ? r.alpha * r.dD_dy : r.dD_dy;
  return r;
}

}  // namespace rotorhq::hq
