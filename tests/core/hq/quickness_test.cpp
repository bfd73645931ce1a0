#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "core/hq/metrics.hpp"

namespace rotorhq::hq {
namespace {

struct History {
  std::vector<double> t, att, rate;
};

// First-order rate model p' = (K u - p)/T, phi' = p, for a pulse u = 1 on [0, tp], sampled at dt.
History RatePulse(double k, double tc, double tp, double dt, double t_end) {
  History h;
  const double p_tp = k * (1.0 - std::exp(-tp / tc));
  for (int i = 0; i * dt <= t_end + 1e-12; ++i) {
    const double t = i * dt;
    double p, phi;
    if (t <= tp) {
      p = k * (1.0 - std::exp(-t / tc));
      phi = k * (t - tc * (1.0 - std::exp(-t / tc)));
    } else {
      p = p_tp * std::exp(-(t - tp) / tc);
      phi = k * tp - p_tp * tc * std::exp(-(t - tp) / tc);
    }
    h.t.push_back(t);
    h.att.push_back(phi);
    h.rate.push_back(p);
  }
  return h;
}

TEST(Quickness, FirstOrderRateModelPulseMatchesClosedForm) {
  // rate_pk = K (1 - e^(-tp/T)) at the pulse release (a corner: must not be "refined");
  // delta_pk = final attitude = K tp - p(tp) T e^(-(t_end - tp)/T); no overshoot, delta_min =
  // delta_pk.
  const double k = 0.8, tc = 0.4, tp = 0.5, dt = 0.01, t_end = 8.0;
  const History h = RatePulse(k, tc, tp, dt, t_end);
  const auto r = ComputeQuickness(h.t, h.att, h.rate);
  const double rate_pk = k * (1.0 - std::exp(-tp / tc));
  const double delta_pk = k * tp - rate_pk * tc * std::exp(-(t_end - tp) / tc);
  EXPECT_NEAR(r.rate_pk_rad_s, rate_pk, 1e-12);
  EXPECT_NEAR(r.t_rate_pk_s, tp, 1e-12);
  EXPECT_NEAR(r.delta_pk_rad, delta_pk, 1e-12);
  EXPECT_NEAR(r.delta_min_rad, delta_pk, 1e-12);
  EXPECT_FALSE(r.overshoot);
  ASSERT_TRUE(r.quickness_per_s);
  EXPECT_NEAR(*r.quickness_per_s, rate_pk / delta_pk, 1e-12);
  // In the long-record limit: (1 - e^(-tp/T)) / tp.
  EXPECT_NEAR(*r.quickness_per_s, (1.0 - std::exp(-tp / tc)) / tp, 1e-6);
  EXPECT_EQ(r.direction, 1);
}

// Second-order attitude step response with overshoot, sampled from the closed form.
History SecondOrderStep(double wn, double zeta, double amp, double dt, double t_end) {
  History h;
  const double wd = wn * std::sqrt(1 - zeta * zeta);
  for (int i = 0; i * dt <= t_end + 1e-12; ++i) {
    const double t = i * dt;
    const double e = std::exp(-zeta * wn * t);
    h.t.push_back(t);
    h.att.push_back(
        amp * (1 - e * (std::cos(wd * t) + zeta / std::sqrt(1 - zeta * zeta) * std::sin(wd * t))));
    h.rate.push_back(amp * wn / std::sqrt(1 - zeta * zeta) * e * std::sin(wd * t));
  }
  return h;
}

struct SecondOrderTruth {
  double delta_pk, delta_min, rate_pk, t_pk, t_min;
};

SecondOrderTruth Truth(double wn, double zeta, double amp) {
  const double r = std::sqrt(1 - zeta * zeta), wd = wn * r;
  const double tr = std::atan(r / zeta) / wd;
  return {amp * (1 + std::exp(-zeta * std::acos(-1.0) / r)),
          amp * (1 - std::exp(-2 * zeta * std::acos(-1.0) / r)),
          amp * wn * std::exp(-zeta * wn * tr), std::acos(-1.0) / wd, 2 * std::acos(-1.0) / wd};
}

// A peak inside the record followed by a monotone droop (no valley): delta_min = delta_pk at the
// peak's time, not the attitude at the end of the record.
TEST(Quickness, InteriorPeakWithoutValleyTakesDeltaMinAtThePeak) {
  std::vector<double> t, att, rate;
  const double dt = 0.01;
  for (int i = 0; i <= 400; ++i) {
    const double ti = i * dt;
    // Rises as 1 - cos up to 0.2 rad at t = 1 s, then droops monotonically to 0.15 rad.
    const double a = ti <= 1.0 ? 0.1 * (1.0 - std::cos(std::numbers::pi * ti))
                               : 0.15 + 0.05 * std::exp(-(ti - 1.0));
    const double r = ti <= 1.0 ? 0.1 * std::numbers::pi * std::sin(std::numbers::pi * ti)
                               : -0.05 * std::exp(-(ti - 1.0));
    t.push_back(ti);
    att.push_back(a);
    rate.push_back(r);
  }
  const auto q = ComputeQuickness(t, att, rate);
  EXPECT_NEAR(q.delta_pk_rad, 0.2, 1e-6);
  EXPECT_NEAR(q.t_pk_s, 1.0, 0.011);
  EXPECT_FALSE(q.overshoot);
  EXPECT_DOUBLE_EQ(q.delta_min_rad, q.delta_pk_rad);
  EXPECT_DOUBLE_EQ(q.t_min_s, q.t_pk_s);
  EXPECT_GT(q.delta_min_rad, att.back() + 0.04);  // not the final attitude
}

TEST(Quickness, OvershootingSecondOrderResponse) {
  const double wn = 4.0, zeta = 0.35, amp = 0.3, dt = 0.01;
  const History h = SecondOrderStep(wn, zeta, amp, dt, 6.0);
  const auto r = ComputeQuickness(h.t, h.att, h.rate);
  const SecondOrderTruth truth = Truth(wn, zeta, amp);
  // Parabolic refinement: errors O(dt^3), far below those of picking the nearest sample (~1e-4).
  EXPECT_NEAR(r.delta_pk_rad, truth.delta_pk, 1e-6 * amp);
  EXPECT_NEAR(r.delta_min_rad, truth.delta_min, 1e-6 * amp);
  EXPECT_NEAR(r.rate_pk_rad_s, truth.rate_pk, 1e-5 * truth.rate_pk);  // nearest sample: 2e-4
  EXPECT_NEAR(r.t_pk_s, truth.t_pk, 1e-3);
  EXPECT_NEAR(r.t_min_s, truth.t_min, 1e-3);
  EXPECT_TRUE(r.overshoot);
  EXPECT_NEAR(*r.quickness_per_s, truth.rate_pk / truth.delta_pk, 1e-5);
}

TEST(Quickness, NegativeStepIsSymmetric) {
  const History h = SecondOrderStep(4.0, 0.35, 0.3, 0.01, 6.0);
  History neg = h;
  for (double& x : neg.att) x = -x + 0.1;  // also a non-zero trim attitude
  for (double& x : neg.rate) x = -x;
  const auto pos = ComputeQuickness(h.t, h.att, h.rate);
  const auto r = ComputeQuickness(neg.t, neg.att, neg.rate);
  EXPECT_EQ(r.direction, -1);
  EXPECT_NEAR(r.delta_pk_rad, pos.delta_pk_rad, 1e-14);
  EXPECT_NEAR(r.delta_min_rad, pos.delta_min_rad, 1e-14);
  EXPECT_NEAR(r.rate_pk_rad_s, pos.rate_pk_rad_s, 1e-14);
  EXPECT_NEAR(*r.quickness_per_s, *pos.quickness_per_s, 1e-12);
}

TEST(Quickness, SmoothInTheResponseParameters) {
  // d(quickness)/d(wn) by central differences agrees with the closed form's derivative (a
  // sample-picking peak would make this derivative jump).
  auto q = [](double wn) {
    const History h = SecondOrderStep(wn, 0.35, 0.3, 0.01, 6.0);
    return *ComputeQuickness(h.t, h.att, h.rate).quickness_per_s;
  };
  auto q_true = [](double wn) {
    const SecondOrderTruth t = Truth(wn, 0.35, 0.3);
    return t.rate_pk / t.delta_pk;
  };
  const double wn = 4.0, h = 1e-4;
  const double fd = (q(wn + h) - q(wn - h)) / (2 * h);
  const double exact = (q_true(wn + h) - q_true(wn - h)) / (2 * h);
  EXPECT_NEAR(fd, exact, 1e-3 * std::abs(exact));
}

TEST(Quickness, LinearStepOfAFirstOrderAttitudeModel) {
  // phi/u = K / (T s + 1), step of A: rate_pk = K A / T at 0+, delta_pk = K A (1 - e^(-t_end/T)).
  LinearModel m;
  const double k = 0.5, tc = 0.3, amp = 0.4, t_end = 3.0;
  m.A = Eigen::MatrixXd::Constant(1, 1, -1.0 / tc);
  m.B = Eigen::MatrixXd::Constant(1, 1, k / tc);
  m.C = Eigen::MatrixXd::Constant(1, 1, 1.0);
  m.D = Eigen::MatrixXd::Zero(1, 1);
  const auto r = LinearStepQuickness(m, 0, 0, amp, t_end, 0.01);
  EXPECT_NEAR(r.rate_pk_rad_s, k * amp / tc, 1e-12);
  EXPECT_NEAR(r.delta_pk_rad, k * amp * (1 - std::exp(-t_end / tc)), 1e-12);
  EXPECT_NEAR(*r.quickness_per_s, 1.0 / (tc * (1 - std::exp(-t_end / tc))), 1e-10);
  EXPECT_FALSE(r.overshoot);
  const auto neg = LinearStepQuickness(m, 0, 0, -amp, t_end, 0.01);
  EXPECT_EQ(neg.direction, -1);
  EXPECT_NEAR(*neg.quickness_per_s, *r.quickness_per_s, 1e-12);
}

TEST(Quickness, LinearStepOfASecondOrderModelMatchesTheClosedForm) {
  const double wn = 4.0, zeta = 0.35, amp = 0.3;
  LinearModel m;
  m.A = (Eigen::MatrixXd(2, 2) << 0, 1, -wn * wn, -2 * zeta * wn).finished();
  m.B = (Eigen::MatrixXd(2, 1) << 0, wn * wn).finished();
  m.C = (Eigen::MatrixXd(1, 2) << 1, 0).finished();
  m.D = Eigen::MatrixXd::Zero(1, 1);
  const auto r = LinearStepQuickness(m, 0, 0, amp, 6.0, 0.005);
  const SecondOrderTruth truth = Truth(wn, zeta, amp);
  EXPECT_NEAR(r.delta_pk_rad, truth.delta_pk, 1e-7);
  EXPECT_NEAR(r.delta_min_rad, truth.delta_min, 1e-7);
  EXPECT_NEAR(r.rate_pk_rad_s, truth.rate_pk, 1e-6);
}

TEST(Quickness, UndefinedAndMalformed) {
  const std::vector<double> t = {0, 1, 2}, z = {0, 0, 0};
  const auto r = ComputeQuickness(t, z, z);
  EXPECT_FALSE(r.quickness_per_s);
  ASSERT_FALSE(r.notes.empty());
  EXPECT_THROW(ComputeQuickness(t, {0, 1}, z), std::invalid_argument);
  EXPECT_THROW(ComputeQuickness({0, 0, 1}, z, z), std::invalid_argument);
  EXPECT_THROW(ComputeQuickness({0, 1}, {0, 1}, {0, 1}), std::invalid_argument);
}

}  // namespace
}  // namespace rotorhq::hq
