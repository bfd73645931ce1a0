#pragma once
/// \file
/// CONDUIT's normalization of a chart constraint and the design margin's shifted boundary.
///
/// Along the perpendicular used for g (the line from the point through the foot of Eq. (3) on the
/// Level 1/2 boundary, in the chart's scaled axes), the Level 1/2 boundary is at 0 and the Level
/// 2/3 boundary at 1: normalized = g / level_width, where level_width is the distance (scaled chart
/// units) from the foot to the Level 2/3 boundary along that line, on the worse side. A design
/// margin m (0..0.5) moves the Level 1 boundary into the Level 1 region by m * level_width, so the
/// constraint with margin is g + m * level_width <= 0 (normalized + m <= 0).

#include <string>
#include <string_view>
#include <vector>

#include "core/hq/chart.hpp"
#include "core/hq/distance.hpp"

namespace rotorhq::hq {

/// How the Level 1-2 width was found.
enum class WidthMethod {
  kAlongNormal,  ///< the perpendicular meets the Level 2/3 boundary (CONDUIT's definition)
  kNearest,      ///< it does not (it leaves the boundary's range): the nearest distance from the
                 ///< foot to the Level 2/3 boundary instead, said in `note`
  kUnit,         ///< the chart has no Level 2/3 boundary, or it touches the Level 1/2 boundary
                 ///< at the foot (Level 2 has no width there): width 1 scaled chart unit (g
                 ///< itself), said in `note`
};

/// "along-normal", "nearest", "unit".
std::string_view ToString(WidthMethod method);

/// A chart point's g in CONDUIT's normalization.
struct NormalizedDistance {
  double level_width = 1.0;  ///< > 0, scaled chart units (the units of BoundaryDistance::distance)
  double normalized = 0.0;   ///< g / level_width: < 0 inside Level 1, 0 on L1/2, 1 on L2/3
  WidthMethod method = WidthMethod::kAlongNormal;
  std::string note;  ///< one sentence when method != kAlongNormal
};

/// The normalization of `point` whose distance to the Level 1 boundary is `to_level1`
/// (SignedDistance(chart, point, kLevel1)). The ray starts at to_level1.foot and goes along the
/// outward normal (dg_dx * s_x, dg_dy * s_y, normalized, in scaled axes); it is intersected with
/// the Level 2/3 polyline and, for quickness charts, that boundary's vertical cap (x = x_first,
/// y >= y_first), for bandwidth charts its downward continuation (x = x_first, y <= y_first). The
/// nearest intersection at t > 0 gives level_width = t. A width below 1e-9 is treated as not found;
/// then the nearest distance from the foot to the Level 2/3 boundary (kNearest), or, where that is
/// below 1e-9 too (the boundaries meet), 1 (kUnit). Precondition: to_level1 is
/// SignedDistance(chart, point, kLevel1); `point` only names the point in `note`.
NormalizedDistance Normalize(const Chart& chart, ChartPoint point,
                             const BoundaryDistance& to_level1);

/// The Level 1 boundary moved into the Level 1 region by `margin` of the local Level 1-2 width,
/// for drawing beside the real one: each point of chart.level1 moved along its vertex normal (the
/// normalized mean of the adjacent segments' outward normals, scaled axes) by -margin * width,
/// width found as in Normalize from that point (0 where the Level 2/3 boundary touches it, so such
/// a point stays). SI points, in the boundary's order; margin 0 gives the boundary itself.
/// std::invalid_argument for margin outside [0, 0.5].
std::vector<ChartPoint> ShiftedLevel1Boundary(const Chart& chart, double margin);

}  // namespace rotorhq::hq
