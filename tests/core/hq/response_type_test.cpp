#include "core/hq/response_type.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace rotorhq::hq {
namespace {

// Two first-order lags of the command (y1 with time constant tau, y2 with T) and the command itself
// as output 2 (D = 1: the command model is ideal, so the commanded attitude is 1 from 0+).
LinearModel Lags(double tau, double t, Eigen::RowVector2d attitude_row) {
  LinearModel m;
  m.A = (Eigen::MatrixXd(2, 2) << -1.0 / tau, 0.0, 0.0, -1.0 / t).finished();
  m.B = (Eigen::MatrixXd(2, 1) << 1.0 / tau, 1.0 / t).finished();
  m.C = Eigen::MatrixXd::Zero(2, 2);
  m.C.row(0) = attitude_row;
  m.D = (Eigen::MatrixXd(2, 1) << 0.0, 1.0).finished();
  return m;
}

// A known ACAH response: phi = 1 - e^(-t/T). It reaches 90 % at T ln 10 and then only approaches
// the command: it holds, its lowest ratio after reaching the band is its value at the end of the
// window.
TEST(AttitudeHold, AKnownAttitudeCommandResponseHolds) {
  const double t = 0.3;
  const AttitudeHoldResult r = CheckAttitudeHold(Lags(10.0, t, {0.0, 1.0}), 0, 0, 1);
  ASSERT_TRUE(r.t_reach_s);
  EXPECT_NEAR(*r.t_reach_s, t * std::log(10.0), 1e-12);
  const double end = 1.0 - std::exp(-(*r.t_reach_s + 6.0) / t);
  EXPECT_NEAR(r.end_ratio, end, 1e-12);
  EXPECT_NEAR(r.min_ratio, end, 1e-12);
  EXPECT_NEAR(r.max_ratio, end, 1e-12);
  EXPECT_TRUE(r.holds) << r.summary;
  EXPECT_NEAR(r.margin, (0.9 - end) / 0.1, 1e-10);
}

// A known washout: phi = e^(-t/tau) - e^(-t/T) rises to nearly the command and decays back with the
// washout time constant tau = 10 s: 6 s after reaching 90 % it is at about 55 %. Not ACAH, and the
// margin says by how much (in units of the 10 % tolerance).
TEST(AttitudeHold, AKnownWashoutDoesNotHold) {
  const double tau = 10.0, t = 0.05;
  const AttitudeHoldResult r = CheckAttitudeHold(Lags(tau, t, {-1.0, 1.0}), 0, 0, 1);
  ASSERT_TRUE(r.t_reach_s);
  auto phi = [&](double s) { return std::exp(-s / tau) - std::exp(-s / t); };
  EXPECT_NEAR(phi(*r.t_reach_s), 0.9, 1e-12);
  const double end = phi(*r.t_reach_s + 6.0);
  EXPECT_NEAR(r.end_ratio, end, 1e-12);
  EXPECT_NEAR(r.min_ratio, end, 1e-12);
  // Its peak: where t e^(-s/tau)... d/ds = 0 at s* = ln(tau/T) tau T / (tau - T).
  const double s_pk = std::log(tau / t) * tau * t / (tau - t);
  EXPECT_NEAR(r.max_ratio, phi(s_pk), 1e-12);
  EXPECT_FALSE(r.holds) << r.summary;
  EXPECT_NEAR(r.margin, (0.9 - end) / 0.1, 1e-10);
  EXPECT_GT(r.margin, 3.0);
  EXPECT_NE(r.summary.find("does not hold"), std::string::npos);
}

// An overshoot above 110 % fails as well, measured at its exactly located peak.
TEST(AttitudeHold, AnOvershootBeyondTheBandFails) {
  // phi = 1 + 0.3 e^(-t/tau)... built as 1.3 y2 - 0.3 y1 with y = lags of the command.
  const AttitudeHoldResult r = CheckAttitudeHold(Lags(2.0, 0.1, {-0.3, 1.3}), 0, 0, 1);
  ASSERT_TRUE(r.t_reach_s);
  EXPECT_GT(r.max_ratio, 1.1);
  EXPECT_FALSE(r.holds);
  EXPECT_NEAR(r.margin, (r.max_ratio - 1.1) / 0.1, 1e-12);
}

TEST(AttitudeHold, NeverReachingIsAFailureWithAReason) {
  const AttitudeHoldResult r = CheckAttitudeHold(Lags(10.0, 0.3, {0.5, 0.0}), 0, 0, 1);
  EXPECT_FALSE(r.t_reach_s);
  EXPECT_FALSE(r.holds);
  EXPECT_EQ(r.margin, 1.0);
  EXPECT_NE(r.summary.find("never reaches"), std::string::npos);
  EXPECT_THROW(CheckAttitudeHold(Lags(10.0, 0.3, {0.5, 0.0}), 1, 0, 1), std::invalid_argument);
  AttitudeHoldOptions bad;
  bad.tolerance_fraction = 0.0;
  EXPECT_THROW(CheckAttitudeHold(Lags(10.0, 0.3, {0.5, 0.0}), 0, 0, 1, bad), std::invalid_argument);
}

}  // namespace
}  // namespace rotorhq::hq
