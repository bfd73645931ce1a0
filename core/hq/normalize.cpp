#include "core/hq/normalize.hpp"

#include <fmt/format.h>

#include <array>
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>
#include <utility>

#include "core/hq/scaled_axes.hpp"

namespace rotorhq::hq {
namespace {

// Below this (scaled chart units) the Level 2/3 boundary touches the ray's origin: no width.
constexpr double kMinWidth = 1e-9;

struct LevelWidth {
  double width = 1.0;
  WidthMethod method = WidthMethod::kAlongNormal;
  std::string note;
};

double Cross(ScaledPoint a, ScaledPoint b) { return a.u * b.v - a.v * b.u; }

// The ray parameter t > kMinWidth at which origin + t * dir (dir a unit vector) meets the edge
// a + s * edge, 0 <= s <= s_max, if it does.
std::optional<double> RayHit(ScaledPoint origin, ScaledPoint dir, ScaledPoint a, ScaledPoint edge,
                             double s_max) {
  const double denom = Cross(dir, edge);
  if (!(std::abs(denom) > 1e-12 * std::hypot(edge.u, edge.v))) return std::nullopt;  // parallel
  const ScaledPoint w{a.u - origin.u, a.v - origin.v};
  const double t = Cross(w, edge) / denom, s = Cross(w, dir) / denom;
  // A ray through a vertex must not slip between the two segments that share it by rounding.
  constexpr double kEnds = 1e-9;
  if (t > kMinWidth && s >= -kEnds && s <= s_max + kEnds) return t;
  return std::nullopt;
}

std::string ShowPoint(const Chart& chart, ChartPoint p) {
  return fmt::format("{} = {:.4g} {}, {} = {:.4g} {}", chart.x.name, p.x * chart.x.display_per_unit,
                     chart.x.display_unit, chart.y.name, p.y * chart.y.display_per_unit,
                     chart.y.display_unit);
}

// The Level 1-2 width seen from `origin` (a point of the Level 1/2 boundary, scaled axes) along
// `dir` (towards the worse side, scaled axes). describe() names the origin in a note; it is called
// only when there is one (Normalize runs inside the optimizer's evaluations).
// A quickness chart's Level 2/3 cap counts only with `quickness_cap` (the foot on the Level 1/2
// cap): elsewhere the caps are where the chart's domain ends, not handling-qualities boundaries
// (distance.hpp), and a perpendicular from the curve near its left end would otherwise meet the
// Level 2/3 cap a hair away and make the width nearly zero.
template <typename Describe>
LevelWidth FindLevelWidth(const Chart& chart, ScaledPoint origin, ScaledPoint dir,
                          bool quickness_cap, Describe describe) {
  LevelWidth r;
  if (!chart.level2) {
    r.method = WidthMethod::kUnit;
    r.note = fmt::format(
        "Chart '{}' has no Level 2/3 boundary, so the Level 1-2 width is 1 scaled chart unit and "
        "the normalized distance is g itself.",
        chart.id);
    return r;
  }
  const std::vector<ChartPoint>& pts = chart.level2->points;
  double best = std::numeric_limits<double>::infinity();
  const double len = std::hypot(dir.u, dir.v);
  if (std::isfinite(len) && len > 0.0) {
    const ScaledPoint d{dir.u / len, dir.v / len};
    for (std::size_t i = 0; i + 1 < pts.size(); ++i) {
      const ScaledPoint a = ToScaled(chart, pts[i]), c = ToScaled(chart, pts[i + 1]);
      if (const auto t = RayHit(origin, d, a, {c.u - a.u, c.v - a.v}, 1.0))
        best = std::min(best, *t);
    }
    // Where the Level 2/3 polyline's own domain edge is a boundary of Level 3 too: a quickness
    // chart's cap (left of it is Level 3), a bandwidth boundary's downward continuation.
    const bool quickness = chart.kind == ChartKind::kQuickness;
    if (!quickness || quickness_cap) {
      const ScaledPoint up{0.0, quickness ? 1.0 : -1.0};
      const auto t = RayHit(origin, d, ToScaled(chart, pts.front()), up,
                            std::numeric_limits<double>::infinity());
      if (t) best = std::min(best, *t);
    }
  }
  if (std::isfinite(best)) {
    r.width = best;
    return r;
  }
  // The perpendicular leaves the Level 2/3 boundary's range (near the end of the data, or where
  // the boundaries diverge): the nearest distance is the width that still says how far Level 2
  // reaches there.
  const ChartPoint origin_si = ToSi(chart, origin);
  const double nearest = SignedDistance(chart, origin_si, BoundaryId::kLevel2).distance;
  // Where that is no width either, the boundaries meet and Level 2 has no width: 0 lets the
  // shifted boundary keep the point (the limit of its neighbours' shifts); Normalize falls back to
  // a unit width.
  const bool touching = !(nearest > kMinWidth);
  r.width = touching ? 0.0 : nearest;
  r.method = touching ? WidthMethod::kUnit : WidthMethod::kNearest;
  r.note = fmt::format(
      "Chart '{}': {} at {} ({}), so the Level 1-2 width {}.", chart.id,
      touching ? "the Level 2/3 boundary touches the Level 1/2 boundary"
               : "the perpendicular from the Level 1/2 boundary does not meet the Level 2/3 "
                 "boundary",
      ShowPoint(chart, origin_si), describe(),
      touching ? "there is taken as 1 scaled chart unit"
               : "is the nearest distance to the Level 2/3 boundary instead");
  return r;
}

}  // namespace

std::string_view ToString(WidthMethod method) {
  static constexpr std::array<std::string_view, 3> kNames = {"along-normal", "nearest", "unit"};
  const auto i = static_cast<std::size_t>(method);
  return i < kNames.size() ? kNames[i] : "unknown";
}

NormalizedDistance Normalize(const Chart& chart, ChartPoint point,
                             const BoundaryDistance& to_level1) {
  // dg/dx, dg/dy are the outward normal divided by the scales; times them, the normal in the
  // scaled axes, whatever side of the boundary the point is on.
  const ScaledPoint dir{to_level1.dg_dx * chart.x.distance_scale,
                        to_level1.dg_dy * chart.y.distance_scale};
  LevelWidth w = FindLevelWidth(
      chart, ToScaled(chart, to_level1.foot), dir, to_level1.element == FootElement::kCap,
      [&] { return "the foot for the point at " + ShowPoint(chart, point); });
  NormalizedDistance r;
  r.level_width = w.width > 0.0 ? w.width : 1.0;
  r.normalized = to_level1.g / r.level_width;
  r.method = w.method;
  r.note = std::move(w.note);
  return r;
}

std::vector<ChartPoint> ShiftedLevel1Boundary(const Chart& chart, double margin) {
  if (!(margin >= 0.0 && margin <= 0.5)) {
    throw std::invalid_argument(
        fmt::format("The design margin must be between 0 and 0.5 (0 to 50 %), not {}.", margin));
  }
  const std::vector<ChartPoint>& pts = chart.level1.points;
  if (margin == 0.0) return pts;
  std::vector<ScaledPoint> s;
  s.reserve(pts.size());
  for (const ChartPoint& p : pts) s.push_back(ToScaled(chart, p));
  std::vector<ChartPoint> shifted;
  shifted.reserve(pts.size());
  for (std::size_t i = 0; i < s.size(); ++i) {
    ScaledPoint n{0.0, 0.0};
    if (i > 0) {
      const ScaledPoint before = OutwardNormal(chart.kind, s[i - 1], s[i]);
      n = {n.u + before.u, n.v + before.v};
    }
    if (i + 1 < s.size()) {
      const ScaledPoint after = OutwardNormal(chart.kind, s[i], s[i + 1]);
      n = {n.u + after.u, n.v + after.v};
    }
    // Both adjacent normals point to the worse side (a monotone polyline never turns back), so
    // their sum is not zero.
    const double len = std::hypot(n.u, n.v);
    n = {n.u / len, n.v / len};
    const double width = FindLevelWidth(chart, s[i], n, false, [i] {
                           return fmt::format("vertex {} of the Level 1/2 boundary", i);
                         }).width;
    shifted.push_back(ToSi(chart, {s[i].u - margin * width * n.u, s[i].v - margin * width * n.v}));
  }
  return shifted;
}

}  // namespace rotorhq::hq
