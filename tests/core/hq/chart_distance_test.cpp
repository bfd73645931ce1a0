#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "core/hq/chart.hpp"
#include "core/hq/chart_set.hpp"
#include "core/hq/distance.hpp"
#include "tests/core/support/plain_axis.hpp"

namespace rotorhq::hq {
namespace {

using testing::PlainAxis;

// Quickness-style boundary y = f(x): (1,3) -> (3,1) -> (5,1), cap above (1,3).
Chart HandMadeQuickness(double sx = 1.0, double sy = 1.0) {
  Chart c;
  c.id = "test-quickness";
  c.kind = ChartKind::kQuickness;
  c.x = PlainAxis("x", sx);
  c.y = PlainAxis("y", sy);
  c.level1.points = {{1, 3}, {3, 1}, {5, 1}};
  c.level1.provenance = Provenance::kB;
  return c;
}

// The foot of the perpendicular on `element` at (x, y), |distance| and side alpha, to rounding.
void ExpectFoot(const BoundaryDistance& r, FootElement element, double x, double y, double distance,
                int alpha) {
  EXPECT_EQ(r.element, element);
  EXPECT_NEAR(r.foot.x, x, 1e-15);
  EXPECT_NEAR(r.foot.y, y, 1e-15);
  EXPECT_NEAR(r.distance, distance, 1e-15);
  EXPECT_EQ(r.alpha, alpha);
}

TEST(SignedDistance, PerpendicularToASegmentInterior) {
  const Chart c = HandMadeQuickness();
  const auto above = SignedDistance(c, {3, 3});
  EXPECT_EQ(above.element, FootElement::kSegmentInterior);
  EXPECT_EQ(above.index, 0);
  EXPECT_NEAR(above.foot.x, 2.0, 1e-15);
  EXPECT_NEAR(above.foot.y, 2.0, 1e-15);
  EXPECT_NEAR(above.distance, std::sqrt(2.0), 1e-15);
  EXPECT_EQ(above.alpha, -1);
  EXPECT_NEAR(above.g, -std::sqrt(2.0), 1e-15);
  EXPECT_NEAR(above.dD_dx, std::sqrt(0.5), 1e-15);
  EXPECT_NEAR(above.dD_dy, std::sqrt(0.5), 1e-15);
  EXPECT_NEAR(above.dg_dx, -std::sqrt(0.5), 1e-15);  // g grows towards the worse side (down-left)
  EXPECT_NEAR(above.dg_dy, -std::sqrt(0.5), 1e-15);
  EXPECT_FALSE(above.outside_domain);

  const auto below = SignedDistance(c, {1, 1});
  EXPECT_EQ(below.alpha, 1);
  EXPECT_NEAR(below.g, std::sqrt(2.0), 1e-15);
  EXPECT_NEAR(below.foot.x, 2.0, 1e-15);
  EXPECT_NEAR(below.dg_dx, -std::sqrt(0.5), 1e-15);

  const auto flat = SignedDistance(c, {4, 0.25});
  EXPECT_EQ(flat.element, FootElement::kSegmentInterior);
  EXPECT_EQ(flat.index, 1);
  EXPECT_NEAR(flat.distance, 0.75, 1e-15);
}

TEST(SignedDistance, ScaledAxesGiveThePerpendicularInTheDrawnAxes) {
  // With s_x = 2, s_y = 1 the segment (1,3)-(3,1) becomes (0.5,3)-(1.5,1) in drawn axes, slope -2.
  const Chart c = HandMadeQuickness(2.0, 1.0);
  const auto r = SignedDistance(c, {3, 3});
  // In drawn axes: q = (1.5, 3); line through (0.5,3) direction (1,-2)/sqrt5: t = (1*1 + 0*-2)/5 =
  // 0.2.
  EXPECT_NEAR(r.foot.x, 2.0 * (0.5 + 0.2), 1e-14);
  EXPECT_NEAR(r.foot.y, 3.0 - 0.4, 1e-14);
  EXPECT_NEAR(r.distance, std::hypot(1.5 - 0.7, 3.0 - 2.6), 1e-14);
}

TEST(SignedDistance, BeyondEachEnd) {
  const Chart c = HandMadeQuickness();
  const auto past = SignedDistance(c, {7, 0});
  EXPECT_EQ(past.element, FootElement::kLastPoint);
  EXPECT_EQ(past.index, 2);
  EXPECT_NEAR(past.distance, std::sqrt(5.0), 1e-15);
  EXPECT_EQ(past.alpha, 1);
  EXPECT_TRUE(past.outside_domain);
  EXPECT_NE(past.reason.find("beyond"), std::string::npos);
  // Above the curve but beyond the data: outside the domain, so not better.
  const auto past_above = SignedDistance(c, {6, 3});
  EXPECT_EQ(past_above.alpha, 1);
  EXPECT_EQ(past_above.element, FootElement::kLastPoint);
  // Below and left of the first point: the first point is nearest.
  const auto first = SignedDistance(c, {0, 2});
  EXPECT_EQ(first.element, FootElement::kFirstPoint);
  EXPECT_NEAR(first.distance, std::sqrt(2.0), 1e-15);
  EXPECT_EQ(first.alpha, 1);
}

TEST(SignedDistance, InteriorVertex) {
  const Chart c = HandMadeQuickness();
  const auto r = SignedDistance(c, {2.5, 0});
  EXPECT_EQ(r.element, FootElement::kVertex);
  EXPECT_EQ(r.index, 1);
  EXPECT_NEAR(r.distance, std::hypot(0.5, 1.0), 1e-15);
}

TEST(SignedDistance, NearTheVerticalCap) {
  const Chart c = HandMadeQuickness();
  const auto left = SignedDistance(c, {0, 5});
  ExpectFoot(left, FootElement::kCap, 1.0, 5.0, 1.0, 1);
  EXPECT_TRUE(left.outside_domain);
  EXPECT_NEAR(left.dD_dx, -1.0, 1e-15);
  EXPECT_NEAR(left.dD_dy, 0.0, 1e-15);
  // Just right of the cap, high up: inside Level 1; the cap is only the domain's edge, so the
  // margin is to the curve (here its first point), not to the cap.
  const auto right = SignedDistance(c, {1.2, 10});
  EXPECT_EQ(right.element, FootElement::kFirstPoint);
  EXPECT_EQ(right.alpha, -1);
  EXPECT_NEAR(right.g, -std::hypot(0.2, 7.0), 1e-14);
  // g jumps at the cap (leaving the moderate-amplitude domain), as it does beyond the data's end.
  EXPECT_GT(SignedDistance(c, {1.0 - 1e-9, 6}).g, 0.0);
  EXPECT_LT(SignedDistance(c, {1.0 + 1e-9, 6}).g, -2.9);
}

TEST(SignedDistance, GradientMatchesFiniteDifferences) {
  const Chart c = HandMadeQuickness(2.0, 0.5);
  const double h = 1e-6;
  for (ChartPoint p : {ChartPoint{3, 3}, ChartPoint{1, 1}, ChartPoint{0, 5}, ChartPoint{1.3, 8},
                       ChartPoint{7, 0}, ChartPoint{2.5, 0}, ChartPoint{4.2, 1.4}}) {
    const auto r = SignedDistance(c, p);
    const double dx =
        (SignedDistance(c, {p.x + h, p.y}).distance - SignedDistance(c, {p.x - h, p.y}).distance) /
        (2 * h);
    const double dy =
        (SignedDistance(c, {p.x, p.y + h}).distance - SignedDistance(c, {p.x, p.y - h}).distance) /
        (2 * h);
    EXPECT_NEAR(r.dD_dx, dx, 1e-7) << p.x << "," << p.y;
    EXPECT_NEAR(r.dD_dy, dy, 1e-7) << p.x << "," << p.y;
    const double gx =
        (SignedDistance(c, {p.x + h, p.y}).g - SignedDistance(c, {p.x - h, p.y}).g) / (2 * h);
    EXPECT_NEAR(r.dg_dx, gx, 1e-7) << p.x << "," << p.y;
  }
}

TEST(SignedDistance, ContinuousAcrossTheCurveWithTheNormalAsGradient) {
  const Chart c = HandMadeQuickness();
  const double e = 1e-8;
  const ChartPoint on{2.0, 2.0};
  const auto above = SignedDistance(c, {on.x + e, on.y + e});
  const auto below = SignedDistance(c, {on.x - e, on.y - e});
  EXPECT_LT(above.g, 0.0);
  EXPECT_GT(below.g, 0.0);
  EXPECT_NEAR(above.g, below.g, 4 * e);
  EXPECT_NEAR(above.dg_dx, below.dg_dx, 1e-6);
  const auto exactly = SignedDistance(c, on);
  EXPECT_EQ(exactly.distance, 0.0);
  EXPECT_EQ(exactly.alpha, -1);  // on the curve counts as Level 1 (g = 0 is feasible)
  EXPECT_NEAR(exactly.dg_dx, -std::sqrt(0.5), 1e-12);
  EXPECT_NEAR(exactly.dg_dy, -std::sqrt(0.5), 1e-12);
}

Chart HandMadeBandwidth() {
  Chart c;
  c.id = "test-bandwidth";
  c.kind = ChartKind::kBandwidth;
  c.x = PlainAxis("omega_bw", 1.0);
  c.y = PlainAxis("tau_p", 0.1);
  c.level1.points = {{2, 0}, {2, 0.12}, {3, 0.3}};
  c.level2 = Boundary{{{1, 0}, {1, 0.12}, {2, 0.4}}, Provenance::kC, "test"};
  return c;
}

TEST(SignedDistance, BandwidthChartIsRightOfTheCurve) {
  const Chart c = HandMadeBandwidth();
  const auto left = SignedDistance(c, {1.5, 0.06});
  ExpectFoot(left, FootElement::kSegmentInterior, 2.0, 0.06, 0.5, 1);
  EXPECT_NEAR(left.dg_dx, -1.0, 1e-15);  // moving left is worse
  const auto right = SignedDistance(c, {2.5, 0.06});
  EXPECT_EQ(right.alpha, -1);
  EXPECT_NEAR(right.g, -0.5, 1e-15);
  const auto above = SignedDistance(c, {4.0, 0.35});
  EXPECT_TRUE(above.outside_domain);
  EXPECT_EQ(above.element, FootElement::kLastPoint);
  EXPECT_EQ(above.alpha, 1);
  EXPECT_EQ(Level(c, {2.5, 0.06}).level, 1);
  EXPECT_EQ(Level(c, {1.5, 0.06}).level, 2);
  EXPECT_EQ(Level(c, {0.5, 0.06}).level, 3);
  EXPECT_EQ(Level(c, {2.5, 0.35}).level, 2);  // beyond L1/L2 data, still inside L2/L3's range
  EXPECT_TRUE(Level(c, {2.5, 0.35}).outside_domain);
  EXPECT_TRUE(c.provisional());
  EXPECT_EQ(c.provenance(), Provenance::kC);
}

// A negative phase delay (phase back above -180 deg at twice omega_180) lies below the first
// tabulated tau_p: the boundary's vertical part continues downwards, so the point is placed, not
// "outside".
TEST(SignedDistance, BandwidthBoundaryContinuesBelowItsFirstPoint) {
  const Chart c = HandMadeBandwidth();
  const double x0 = c.level1.points.front().x, y0 = c.level1.points.front().y;
  const auto right = SignedDistance(c, {x0 + 0.7, y0 - 0.05});
  EXPECT_FALSE(right.outside_domain);
  EXPECT_EQ(right.alpha, -1);
  EXPECT_EQ(right.element, FootElement::kCap);
  EXPECT_NEAR(right.distance, 0.7, 1e-12);
  EXPECT_NEAR(right.foot.x, x0, 1e-12);
  EXPECT_NEAR(right.foot.y, y0 - 0.05, 1e-12);
  EXPECT_NEAR(right.dg_dx, -1.0, 1e-12);
  const auto left = SignedDistance(c, {x0 - 0.3, y0 - 0.05});
  EXPECT_EQ(left.alpha, 1);
  EXPECT_NEAR(left.g, 0.3, 1e-12);
  EXPECT_EQ(Level(c, {x0 + 0.7, y0 - 0.05}).level, 1);
  // Continuous with the curve just above the first point.
  const auto just_above = SignedDistance(c, {x0 + 0.7, y0 + 1e-9});
  EXPECT_NEAR(just_above.g, right.g, 1e-6);
}

TEST(Level, QuicknessLevelsAndDomain) {
  Chart c = HandMadeQuickness();
  EXPECT_EQ(Level(c, {2, 2.5}).level, 1);
  EXPECT_EQ(Level(c, {2, 2.0}).level, 1);  // on the boundary
  const auto no_l2 = Level(c, {2, 1.0});
  EXPECT_EQ(no_l2.level, 2);
  EXPECT_NE(no_l2.reason.find("no L2/L3"), std::string::npos);
  c.level2 = Boundary{{{1, 1}, {5, 0.5}}, Provenance::kC, "test"};
  EXPECT_EQ(Level(c, {2, 1.0}).level, 2);
  EXPECT_EQ(Level(c, {2, 0.5}).level, 3);
  const auto left = Level(c, {0.5, 9.0});
  EXPECT_EQ(left.level, 3);
  EXPECT_TRUE(left.outside_domain);
  EXPECT_NE(left.reason.find("cap"), std::string::npos);
}

// The yaw moderate-amplitude charts of ads33-charts.md section 2 (grade A), rebuilt here from the
// table.
Chart YawQuickness(Mte mte) {
  constexpr double kDeg = std::numbers::pi / 180.0;
  const double x[] = {10, 12, 14, 16, 18, 20, 22, 25, 28, 30, 32,
                      35, 38, 40, 42, 45, 48, 50, 52, 55, 58, 60};
  const double tat1[] = {1.75, 1.68, 1.62, 1.55, 1.48, 1.45, 1.40, 1.34, 1.28, 1.25, 1.21,
                         1.17, 1.14, 1.12, 1.10, 1.07, 1.06, 1.05, 1.03, 1.02, 1.02, 0.99};
  const double tat2[] = {0.61, 0.60, 0.58, 0.57, 0.56, 0.55, 0.53, 0.52, 0.48, 0.48, 0.48,
                         0.47, 0.45, 0.45, 0.44, 0.42, 0.41, 0.41, 0.40, 0.38, 0.37, 0.37};
  const double oth1[] = {1.37, 1.31, 1.23, 1.16, 1.09, 0.99, 0.93, 0.84, 0.75, 0.69, 0.65,
                         0.60, 0.55, 0.53, 0.48, 0.47, 0.44, 0.42, 0.40, 0.37, 0.36, 0.35};
  const double oth2[] = {0.42, 0.41, 0.39, 0.37, 0.36, 0.34, 0.33, 0.30, 0.28, 0.26, 0.24,
                         0.24, 0.22, 0.21, 0.20, 0.20, 0.18, 0.18, 0.17, 0.16, 0.16, 0.16};
  Chart c;
  c.id = mte == Mte::kAllOther ? "yaw-quickness-other" : "yaw-quickness-tat";
  c.axis = Axis::kYaw;
  c.kind = ChartKind::kQuickness;
  c.mte = mte;
  c.x = {"delta_psi_min", "rad", "deg", 1.0 / kDeg, 0.0, 60 * kDeg, 60 * kDeg};
  c.y = {"r_pk/delta_psi_pk", "1/s", "1/s", 1.0, 0.0, 2.0, 2.0};
  Boundary b1, b2;
  for (int i = 0; i < 22; ++i) {
    b1.points.push_back({x[i] * kDeg, mte == Mte::kAllOther ? oth1[i] : tat1[i]});
    b2.points.push_back({x[i] * kDeg, mte == Mte::kAllOther ? oth2[i] : tat2[i]});
  }
  c.level1 = b1;
  c.level2 = b2;
  return c;
}

TEST(Level, YawWorkedExampleOfTheReference) {
  // Section 5: delta_psi_pk = 30.31 deg, delta_psi_min = 30 deg, r_pk = 35.2 deg/s.
  constexpr double kDeg = std::numbers::pi / 180.0;
  const double quickness = (35.2 * kDeg) / (30.31 * kDeg);
  EXPECT_NEAR(quickness, 1.16, 0.005);
  const ChartPoint p{30.0 * kDeg, quickness};
  const Chart other = YawQuickness(Mte::kAllOther);
  const Chart tat = YawQuickness(Mte::kTargetAcquisitionAndTracking);
  ValidateChart(other);
  ValidateChart(tat);
  EXPECT_EQ(Level(other, p).level, 1);
  EXPECT_EQ(Level(tat, p).level, 2);
  EXPECT_NEAR(*BoundaryValueAt(other, other.level1, p.x), 0.69, 1e-12);
  EXPECT_NEAR(*BoundaryValueAt(tat, tat.level1, p.x), 1.25, 1e-12);
  EXPECT_LT(SignedDistance(other, p).g, 0.0);
  EXPECT_GT(SignedDistance(tat, p).g, 0.0);
}

TEST(ValidateChart, ReportsTheFirstProblemWithFieldAndIndex) {
  Chart c = HandMadeQuickness();
  EXPECT_NO_THROW(ValidateChart(c));
  auto expect_error = [](const Chart& bad, const char* field, int index) {
    try {
      ValidateChart(bad);
      ADD_FAILURE() << "no error for " << field;
    } catch (const ChartError& e) {
      EXPECT_EQ(e.field, field) << e.what();
      EXPECT_EQ(e.point_index, index) << e.what();
      EXPECT_EQ(std::string(e.what()).back(), '.');
    }
  };
  Chart non_monotonic = c;
  non_monotonic.level1.points[2].x = 3.0;
  expect_error(non_monotonic, "level1", 2);
  Chart nan = c;
  nan.level1.points[1].y = std::nan("");
  expect_error(nan, "level1", 1);
  Chart one_point = c;
  one_point.level1.points.resize(1);
  expect_error(one_point, "level1", -1);
  Chart bad_scale = c;
  bad_scale.y.distance_scale = 0.0;
  expect_error(bad_scale, "y", -1);
  Chart crossing = c;
  crossing.level2 = Boundary{{{1, 1}, {4, 2}}, Provenance::kC, ""};  // above L1/L2 at x = 4
  expect_error(crossing, "level2", 1);
}

TEST(ChartSet, SameIdReplaces) {
  ChartSet set;
  set.AddOrReplace(HandMadeQuickness());
  set.AddOrReplace(HandMadeBandwidth());
  Chart changed = HandMadeQuickness();
  changed.title = "changed";
  set.AddOrReplace(changed);
  EXPECT_EQ(set.size(), 2u);
  EXPECT_EQ(set.Get("test-quickness").title, "changed");
  EXPECT_EQ(set.charts()[0].id, "test-quickness");  // replaced in place
  EXPECT_EQ(set.Find("nope"), nullptr);
  EXPECT_THROW(set.Get("nope"), std::invalid_argument);
  Chart invalid = HandMadeQuickness();
  invalid.level1.points.clear();
  EXPECT_THROW(set.AddOrReplace(invalid), ChartError);
}

}  // namespace
}  // namespace rotorhq::hq
