#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "core/analysis/cvode_integrator.hpp"

namespace rotorhq {
namespace {

using Vec = Eigen::Ref<const Eigen::VectorXd>;
using Mat = Eigen::Ref<const Eigen::MatrixXd>;

CvodeOptions TightOptions(int n) {
  CvodeOptions o;
  o.relative_tolerance = 1e-9;
  o.absolute_tolerance = Eigen::VectorXd::Constant(n, 1e-12);
  return o;
}

// Relative error with a floor of 1 on the scale, for values that pass through zero.
void ExpectClose(double actual, double expected, double relative, const char* what, double t) {
  EXPECT_NEAR(actual, expected, relative * std::max(1.0, std::abs(expected)))
      << what << " at t = " << t;
}

// y' = -p1 y + p2, y(0) = y0: y = p2/p1 + (y0 - p2/p1) exp(-p1 t).
struct FirstOrder {
  double p1 = 0.7, p2 = 1.3, y0 = 2.0;
  double Y(double t) const { return p2 / p1 + (y0 - p2 / p1) * std::exp(-p1 * t); }
  double DyDp1(double t) const {
    const double e = std::exp(-p1 * t);
    return p2 / (p1 * p1) * (e - 1.0) - (y0 - p2 / p1) * t * e;
  }
  double DyDp2(double t) const { return (1.0 - std::exp(-p1 * t)) / p1; }
  CvodeIntegrator::Rhs Rhs() const {
    return [this](double, const Vec& y, Eigen::Ref<Eigen::VectorXd> d) {
      d[0] = -p1 * y[0] + p2;
      return 0;
    };
  }
  CvodeIntegrator::SensitivityRhs SensitivityRhs() const {
    return [this](double, const Vec& y, const Vec&, const Mat& S, Eigen::Ref<Eigen::MatrixXd> Sd) {
      Sd(0, 0) = -p1 * S(0, 0) - y[0];  // df/dy S + df/dp1
      Sd(0, 1) = -p1 * S(0, 1) + 1.0;   // df/dy S + df/dp2
      return 0;
    };
  }
};

// x'' = -k x as (x, v), x(0) = 1, v(0) = 0: x = cos(w t), v = -w sin(w t), w = sqrt(k), so
// dx/dk = -t sin(w t) / (2 w) and dv/dk = -(sin(w t) + w t cos(w t)) / (2 w).
struct Oscillator {
  double k = 4.0;
  double W() const { return std::sqrt(k); }
  Eigen::Vector2d Y(double t) const { return {std::cos(W() * t), -W() * std::sin(W() * t)}; }
  Eigen::Vector2d DyDk(double t) const {
    const double w = W();
    return {-t * std::sin(w * t) / (2 * w), -(std::sin(w * t) + w * t * std::cos(w * t)) / (2 * w)};
  }
  CvodeIntegrator::Rhs Rhs() const {
    return [this](double, const Vec& y, Eigen::Ref<Eigen::VectorXd> d) {
      d[0] = y[1];
      d[1] = -k * y[0];
      return 0;
    };
  }
  CvodeIntegrator::SensitivityRhs SensitivityRhs() const {
    return [this](double, const Vec& y, const Vec&, const Mat& S, Eigen::Ref<Eigen::MatrixXd> Sd) {
      Sd(0, 0) = S(1, 0);
      Sd(1, 0) = -k * S(0, 0) - y[0];  // df/dk = (0, -x)
      return 0;
    };
  }
  void ExpectMatches(CvodeIntegrator& integ, const Eigen::VectorXd& y, double tol) const {
    const double t = integ.TimeReached();
    Eigen::MatrixXd S;
    ASSERT_TRUE(integ.Sensitivities(S)) << integ.LastError();
    ASSERT_EQ(S.rows(), 2);
    ASSERT_EQ(S.cols(), 1);
    ExpectClose(y[0], Y(t)[0], tol, "x", t);
    ExpectClose(y[1], Y(t)[1], tol, "v", t);
    ExpectClose(S(0, 0), DyDk(t)[0], tol, "dx/dk", t);
    ExpectClose(S(1, 0), DyDk(t)[1], tol, "dv/dk", t);
  }
};

}  // namespace

TEST(CvodeSensitivity, FirstOrderSystemMatchesTheClosedFormParameterDerivatives) {
  const FirstOrder sys;
  CvodeIntegrator integ(sys.Rhs(), 0.0, Eigen::VectorXd::Constant(1, sys.y0), TightOptions(1));
  integ.EnableSensitivities(sys.SensitivityRhs(), Eigen::MatrixXd::Zero(1, 2),
                            Eigen::MatrixXd::Constant(1, 2, 1e-12));
  ASSERT_TRUE(integ.SensitivitiesEnabled());
  Eigen::VectorXd y;
  Eigen::MatrixXd S;
  for (double t : {0.25, 0.5, 1.0, 2.0, 5.0, 10.0}) {
    ASSERT_TRUE(integ.AdvanceTo(t, y)) << integ.LastError();
    ASSERT_TRUE(integ.Sensitivities(S)) << integ.LastError();
    EXPECT_NEAR(y[0], sys.Y(t), 1e-6 * std::abs(sys.Y(t))) << t;
    EXPECT_NEAR(S(0, 0), sys.DyDp1(t), 1e-6 * std::abs(sys.DyDp1(t))) << t;
    EXPECT_NEAR(S(0, 1), sys.DyDp2(t), 1e-6 * std::abs(sys.DyDp2(t))) << t;
  }
  const CvodeStats stats = integ.Stats();
  EXPECT_GT(stats.sensitivity_rhs_evaluations, 0);
  EXPECT_GE(stats.sensitivity_error_test_failures, 0);
}

TEST(CvodeSensitivity, BeforeAnyStepTheSensitivitiesAreTheInitialOnes) {
  const FirstOrder sys;
  CvodeIntegrator integ(sys.Rhs(), 0.0, Eigen::VectorXd::Constant(1, sys.y0), TightOptions(1));
  Eigen::MatrixXd S0(1, 2);
  S0 << 0.25, -0.5;
  integ.EnableSensitivities(sys.SensitivityRhs(), S0, Eigen::MatrixXd::Constant(1, 2, 1e-12));
  Eigen::MatrixXd S;
  ASSERT_TRUE(integ.Sensitivities(S)) << integ.LastError();
  EXPECT_EQ(S, S0);
}

// Enabled after some steps, the sensitivities start at the time reached: for y' = -p y with
// S(1) = 0, y = y1 exp(-p (t - 1)) and dy/dp = -(t - 1) y.
TEST(CvodeSensitivity, EnabledMidRunTheyStartAtTheTimeReached) {
  const double p = 0.9;
  CvodeIntegrator::Rhs rhs = [&](double, const Vec& y, Eigen::Ref<Eigen::VectorXd> d) {
    d[0] = -p * y[0];
    return 0;
  };
  CvodeIntegrator integ(rhs, 0.0, Eigen::VectorXd::Constant(1, 1.0), TightOptions(1));
  Eigen::VectorXd y;
  ASSERT_TRUE(integ.AdvanceTo(1.0, y)) << integ.LastError();
  const double y1 = y[0];
  EXPECT_NEAR(y1, std::exp(-p), 1e-8);
  integ.EnableSensitivities(
      [&](double, const Vec& yv, const Vec&, const Mat& S, Eigen::Ref<Eigen::MatrixXd> Sd) {
        Sd(0, 0) = -p * S(0, 0) - yv[0];
        return 0;
      },
      Eigen::MatrixXd::Zero(1, 1), Eigen::MatrixXd::Constant(1, 1, 1e-12));
  Eigen::MatrixXd S;
  for (double t : {1.5, 2.0, 4.0}) {
    ASSERT_TRUE(integ.AdvanceTo(t, y)) << integ.LastError();
    ASSERT_TRUE(integ.Sensitivities(S)) << integ.LastError();
    const double exact = -(t - 1.0) * y1 * std::exp(-p * (t - 1.0));
    EXPECT_NEAR(S(0, 0), exact, 1e-6 * std::abs(exact)) << t;
  }
}

TEST(CvodeSensitivity, OscillatorMatchesTheDerivativeOfItsClosedForm) {
  const Oscillator sys;
  CvodeIntegrator integ(sys.Rhs(), 0.0, sys.Y(0.0), TightOptions(2));
  integ.EnableSensitivities(sys.SensitivityRhs(), Eigen::MatrixXd::Zero(2, 1),
                            Eigen::MatrixXd::Constant(2, 1, 1e-12));
  Eigen::VectorXd y;
  for (double t : {0.3, 1.0, 2.5, 4.0, 7.0}) {
    ASSERT_TRUE(integ.AdvanceTo(t, y)) << integ.LastError();
    sys.ExpectMatches(integ, y, 1e-6);
  }
}

// With a root on v = x' = 0 (at w t = n pi), AdvanceTo stops at each root; the sensitivities read
// there are those of the closed form at the root's time. A Restart(t, y) at an output time and
// one at a root keep them continuous.
TEST(CvodeSensitivityRoots, AtRootsAndAcrossRestartsTheSensitivitiesMatchTheClosedForm) {
  const Oscillator sys;
  CvodeIntegrator integ(sys.Rhs(), 0.0, sys.Y(0.0), TightOptions(2));
  integ.SetRootFunctions(1, [](double, const Vec& y, Eigen::Ref<Eigen::VectorXd> g) {
    g[0] = y[1];
    return 0;
  });
  integ.EnableSensitivities(sys.SensitivityRhs(), Eigen::MatrixXd::Zero(2, 1),
                            Eigen::MatrixXd::Constant(2, 1, 1e-12));
  Eigen::VectorXd y;
  std::vector<double> root_times;
  for (double t_out : {1.0, 2.5, 4.0, 7.0}) {
    while (true) {
      ASSERT_TRUE(integ.AdvanceTo(t_out, y)) << integ.LastError();
      sys.ExpectMatches(integ, y, 1e-6);
      if (integ.RootFound().empty()) break;
      root_times.push_back(integ.TimeReached());
      ASSERT_LT(root_times.size(), 10u);
      if (root_times.size() == 2) integ.Restart(integ.TimeReached(), y);
    }
    if (t_out == 2.5) integ.Restart(t_out, y);
  }
  // Roots at t = n pi / w for n = 1..4 (w = 2, t_end = 7).
  ASSERT_EQ(root_times.size(), 4u);
  for (std::size_t i = 0; i < root_times.size(); ++i) {
    EXPECT_NEAR(root_times[i], (i + 1) * std::numbers::pi / sys.W(), 1e-8) << i;
  }
}

// Restart(t, y, S) sets the sensitivities: restarting at t1 with the closed form's values keeps the
// solution exact, restarting with S = 0 gives the derivative of the solution started at t1.
TEST(CvodeSensitivity, RestartWithGivenSensitivitiesUsesThem) {
  const Oscillator sys;
  CvodeIntegrator integ(sys.Rhs(), 0.0, sys.Y(0.0), TightOptions(2));
  integ.EnableSensitivities(sys.SensitivityRhs(), Eigen::MatrixXd::Zero(2, 1),
                            Eigen::MatrixXd::Constant(2, 1, 1e-12));
  Eigen::VectorXd y;
  ASSERT_TRUE(integ.AdvanceTo(1.0, y)) << integ.LastError();
  integ.Restart(1.0, sys.Y(1.0), Eigen::MatrixXd(sys.DyDk(1.0)));
  for (double t : {2.0, 3.0}) {
    ASSERT_TRUE(integ.AdvanceTo(t, y)) << integ.LastError();
    sys.ExpectMatches(integ, y, 1e-6);
  }
  // From (x3, v3) at t = 3 with S = 0: x(t) = x3 cos(w s) + v3 sin(w s) / w, s = t - 3, whose
  // k-derivative at fixed (x3, v3) is dx/dk = (dw/dk) s (-x3 sin(w s) + v3 cos(w s) / w)
  // - v3 sin(w s) / w^2 (dw/dk), dw/dk = 1 / (2 w).
  const double x3 = y[0], v3 = y[1], w = sys.W();
  integ.Restart(3.0, y, Eigen::MatrixXd::Zero(2, 1));
  ASSERT_TRUE(integ.AdvanceTo(4.0, y)) << integ.LastError();
  Eigen::MatrixXd S;
  ASSERT_TRUE(integ.Sensitivities(S)) << integ.LastError();
  const double s = 1.0, dw = 1.0 / (2 * w);
  const double exact = dw * s * (-x3 * std::sin(w * s) + v3 * std::cos(w * s) / w) -
                       v3 * std::sin(w * s) / (w * w) * dw;
  EXPECT_NEAR(S(0, 0), exact, 1e-6 * std::max(1.0, std::abs(exact)));
}

// A root function that is exactly zero on an interval (here [1, 1.2), between -1 and +1) makes
// CVODE refuse to go on after the root it finds there; the integrator's recovery restarts at the
// root, and the sensitivities must restart with it. The right-hand side y' = q + p t (y(0) = 2)
// lets CVODE take long steps, so the root lies inside a step, before CVODE's internal time: there
// the sensitivities dy/dp = t^2 / 2 and dy/dq = t differ from those at the root.
TEST(CvodeSensitivityRoots, TheRecoveryRestartAtARootThatStaysZeroKeepsTheSensitivities) {
  auto g_of_t = [](double t) { return t < 1.0 ? -1.0 : (t < 1.2 ? 0.0 : 1.0); };
  const double p = 0.3, q = 0.5;
  CvodeIntegrator::Rhs rhs = [&](double t, const Vec&, Eigen::Ref<Eigen::VectorXd> d) {
    d[0] = q + p * t;
    return 0;
  };
  CvodeOptions o;
  o.relative_tolerance = 1e-8;
  o.absolute_tolerance = Eigen::VectorXd::Constant(1, 1e-10);
  CvodeIntegrator integ(rhs, 0.0, Eigen::VectorXd::Constant(1, 2.0), o);
  integ.SetRootFunctions(1, [&](double t, const Vec&, Eigen::Ref<Eigen::VectorXd> g) {
    g[0] = g_of_t(t);
    return 0;
  });
  integ.EnableSensitivities(
      [&](double t, const Vec&, const Vec&, const Mat&, Eigen::Ref<Eigen::MatrixXd> Sd) {
        Sd(0, 0) = t;
        Sd(0, 1) = 1.0;
        return 0;
      },
      Eigen::MatrixXd::Zero(1, 2), Eigen::MatrixXd::Constant(1, 2, 1e-10));
  Eigen::VectorXd y;
  Eigen::MatrixXd S;
  int roots = 0;
  auto expect_exact = [&](double t) {
    ASSERT_TRUE(integ.Sensitivities(S)) << integ.LastError();
    EXPECT_NEAR(y[0], 2.0 + q * t + p * t * t / 2, 1e-6) << t;
    EXPECT_NEAR(S(0, 0), t * t / 2, 1e-6) << t;
    EXPECT_NEAR(S(0, 1), t, 1e-6) << t;
  };
  for (double t_out : {0.5, 1.5, 2.0, 3.0}) {
    while (true) {
      ASSERT_TRUE(integ.AdvanceTo(t_out, y)) << integ.LastError();
      expect_exact(integ.TimeReached());
      if (integ.RootFound().empty()) break;
      ++roots;
      ASSERT_LT(roots, 10);
    }
  }
  EXPECT_GE(roots, 1);
}

// Van der Pol, x' = v, v' = mu (1 - x^2) v - x: the exact Jacobian changes only the Newton
// iteration, so the solution agrees with the difference-quotient one to within the tolerances.
TEST(CvodeSensitivityJacobian, AnExactJacobianGivesTheSameSolutionAsDifferenceQuotients) {
  const double mu = 5.0;
  CvodeIntegrator::Rhs rhs = [&](double, const Vec& y, Eigen::Ref<Eigen::VectorXd> d) {
    d[0] = y[1];
    d[1] = mu * (1.0 - y[0] * y[0]) * y[1] - y[0];
    return 0;
  };
  int jacobian_calls = 0;
  CvodeOptions exact = TightOptions(2);
  exact.jacobian = [&](double, const Vec& y, Eigen::Ref<Eigen::MatrixXd> J) {
    ++jacobian_calls;
    J << 0.0, 1.0, -2.0 * mu * y[0] * y[1] - 1.0, mu * (1.0 - y[0] * y[0]);
    return 0;
  };
  // The exact Jacobian takes precedence over a (here deliberately wrong) constant one.
  exact.constant_jacobian = Eigen::MatrixXd::Zero(2, 2);
  const Eigen::Vector2d y0(2.0, 0.0);
  CvodeIntegrator with(rhs, 0.0, y0, exact);
  CvodeIntegrator without(rhs, 0.0, y0, TightOptions(2));
  Eigen::VectorXd a, b;
  for (double t : {0.5, 2.0, 5.0, 10.0}) {
    ASSERT_TRUE(with.AdvanceTo(t, a)) << with.LastError();
    ASSERT_TRUE(without.AdvanceTo(t, b)) << without.LastError();
    EXPECT_NEAR(a[0], b[0], 1e-6 * std::max(1.0, std::abs(b[0]))) << t;
    EXPECT_NEAR(a[1], b[1], 1e-6 * std::max(1.0, std::abs(b[1]))) << t;
  }
  EXPECT_GT(with.Stats().jacobian_evaluations, 0);
  EXPECT_EQ(with.Stats().jacobian_evaluations, jacobian_calls);
}

TEST(CvodeSensitivityJacobian, AnExceptionInTheJacobianIsAFailureWithItsMessage) {
  CvodeIntegrator::Rhs rhs = [](double, const Vec& y, Eigen::Ref<Eigen::VectorXd> d) {
    d[0] = -y[0];
    return 0;
  };
  CvodeOptions o = TightOptions(1);
  o.jacobian = [](double, const Vec&, Eigen::Ref<Eigen::MatrixXd>) -> int {
    throw std::runtime_error("jacobian exploded");
  };
  CvodeIntegrator integ(rhs, 0.0, Eigen::VectorXd::Constant(1, 1.0), o);
  Eigen::VectorXd y;
  EXPECT_FALSE(integ.AdvanceTo(1.0, y));
  EXPECT_NE(integ.LastError().find("jacobian exploded"), std::string::npos) << integ.LastError();
}

TEST(CvodeSensitivity, AnExceptionInTheSensitivityRightHandSideIsAFailureWithItsMessage) {
  const FirstOrder sys;
  CvodeIntegrator integ(sys.Rhs(), 0.0, Eigen::VectorXd::Constant(1, sys.y0), TightOptions(1));
  integ.EnableSensitivities(
      [](double, const Vec&, const Vec&, const Mat&, Eigen::Ref<Eigen::MatrixXd>) -> int {
        throw std::runtime_error("sensitivity exploded");
      },
      Eigen::MatrixXd::Zero(1, 1), Eigen::MatrixXd::Constant(1, 1, 1e-12));
  Eigen::VectorXd y;
  EXPECT_FALSE(integ.AdvanceTo(1.0, y));
  EXPECT_NE(integ.LastError().find("sensitivity exploded"), std::string::npos) << integ.LastError();
}

TEST(CvodeSensitivity, MismatchedSizesAreRejected) {
  const FirstOrder sys;
  CvodeIntegrator integ(sys.Rhs(), 0.0, Eigen::VectorXd::Constant(1, sys.y0), TightOptions(1));
  const auto fS = sys.SensitivityRhs();
  const Eigen::MatrixXd tol = Eigen::MatrixXd::Constant(1, 2, 1e-12);
  EXPECT_THROW(integ.EnableSensitivities(fS, Eigen::MatrixXd::Zero(2, 2), tol),
               std::invalid_argument);  // S0 rows != n
  EXPECT_THROW(
      integ.EnableSensitivities(fS, Eigen::MatrixXd::Zero(1, 0), Eigen::MatrixXd::Zero(1, 0)),
      std::invalid_argument);  // no parameters
  EXPECT_THROW(
      integ.EnableSensitivities(fS, Eigen::MatrixXd::Zero(1, 2), Eigen::MatrixXd::Zero(1, 3)),
      std::invalid_argument);  // tolerance columns != ns
  EXPECT_THROW(integ.EnableSensitivities(fS, Eigen::MatrixXd::Zero(1, 2),
                                         Eigen::MatrixXd::Constant(1, 2, -1.0)),
               std::invalid_argument);  // negative tolerance
  EXPECT_THROW(integ.EnableSensitivities(nullptr, Eigen::MatrixXd::Zero(1, 2), tol),
               std::invalid_argument);
  EXPECT_FALSE(integ.SensitivitiesEnabled());
  Eigen::MatrixXd S;
  EXPECT_FALSE(integ.Sensitivities(S));
  EXPECT_FALSE(integ.LastError().empty());
  EXPECT_THROW(integ.Restart(0.0, Eigen::VectorXd::Constant(1, 1.0), Eigen::MatrixXd::Zero(1, 2)),
               std::logic_error);

  integ.EnableSensitivities(fS, Eigen::MatrixXd::Zero(1, 2), tol);
  EXPECT_TRUE(integ.SensitivitiesEnabled());
  EXPECT_THROW(integ.EnableSensitivities(fS, Eigen::MatrixXd::Zero(1, 2), tol),
               std::runtime_error);  // already enabled
  EXPECT_THROW(integ.Restart(0.0, Eigen::VectorXd::Constant(1, 1.0), Eigen::MatrixXd::Zero(1, 3)),
               std::invalid_argument);
  EXPECT_THROW(integ.Restart(0.0, Eigen::VectorXd::Constant(2, 1.0), Eigen::MatrixXd::Zero(1, 2)),
               std::invalid_argument);
}

}  // namespace rotorhq
