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

// dg/dX of every constraint by central differences of whole evaluations at relative step h
// (the perturbed designs re-trimmed, re-linearized and re-evaluated): [constraint][variable].
std::vector<std::array<double, kNumDesignVariables>> CentralOfEvaluations(const Problem& problem,
                                                                          const Evaluation& ev,
                                                                          double h) {
  GradientOptions o;
  o.relative_step = h;
  PerturbationSet set(problem, ev, o);
  std::vector<std::array<double, kNumDesignVariables>> out(problem.constraints.size());
  for (int i = 0; i < kNumDesignVariables; ++i) {
    const Evaluation& plus = set.FullEvaluation(set.Get(i, +1, false));
    const double step = set.Get(i, +1, false).step;
    const Evaluation& minus = set.FullEvaluation(set.Get(i, -1, false));
    EXPECT_TRUE(plus.ok() && minus.ok());
    for (std::size_t j = 0; j < out.size(); ++j)
      out[j][static_cast<std::size_t>(i)] =
          (plus.constraints[j].value - minus.constraints[j].value) / (2 * step);
  }
  return out;
}

TEST(ExactGradient, LinearizationConstraintsAgreeWithRichardsonCentralDifferences) {
  // With the criteria beyond the paper's: the yaw bandwidth is one of the linearization's.
  const Problem problem = testing::StandardProblem();
  const Evaluation ev = Evaluate(problem, DefaultDesign());
  ASSERT_TRUE(ev.ok()) << ev.message;
  const LinearizationGradients lg = ExactLinearizationGradients(problem, ev, {});
  ASSERT_TRUE(lg.ok) << lg.message;
  const auto h2 = CentralOfEvaluations(problem, ev, 2e-3);
  const auto h1 = CentralOfEvaluations(problem, ev, 1e-3);
  // Smaller steps for the attitude holds: their margin is near a switch of the extremum that
  // decides it, where the differences converge slowly (pitch hold's k_zeta component: 7.2e-6 at
  // 4e-3, 5.44e-6 at 1e-3, 5.07e-6 at 2.5e-4, 5.049e-6 at 1.25e-4; exact 5.045e-6). At those
  // steps the eigenvalue differences are already limited by round-off (1.5e-4 on the closed loop's
  // smallest significant component), so the others keep the larger steps.
  const auto s2 = CentralOfEvaluations(problem, ev, 2.5e-4);
  const auto s1 = CentralOfEvaluations(problem, ev, 1.25e-4);
  int checked = 0;
  for (std::size_t j = 0; j < problem.constraints.size(); ++j) {
    const ConstraintDefinition& d = problem.constraints[j];
    if (d.gradient != ConstraintGradientPath::kLinearization &&
        d.gradient != ConstraintGradientPath::kBandwidthChart)
      continue;
    ASSERT_TRUE(lg.exact[j]) << d.id << ": " << lg.failure[j];
    const bool hold = d.kind == ConstraintKind::kAttitudeHold;
    std::array<double, kNumDesignVariables> ref{};
    double largest = 0.0;
    for (std::size_t i = 0; i < ref.size(); ++i) {
      ref[i] = hold ? (4.0 * s1[j][i] - s2[j][i]) / 3.0 : (4.0 * h1[j][i] - h2[j][i]) / 3.0;
      largest = std::max(largest, std::abs(ref[i] * ev.design[static_cast<int>(i)]));
    }
    if (largest == 0.0) continue;  // a constraint the design does not move (none by default)
    ++checked;
    for (std::size_t i = 0; i < ref.size(); ++i) {
      if (std::abs(ref[i] * ev.design[static_cast<int>(i)]) < 0.01 * largest) continue;
      // The hold's differences reach 4e-4 at these steps (the step floor stops them going lower).
      const double tolerance = hold ? 1e-3 : 1e-4;
      EXPECT_NEAR(lg.rows[j][i], ref[i], tolerance * std::abs(ref[i]))
          << d.id << ": " << DesignTable()[i].name << " (" << lg.method[j] << ")";
    }
  }
  EXPECT_GE(checked, 14);  // 3 bandwidths, 9 stability constraints, 2 holds
}

TEST(ExactGradient, YawQuicknessAgreesWithRichardsonCentralDifferencesAtATightTolerance) {
  // The yaw quickness's heading is still changing at the record's end, so its Delta_pk is an end
  // value that carries the whole record's integration error: at the default tolerance its
  // differences are noise (k_p's component: -9.3e-3, -1.1e-2, -8.7e-3 at steps 0.4 %, 0.1 %,
  // 0.025 %, exact -8.0e-3). At 1e-11 they converge to the exact row.
  Problem problem = testing::StandardProblem();
  problem.settings.maneuvers.relative_tolerance = 1e-11;
  const Evaluation ev = Evaluate(problem, DefaultDesign());
  ASSERT_TRUE(ev.ok()) << ev.message;
  const std::size_t j = problem.constraints.IndexOf(kYawQuickness);
  PerturbationSet set(problem, ev, GradientOptions{});
  std::array<double, kNumDesignVariables> row{};
  std::string why;
  ASSERT_TRUE(ExactQuicknessChartRow(set, problem.constraints[j], row, why)) << why;
  auto central = [&](int i, double h) {
    GradientOptions o;
    o.relative_step = h;
    PerturbationSet s(problem, ev, o);
    const double step = s.Get(i, +1, false).step;
    const double plus = s.FullEvaluation(s.Get(i, +1, false)).constraints[j].value;
    const double minus = s.FullEvaluation(s.Get(i, -1, false)).constraints[j].value;
    return (plus - minus) / (2 * step);
  };
  double largest = 0.0;
  for (int i = 0; i < kNumDesignVariables; ++i)
    largest = std::max(largest, std::abs(row[static_cast<std::size_t>(i)] * ev.design[i]));
  // The significant components (|X dg/dX| >= 1 % of the largest: a_r, k_r, k_zeta).
  int significant = 0;
  for (int i = 0; i < kNumDesignVariables; ++i) {
    const double exact = row[static_cast<std::size_t>(i)];
    if (std::abs(exact * ev.design[i]) < 0.01 * largest) continue;
    ++significant;
    const double ref = (4.0 * central(i, 2e-3) - central(i, 4e-3)) / 3.0;
    EXPECT_NEAR(exact, ref, 1e-4 * std::abs(ref)) << DesignTable()[static_cast<std::size_t>(i)].name;
  }
  EXPECT_GE(significant, 3);
}

}  // namespace
}  // namespace rotorhq
