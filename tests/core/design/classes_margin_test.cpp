// Specification classes (hard, soft, objective, check-only; on/off) and the design margin of every
// constraint kind, checked against closed forms of the same evaluation: the chart constraints by
// CONDUIT's normalization (hq::Normalize), the eigenvalue constraints by their multiplied
// stability margins, heave and coupling by their limits.
#include <gtest/gtest.h>

#include <cmath>

#include "core/design/problem.hpp"
#include "core/hq/normalize.hpp"
#include "tests/core/support/problems.hpp"

namespace rotorhq {
namespace {

using testing::StandardProblem;

const Evaluation& StandardAtZero() {
  static const Evaluation ev = Evaluate(StandardProblem(), DefaultDesign());
  return ev;
}

TEST(ConstraintClasses, NamesRoundTripAndOldSpellingsRead) {
  for (ConstraintClass c : kConstraintClasses) EXPECT_EQ(ParseConstraintClass(ToString(c)), c);
  EXPECT_EQ(ToString(ConstraintClass::kCheckOnly), "check-only");
  EXPECT_EQ(ParseConstraintClass("check"), ConstraintClass::kCheckOnly);  // version-4 files
  EXPECT_EQ(ParseConstraintClass("check only"), ConstraintClass::kCheckOnly);
  EXPECT_FALSE(ParseConstraintClass("Hard"));
  EXPECT_FALSE(ParseConstraintClass(""));
}

TEST(ConstraintClasses, MarginAndWeightAreValidated) {
  ConstraintSettings s;
  s.design_margin = -0.01;
  EXPECT_THROW(s.Validate(), std::invalid_argument);
  s.design_margin = 0.51;
  EXPECT_THROW(s.Validate(), std::invalid_argument);
  s.design_margin = std::nan("");
  EXPECT_THROW(s.Validate(), std::invalid_argument);
  s.design_margin = 0.5;
  EXPECT_NO_THROW(s.Validate());
  s.objective_weight = 0.0;
  EXPECT_THROW(s.Validate(), std::invalid_argument);
  ProblemSettings ps;
  ps.constraints.off.insert("no such constraint");
  EXPECT_THROW(
      MakeProblem(Aircraft{}, ps, sessions::LoadBuiltInSpec(), "spec", StandardConstraints()),
      std::invalid_argument);
}

// Each class counts where it should: a violated soft constraint leaves the design feasible but the
// soft phase unfinished; an objective-class one adds weight * g to the goal; a switched-off one is
// not evaluated, and the manoeuvre only it needs is not flown.
TEST(ConstraintClasses, EachClassCountsInItsOwnSum) {
  Problem p = StandardProblem();
  ConstraintSettings& cs = p.settings.constraints;
  cs.classes[std::string(kYawBandwidth)] = ConstraintClass::kSoft;         // g +0.146: unmet
  cs.classes[std::string(kRollDueToPitch)] = ConstraintClass::kObjective;  // g -0.048
  cs.objective_weight = 4.0;
  cs.off.insert(std::string(kHeaveResponse));
  const Evaluation ev = Evaluate(p, DefaultDesign());
  ASSERT_TRUE(ev.ok()) << ev.message;
  const ConstraintValue& yb = ConstraintValueOf(ev, kYawBandwidth);
  const ConstraintValue& rp = ConstraintValueOf(ev, kRollDueToPitch);
  const ConstraintValue& heave = ConstraintValueOf(ev, kHeaveResponse);
  EXPECT_EQ(yb.cls, ConstraintClass::kSoft);
  EXPECT_FALSE(yb.enforced);
  ASSERT_GT(yb.value, 0.0);
  EXPECT_TRUE(ev.feasible);  // the paper's hard constraints hold at the default design
  EXPECT_FALSE(ev.soft_met());
  EXPECT_DOUBLE_EQ(ev.soft_violation, yb.value);
  EXPECT_EQ(ObjectivePhaseOf(ev), ObjectivePhase::kSoft);
  EXPECT_DOUBLE_EQ(ev.objective(), ev.soft_violation);
  EXPECT_EQ(rp.cls, ConstraintClass::kObjective);
  EXPECT_DOUBLE_EQ(ev.objective_terms, 4.0 * rp.value);
  EXPECT_DOUBLE_EQ(ev.goal(), ev.control_effort + 4.0 * rp.value);
  EXPECT_FALSE(heave.on);
  EXPECT_FALSE(heave.known);
  EXPECT_TRUE(ev.heave_simulation.time_s.empty());
  EXPECT_EQ(ev.unknown_constraints, 0);
  // The same design with the defaults: the values of the constraints that are on are unchanged.
  EXPECT_DOUBLE_EQ(yb.value, ConstraintValueOf(StandardAtZero(), kYawBandwidth).value);
  EXPECT_DOUBLE_EQ(rp.value, ConstraintValueOf(StandardAtZero(), kRollDueToPitch).value);
}

// The design margin moves each constraint by m of its unit, computed independently here: the chart
// constraints by the Level 1-2 width along the perpendicular, the rotor and closed-loop ones by
// their required stability margins (multiplied by 1 + m), heave by its limits.
TEST(DesignMargin, MovesEveryConstraintByItsUnitAndKeepsTheRealBoundary) {
  const double m = 0.2;
  Problem p = StandardProblem();
  p.settings.constraints.design_margin = m;
  const Evaluation ev = Evaluate(p, DefaultDesign());
  const Evaluation& zero = StandardAtZero();
  ASSERT_TRUE(ev.ok() && zero.ok());
  ASSERT_EQ(ev.constraints.size(), zero.constraints.size());
  const ConstraintSettings& cs = p.settings.constraints;
  for (std::size_t j = 0; j < ev.constraints.size(); ++j) {
    const ConstraintValue &c = ev.constraints[j], &c0 = zero.constraints[j];
    SCOPED_TRACE(c.name);
    ASSERT_TRUE(c.known);
    // The real boundary's g is the margin-free evaluation's.
    EXPECT_DOUBLE_EQ(c.boundary_value, c0.value);
    EXPECT_DOUBLE_EQ(c0.boundary_value, c0.value);
    EXPECT_NEAR(c.value - c.boundary_value, m * c.margin_unit, 1e-12);
    EXPECT_EQ(c.feasible, c.value <= 0.0);
  }
  // Charts: the unit is the width hq::Normalize finds from the same foot.
  const hq::Chart& pq = p.charts.Get(cs.pitch_quickness_chart);
  const hq::NormalizedDistance n =
      hq::Normalize(pq, ev.pitch_quickness.point, ev.pitch_quickness.distance);
  const ConstraintValue& pqv = ConstraintValueOf(ev, kPitchQuickness);
  EXPECT_DOUBLE_EQ(pqv.margin_unit, n.level_width);
  ASSERT_TRUE(pqv.normalized);
  EXPECT_DOUBLE_EQ(*pqv.normalized, ev.pitch_quickness.distance.g / n.level_width);
  // In normalized units the margin is m itself: feasible iff normalized <= -m.
  EXPECT_NEAR(pqv.value / pqv.margin_unit, *pqv.normalized + m, 1e-12);
  // Rotor modes: Re(lambda) + sigma (1 + m).
  const ConstraintValue& lag = ConstraintValueOf(ev, kLagRegressiveStability);
  const Mode* worst = ev.closed_loop_modes.LeastStable(RotorGroup::kLagRegressive);
  ASSERT_NE(worst, nullptr);
  EXPECT_NEAR(lag.value, worst->eigenvalue.real() + cs.rotor_stability_margin_per_s * (1 + m),
              1e-12);
  EXPECT_FALSE(lag.normalized);
  // Heave: (T - 5 s) / 5 s (no Level 2 limit on T) and (tau - 0.2 s) / (0.3 s - 0.2 s), the larger.
  const ConstraintValue& heave = ConstraintValueOf(ev, kHeaveResponse);
  const double heave_n =
      std::max((ev.heave.t_hdot1_s - 5.0) / 5.0, (ev.heave.tau_heq_s - 0.2) / 0.1);
  ASSERT_TRUE(heave.normalized);
  EXPECT_NEAR(*heave.normalized, heave_n, 1e-12);
  EXPECT_NEAR(heave.value, heave_n + m, 1e-12);
  // Coupling without a Level 2 limit: |ratio| / 0.25 - 1, the Level 1 limit as the unit.
  const ConstraintValue& rp = ConstraintValueOf(ev, kRollDueToPitch);
  EXPECT_NEAR(*rp.normalized, std::abs(*ev.roll_due_to_pitch.ratio) / 0.25 - 1.0, 1e-12);
}

// The margin makes a constraint that holds at m = 0 fail once m exceeds its normalized distance:
// yaw quickness sits 1.3 % inside its Level 1 boundary at the default design.
TEST(DesignMargin, AConstraintFailsOnceTheMarginExceedsItsDistance) {
  const ConstraintValue& yq0 = ConstraintValueOf(StandardAtZero(), kYawQuickness);
  ASSERT_TRUE(yq0.normalized);
  const double inside = -*yq0.normalized;
  ASSERT_GT(inside, 0.0);
  ASSERT_LT(inside, 0.05);
  for (double m : {0.5 * inside, 2.0 * inside}) {
    Problem p = StandardProblem();
    p.settings.constraints.design_margin = m;
    p.settings.constraints.classes[std::string(kYawQuickness)] = ConstraintClass::kHard;
    const Evaluation ev = Evaluate(p, DefaultDesign());
    const ConstraintValue& yq = ConstraintValueOf(ev, kYawQuickness);
    EXPECT_EQ(yq.feasible, m < inside) << m;
    EXPECT_EQ(ev.feasible, m < inside) << m;
    EXPECT_EQ(yq.level, yq0.level);  // the Level is the real boundary's
  }
}

}  // namespace
}  // namespace rotorhq
