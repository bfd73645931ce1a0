// The exact gradients (forward sensitivities) against Richardson-extrapolated central differences
// of the full nonlinear model: the independent check of GradientMethod::kExact.
#include "core/design/exact_gradient.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "core/design/gradient.hpp"
#include "tests/core/support/problems.hpp"

namespace rotorhq {
namespace {

const testing::DefaultCase& B() { return testing::DefaultEvaluated(); }

// The default problem integrated at relative tolerance 1e-10 (the absolute tolerances follow):
// at the default 1e-8 the finite differences themselves are only good to about 1e-3 relative on
// the pitch quickness's smallest components, which is not a test of the exact method.
struct TightCase {
  Problem problem = [] {
    Problem p = testing::DefaultProblem();
    p.settings.maneuvers.relative_tolerance = 1e-10;
    return p;
  }();
  Evaluation ev = Evaluate(problem, DefaultDesign());
};
const TightCase& T() {
  static const TightCase c;
  return c;
}

// dg/dX by central differences at relative step h of the full model (trim + manoeuvre).
std::map<int, double> Central(std::string_view id, double h) {
  GradientOptions o;
  o.relative_step = h;
  PerturbationSet set(T().problem, T().ev, o);
  const QuicknessGradient g = QuicknessConstraintGradient(set, id, GradientMethod::kFullCentral);
  EXPECT_TRUE(g.ok) << g.message;
  std::map<int, double> out;
  for (const auto& c : g.components) out[c.variable] = c.value;
  return out;
}

void ExpectExactMatchesRichardson(std::string_view id) {
  ASSERT_TRUE(T().ev.ok()) << T().ev.message;
  PerturbationSet set(T().problem, T().ev, GradientOptions{});
  const QuicknessGradient ex = QuicknessConstraintGradient(set, id, GradientMethod::kExact);
  ASSERT_TRUE(ex.ok) << ex.message;
  const auto h2 = Central(id, 2e-3), h1 = Central(id, 1e-3);
  double largest = 0.0;
  for (const auto& c : ex.components)
    largest = std::max(largest, std::abs(c.value * T().ev.design[c.variable]));
  int significant = 0;
  for (const auto& c : ex.components) {
    const double ref = (4.0 * h1.at(c.variable) - h2.at(c.variable)) / 3.0;
    if (std::abs(ref * T().ev.design[c.variable]) < 0.01 * largest) continue;
    ++significant;
    EXPECT_NEAR(c.value, ref, 1e-4 * std::abs(ref))
        << id << ": " << DesignTable()[static_cast<std::size_t>(c.variable)].name;
  }
  EXPECT_GE(significant, 3) << id;
  // And at the default tolerance the exact gradient is the tight one to its own tolerance.
  PerturbationSet def(B().problem, B().ev, GradientOptions{});
  const QuicknessGradient ed = QuicknessConstraintGradient(def, id, GradientMethod::kExact);
  ASSERT_TRUE(ed.ok) << ed.message;
  for (std::size_t k = 0; k < ed.components.size(); ++k) {
    const double tight = ex.components[k].value;
    if (std::abs(tight * T().ev.design[ex.components[k].variable]) < 0.01 * largest) continue;
    EXPECT_NEAR(ed.components[k].value, tight, 1e-3 * std::abs(tight));
  }
}

TEST(ExactGradient, RollQuicknessAgreesWithRichardsonCentralDifferences) {
  ExpectExactMatchesRichardson(kRollQuickness);
}

TEST(ExactGradient, PitchQuicknessAgreesWithRichardsonCentralDifferences) {
  ExpectExactMatchesRichardson(kPitchQuickness);
}

TEST(ExactGradient, ControlEffortAgreesWithCentralDifferences) {
  // At the tight tolerance: the effort integrates the whole 4 s record, where differences at the
  // default tolerance are too noisy to judge by.
  GradientOptions o;
  PerturbationSet set(T().problem, T().ev, o);
  Eigen::RowVectorXd exact = Eigen::RowVectorXd::Zero(kNumDesignVariables);
  for (int input : {kLateral, kLongitudinal}) {
    const ManeuverSensitivity& run = set.SensitivityRun(input);
    ASSERT_TRUE(run.ok) << run.message;
    const Eigen::RowVectorXd dj =
        ControlEffortDerivative(run, T().ev.trim, T().problem.settings.objective);
    for (std::size_t c = 0; c < run.variables.size(); ++c)
      exact[run.variables[c]] += dj[static_cast<Eigen::Index>(c)];
  }
  PerturbationSet fd_set(T().problem, T().ev, o);
  for (int i : {kGainRoll, kGainPitchAttitude, kRollPole, kFlapStiffness}) {
    auto effort = [&](int sign) {
      PerturbedDesign& p = fd_set.Get(i, sign, false);
      return fd_set.NonlinearRun(p, kLateral).effort + fd_set.NonlinearRun(p, kLongitudinal).effort;
    };
    const double h = fd_set.Get(i, +1, false).step;
    const double fd = (effort(+1) - effort(-1)) / (2 * h);
    EXPECT_NEAR(exact[i], fd, 1e-4 * std::abs(fd))
        << DesignTable()[static_cast<std::size_t>(i)].name;
  }
}

TEST(ExactGradient, TheSensitivityRunReproducesTheEvaluationsChartPoint) {
  PerturbationSet set(B().problem, B().ev, GradientOptions{});
  const QuicknessSensitivity q = QuicknessDerivatives(set.SensitivityRun(kLateral));
  ASSERT_TRUE(q.ok) << q.message;
  // The same manoeuvre, integrated with its sensitivities in the error test: the point agrees to
  // the integration tolerance, not bit for bit.
  EXPECT_NEAR(q.point.x, B().ev.roll_quickness.point.x, 1e-5 * std::abs(q.point.x));
  EXPECT_NEAR(q.point.y, B().ev.roll_quickness.point.y, 1e-5 * std::abs(q.point.y));
}

}  // namespace
}  // namespace rotorhq
