#include "core/hq/normalize.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/hq/chart.hpp"
#include "core/hq/chart_set.hpp"
#include "core/hq/distance.hpp"
#include "sessions/spec_file.hpp"
#include "tests/core/support/plain_axis.hpp"

namespace rotorhq::hq {
namespace {

using testing::PlainAxis;

// Non-unit scales, different on the two axes, so that a width taken in SI or in one axis only
// would show.
constexpr double kSx = 2.0;
constexpr double kSy = 0.5;

Chart HandMade(ChartKind kind, std::vector<ChartPoint> level1,
               std::optional<std::vector<ChartPoint>> level2, double sx = kSx, double sy = kSy) {
  Chart c;
  c.id = "test-normalize";
  c.kind = kind;
  c.x = PlainAxis("x", sx);
  c.y = PlainAxis("y", sy);
  c.level1.points = std::move(level1);
  if (level2) {
    c.level2.emplace();
    c.level2->points = std::move(*level2);
  }
  ValidateChart(c);
  return c;
}

// Quickness chart with L1/2 at y = 2 and L2/3 at y = 1, both over x in [1, 5].
Chart HorizontalQuickness() {
  return HandMade(ChartKind::kQuickness, {{1, 2}, {5, 2}}, std::vector<ChartPoint>{{1, 1}, {5, 1}});
}

// Quickness chart with parallel sloped lines: L1/2 y = 3 - x / 2 over [0, 4] (three collinear
// points), L2/3 y = 2 - x / 2 over [-4, 6] (wider, so that the normals from every L1 vertex meet
// it). Scales s_x = 4, s_y = 0.5.
constexpr double kSlope = -0.5;
constexpr double kSlopedSx = 4.0;
constexpr double kSlopedSy = 0.5;
Chart SlopedQuickness() {
  return HandMade(ChartKind::kQuickness, {{0, 3}, {2, 2}, {4, 1}},
                  std::vector<ChartPoint>{{-4, 4}, {6, -1}}, kSlopedSx, kSlopedSy);
}
// The perpendicular distance between the two lines in scaled axes: their vertical offset 1 / s_y
// times the cosine of the line's angle, 1 / hypot(1, slope * s_x / s_y).
double SlopedWidth() { return (1.0 / kSlopedSy) / std::hypot(1.0, kSlope * kSlopedSx / kSlopedSy); }

// Bandwidth chart with L1/2 at x = 2 and L2/3 at x = 1 over tau_p in [0.05, 0.3], each continuing
// downwards below its first point.
Chart VerticalBandwidth() {
  return HandMade(ChartKind::kBandwidth, {{2, 0.05}, {2, 0.3}},
                  std::vector<ChartPoint>{{1, 0.05}, {1, 0.3}}, 5.0, 0.4);
}

NormalizedDistance NormalizeAt(const Chart& c, ChartPoint p) {
  return Normalize(c, p, SignedDistance(c, p));
}

TEST(Normalize, HorizontalLinesGiveZeroOnLevel1AndOneOnLevel2) {
  const Chart c = HorizontalQuickness();
  // Level width 1 / s_y scaled units; g at y is (2 - y) / s_y.
  const double width = 1.0 / kSy;
  const struct {
    double y, normalized;
  } cases[] = {{1.5, 0.5}, {2.5, -0.5}, {2.0, 0.0}, {1.0, 1.0}, {0.5, 1.5}, {3.0, -1.0}};
  for (const auto& k : cases) {
    SCOPED_TRACE(k.y);
    const NormalizedDistance n = NormalizeAt(c, {3.0, k.y});
    EXPECT_EQ(n.method, WidthMethod::kAlongNormal);
    EXPECT_TRUE(n.note.empty());
    EXPECT_NEAR(n.level_width, width, 1e-14);
    EXPECT_NEAR(n.normalized, k.normalized, 1e-14);
  }
  // At an end of both boundaries the normal goes through the Level 2/3 polyline's end point.
  const NormalizedDistance end = NormalizeAt(c, {1.0, 1.5});
  EXPECT_EQ(end.method, WidthMethod::kAlongNormal);
  EXPECT_NEAR(end.level_width, width, 1e-14);
  EXPECT_NEAR(end.normalized, 0.5, 1e-14);
}

TEST(Normalize, SlopedParallelLinesGiveThePerpendicularWidth) {
  const Chart c = SlopedQuickness();
  const double width = SlopedWidth();
  ASSERT_LT(width, 1.0 / kSlopedSy * 0.5);  // far from the vertical offset: the slope matters
  // Halfway between the lines vertically is halfway along any common normal too.
  const NormalizedDistance mid = NormalizeAt(c, {1.0, 2.0});
  EXPECT_EQ(mid.method, WidthMethod::kAlongNormal);
  EXPECT_NEAR(mid.level_width, width, 1e-13);
  EXPECT_NEAR(mid.normalized, 0.5, 1e-13);
  // Three quarters of the vertical offset below L1 (at an interior vertex's x), and a point on L2.
  EXPECT_NEAR(NormalizeAt(c, {2.0, 1.25}).normalized, 0.75, 1e-13);
  EXPECT_NEAR(NormalizeAt(c, {3.0, 0.5}).normalized, 1.0, 1e-13);
  // Inside Level 1, above L1 by a quarter of the offset.
  const NormalizedDistance inside = NormalizeAt(c, {1.0, 2.75});
  EXPECT_NEAR(inside.level_width, width, 1e-13);
  EXPECT_NEAR(inside.normalized, -0.25, 1e-13);
}

TEST(Normalize, BandwidthVerticalLinesAndTheirDownwardContinuation) {
  const Chart c = VerticalBandwidth();
  const double width = 1.0 / 5.0;  // (2 - 1) / s_x
  const NormalizedDistance right = NormalizeAt(c, {2.5, 0.2});
  EXPECT_EQ(right.method, WidthMethod::kAlongNormal);
  EXPECT_NEAR(right.level_width, width, 1e-14);
  EXPECT_NEAR(right.normalized, -0.5, 1e-14);
  EXPECT_NEAR(NormalizeAt(c, {1.5, 0.2}).normalized, 0.5, 1e-14);
  // A negative phase delay, below both first points: the foot is on L1's continuation and the ray
  // meets L2's.
  const ChartPoint below{1.5, -0.1};
  const BoundaryDistance d = SignedDistance(c, below);
  ASSERT_EQ(d.element, FootElement::kCap);
  const NormalizedDistance n = Normalize(c, below, d);
  EXPECT_EQ(n.method, WidthMethod::kAlongNormal);
  EXPECT_NEAR(n.level_width, width, 1e-14);
  EXPECT_NEAR(n.normalized, 0.5, 1e-14);
}

TEST(Normalize, LeftOfTheQuicknessCapTheRayMeetsTheLevel2Cap) {
  // L1/2 y = 2 over [2, 6] with its cap at x = 2; L2/3 y = 1 over [1, 6] with its cap at x = 1.
  const Chart c =
      HandMade(ChartKind::kQuickness, {{2, 2}, {6, 2}}, std::vector<ChartPoint>{{1, 1}, {6, 1}});
  const double width = 1.0 / kSx;  // between the caps
  const ChartPoint left{1.5, 3.0};
  const BoundaryDistance d = SignedDistance(c, left);
  ASSERT_EQ(d.element, FootElement::kCap);
  ASSERT_NEAR(d.g, 0.5 / kSx, 1e-15);
  const NormalizedDistance n = Normalize(c, left, d);
  EXPECT_EQ(n.method, WidthMethod::kAlongNormal);
  EXPECT_NEAR(n.level_width, width, 1e-14);
  EXPECT_NEAR(n.normalized, 0.5, 1e-14);
  // Left of both caps: Level 3, and beyond 1.
  const ChartPoint far_left{0.5, 3.0};
  ASSERT_EQ(Level(c, far_left).level, 3);
  EXPECT_NEAR(NormalizeAt(c, far_left).normalized, 1.5, 1e-14);
}

TEST(Normalize, RayMissingTheLevel2BoundaryUsesTheNearestDistance) {
  // L2/3 ends at x = 3, L1/2 goes on to x = 5: the normal from (4, 2) passes right of L2's end.
  const Chart c =
      HandMade(ChartKind::kQuickness, {{1, 2}, {5, 2}}, std::vector<ChartPoint>{{1, 1}, {3, 1}});
  const NormalizedDistance n = NormalizeAt(c, {4.0, 1.5});
  EXPECT_EQ(n.method, WidthMethod::kNearest);
  // From the foot (4, 2) to L2's last point (3, 1) in scaled axes.
  const double nearest = std::hypot(1.0 / kSx, 1.0 / kSy);
  EXPECT_NEAR(n.level_width, nearest, 1e-14);
  EXPECT_NEAR(n.normalized, (0.5 / kSy) / nearest, 1e-14);
  EXPECT_NE(n.note.find("does not meet"), std::string::npos) << n.note;
  EXPECT_NE(n.note.find("test-normalize"), std::string::npos) << n.note;
  EXPECT_EQ(ToString(n.method), "nearest");
}

TEST(Normalize, WhereTheBoundariesTouchTheWidthIsUnitAndTheShiftZero) {
  // L1/2 y = 3.5 - x / 2 over [1, 5]; L2/3 y = 2 up to x = 3, where it meets L1/2, then y = 5 - x.
  const Chart c = HandMade(ChartKind::kQuickness, {{1, 3}, {3, 2}, {5, 1}},
                           std::vector<ChartPoint>{{1, 2}, {3, 2}, {5, 0}});
  const NormalizedDistance n = NormalizeAt(c, {3.0, 2.0});
  EXPECT_EQ(n.method, WidthMethod::kUnit);
  EXPECT_EQ(n.level_width, 1.0);
  EXPECT_EQ(n.normalized, 0.0);
  EXPECT_NE(n.note.find("touches"), std::string::npos) << n.note;
  // The shifted boundary keeps the touching vertex (m of no width) and moves the others up.
  const std::vector<ChartPoint> shifted = ShiftedLevel1Boundary(c, 0.2);
  ASSERT_EQ(shifted.size(), 3u);
  EXPECT_EQ(shifted[1].x, 3.0);
  EXPECT_EQ(shifted[1].y, 2.0);
  EXPECT_GT(shifted[0].y, 3.0);
  EXPECT_GT(shifted[2].y, 1.0);
}

TEST(Normalize, ChartWithoutLevel2UsesAUnitWidth) {
  const Chart c = HandMade(ChartKind::kQuickness, {{1, 2}, {5, 2}}, std::nullopt);
  for (const double y : {1.5, 2.5}) {
    const ChartPoint p{3.0, y};
    const BoundaryDistance d = SignedDistance(c, p);
    const NormalizedDistance n = Normalize(c, p, d);
    EXPECT_EQ(n.method, WidthMethod::kUnit);
    EXPECT_EQ(n.level_width, 1.0);
    EXPECT_EQ(n.normalized, d.g);
    EXPECT_NE(n.note.find("no Level 2/3 boundary"), std::string::npos) << n.note;
  }
}

TEST(Normalize, MethodNames) {
  EXPECT_EQ(ToString(WidthMethod::kAlongNormal), "along-normal");
  EXPECT_EQ(ToString(WidthMethod::kNearest), "nearest");
  EXPECT_EQ(ToString(WidthMethod::kUnit), "unit");
}

TEST(ShiftedLevel1Boundary, MarginZeroIsTheBoundaryItself) {
  for (const Chart& c : {HorizontalQuickness(), SlopedQuickness(), VerticalBandwidth()}) {
    const std::vector<ChartPoint> shifted = ShiftedLevel1Boundary(c, 0.0);
    ASSERT_EQ(shifted.size(), c.level1.points.size());
    for (std::size_t i = 0; i < shifted.size(); ++i) {
      EXPECT_EQ(shifted[i].x, c.level1.points[i].x);
      EXPECT_EQ(shifted[i].y, c.level1.points[i].y);
    }
  }
}

TEST(ShiftedLevel1Boundary, MovesEveryPointIntoLevel1ByTheMarginOfTheWidth) {
  // Horizontal quickness lines: up by 0.2 of the SI offset 1.
  const Chart h = HorizontalQuickness();
  const std::vector<ChartPoint> up = ShiftedLevel1Boundary(h, 0.2);
  ASSERT_EQ(up.size(), 2u);
  for (std::size_t i = 0; i < up.size(); ++i) {
    EXPECT_NEAR(up[i].x, h.level1.points[i].x, 1e-15);
    EXPECT_NEAR(up[i].y, h.level1.points[i].y + 0.2, 1e-14);
  }
  // Vertical bandwidth lines: right by 0.2 of the SI offset 1.
  const Chart b = VerticalBandwidth();
  const std::vector<ChartPoint> right = ShiftedLevel1Boundary(b, 0.2);
  ASSERT_EQ(right.size(), 2u);
  for (std::size_t i = 0; i < right.size(); ++i) {
    EXPECT_NEAR(right[i].x, b.level1.points[i].x + 0.2, 1e-14);
    EXPECT_NEAR(right[i].y, b.level1.points[i].y, 1e-15);
  }
  // Sloped parallel lines: every vertex, ends and the interior one alike, moves by 0.2 * width
  // along the inward unit normal, which is (1, 0.25) / hypot(1, 0.25) in scaled axes (slope
  // -0.5 * s_x / s_y = -4).
  const Chart s = SlopedQuickness();
  const std::vector<ChartPoint> moved = ShiftedLevel1Boundary(s, 0.2);
  ASSERT_EQ(moved.size(), 3u);
  const double step = 0.2 * SlopedWidth() / std::hypot(1.0, 0.25);
  for (std::size_t i = 0; i < moved.size(); ++i) {
    SCOPED_TRACE(i);
    EXPECT_NEAR(moved[i].x, s.level1.points[i].x + step * 1.0 * kSlopedSx, 1e-13);
    EXPECT_NEAR(moved[i].y, s.level1.points[i].y + step * 0.25 * kSlopedSy, 1e-13);
  }
  // The interior vertex's shifted point is at normalized -0.2 (its foot is the vertex itself).
  EXPECT_NEAR(NormalizeAt(s, moved[1]).normalized, -0.2, 1e-13);
}

TEST(ShiftedLevel1Boundary, WithoutLevel2MovesByTheMarginInScaledUnits) {
  const Chart c = HandMade(ChartKind::kQuickness, {{1, 2}, {5, 2}}, std::nullopt);
  const std::vector<ChartPoint> up = ShiftedLevel1Boundary(c, 0.5);
  ASSERT_EQ(up.size(), 2u);
  EXPECT_NEAR(up[0].y, 2.0 + 0.5 * kSy, 1e-15);
  EXPECT_NEAR(up[1].y, 2.0 + 0.5 * kSy, 1e-15);
}

TEST(ShiftedLevel1Boundary, MarginOutsideZeroToHalfThrows) {
  const Chart c = HorizontalQuickness();
  for (const double m : {-0.01, 0.51, 1.0, std::numeric_limits<double>::quiet_NaN()}) {
    SCOPED_TRACE(m);
    EXPECT_THROW(ShiftedLevel1Boundary(c, m), std::invalid_argument);
  }
  EXPECT_NO_THROW(ShiftedLevel1Boundary(c, 0.5));
}

// The ADS-33 hover charts as shipped: a point on the L2/L3 boundary normalizes to 1 (the ray from
// its foot goes through it by construction, and on these charts meets L2/L3 nowhere earlier, so
// only rounding is left: 1e-12), every L1 vertex has a usable width, and the 20 % shifted
// boundary's interior vertices are in Level 1.
TEST(Normalize, Ads33HoverChartsPutTheLevel2BoundaryAtOne) {
  const ChartSet charts =
      sessions::LoadSpecFile(std::string(ROTORHQ_SOURCE_DIR) + "/data/specs/ads33-hover.json");
  ASSERT_GE(charts.size(), 10u);
  for (const Chart& c : charts.charts()) {
    SCOPED_TRACE(c.id);
    ASSERT_TRUE(c.level2.has_value());
    const auto& l2 = c.level2->points;
    const ChartPoint mid = l2[l2.size() / 2];
    const NormalizedDistance n = NormalizeAt(c, mid);
    EXPECT_EQ(n.method, WidthMethod::kAlongNormal) << n.note;
    if (n.method == WidthMethod::kAlongNormal) {
      EXPECT_NEAR(n.normalized, 1.0, 1e-12);
    }
    for (const ChartPoint& v : c.level1.points) {
      const NormalizedDistance at = NormalizeAt(c, v);
      EXPECT_TRUE(std::isfinite(at.level_width) && at.level_width > 0.0) << at.level_width;
      EXPECT_NEAR(at.normalized, 0.0, 1e-12);
    }
    const std::vector<ChartPoint> shifted = ShiftedLevel1Boundary(c, 0.2);
    ASSERT_EQ(shifted.size(), c.level1.points.size());
    for (std::size_t i = 1; i + 1 < shifted.size(); ++i) {
      SCOPED_TRACE(i);
      EXPECT_TRUE(std::isfinite(shifted[i].x) && std::isfinite(shifted[i].y));
      EXPECT_EQ(Level(c, shifted[i]).level, 1);
    }
  }
}

}  // namespace
}  // namespace rotorhq::hq
