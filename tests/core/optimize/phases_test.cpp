// The optimizer's phases (feasibility -> soft -> objective) with specification classes and a
// design margin, and the design-margin search; each end state checked by rotorhq's own evaluation.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "core/optimize/margin_search.hpp"
#include "core/optimize/optimizer.hpp"
#include "tests/core/support/problems.hpp"

namespace rotorhq {
namespace {

using testing::StandardProblem;

OptimizerSettings OnlyFree(std::initializer_list<int> free, int max_iterations) {
  OptimizerSettings s;
  s.max_iterations = max_iterations;
  s.effort_gradient = EffortGradient::kLinearized;
  for (int i = 0; i < kNumDesignVariables; ++i) {
    s.frozen[static_cast<std::size_t>(i)] = std::find(free.begin(), free.end(), i) == free.end();
  }
  return s;
}

int PhaseRank(const std::string& phase) {
  if (phase == "feasibility") return 0;
  if (phase == "soft") return 1;
  if (phase == "objective") return 2;
  ADD_FAILURE() << "unknown phase '" << phase << "'";
  return -1;
}

// The records' phases never go back (feasibility, then soft, then objective), the rejected
// candidates' included; returns the accepted records' phases in order.
std::vector<std::string> AcceptedPhases(const Optimizer& opt) {
  std::vector<std::string> phases;
  int last = -1;
  for (const IterationRecord& r : opt.history()) {
    EXPECT_GE(PhaseRank(r.phase), last) << "k " << r.k << " " << r.kind;
    last = std::max(last, PhaseRank(r.phase));
    if (!r.accepted) continue;
    if (phases.empty() || phases.back() != r.phase) phases.push_back(r.phase);
  }
  return phases;
}

// The case: yaw and roll quickness hard, pitch quickness soft, heave checked only, a 10 %
// design margin. The default design misses yaw quickness by the margin (it is 1.3 % inside its
// boundary); the run ends with every hard constraint at least 10 % inside (normalized g <= -0.1,
// eigenvalue margins times 1.1), re-checked here on the final evaluation.
TEST(OptimizerPhases, HardSoftAndCheckedClassesWithATenPercentMargin) {
  Problem p = StandardProblem();
  ConstraintSettings& cs = p.settings.constraints;
  cs.classes[std::string(kYawQuickness)] = ConstraintClass::kHard;
  cs.classes[std::string(kRollQuickness)] = ConstraintClass::kHard;
  cs.classes[std::string(kPitchQuickness)] = ConstraintClass::kSoft;
  cs.classes[std::string(kHeaveResponse)] = ConstraintClass::kCheckOnly;
  cs.design_margin = 0.10;
  Optimizer opt(p, DefaultDesign(), OnlyFree({kYawPole, kGainYaw, kGainRoll}, 4));
  EXPECT_FALSE(opt.current().feasible);  // yaw quickness: 1.3 % inside, not 10 %
  EXPECT_EQ(opt.summary().initial_phase, ObjectivePhase::kFeasibility);
  opt.Run();
  const Evaluation& end = opt.current();
  ASSERT_TRUE(end.ok()) << end.message;
  EXPECT_TRUE(end.feasible) << opt.summary().message;
  int hard = 0;
  for (const ConstraintValue& c : end.constraints) {
    if (!c.enforced) continue;
    ++hard;
    SCOPED_TRACE(c.name);
    ASSERT_TRUE(c.known);
    EXPECT_LE(c.value, 0.0);
    if (c.normalized) {
      EXPECT_LE(*c.normalized, -0.10 + 1e-12);
    }
  }
  EXPECT_EQ(hard, 15);  // the paper's 15 less pitch quickness, plus yaw quickness
  EXPECT_EQ(ConstraintValueOf(end, kPitchQuickness).cls, ConstraintClass::kSoft);
  EXPECT_FALSE(ConstraintValueOf(end, kHeaveResponse).enforced);
  const std::vector<std::string> phases = AcceptedPhases(opt);
  ASSERT_GE(phases.size(), 2u);
  EXPECT_EQ(phases.front(), "feasibility");
  EXPECT_EQ(phases.back(), "objective");
  EXPECT_EQ(ToString(opt.summary().phase), "objective");
  EXPECT_TRUE(opt.summary().soft_unmet.empty());  // pitch quickness is 56 % inside
}

// A soft constraint the free variables cannot meet (yaw bandwidth with only the flap stiffness
// free): the soft phase gives up, the run goes on to the objective with it held no worse, and the
// summary names it.
TEST(OptimizerPhases, ASoftConstraintThatCannotBeMetDoesNotStopTheObjective) {
  Problem p = StandardProblem();
  p.settings.constraints.classes[std::string(kYawBandwidth)] = ConstraintClass::kSoft;
  Optimizer opt(p, DefaultDesign(), OnlyFree({kFlapStiffness}, 6));
  ASSERT_TRUE(opt.current().feasible);
  EXPECT_EQ(opt.summary().phase, ObjectivePhase::kSoft);
  const double g0 = ConstraintValueOf(opt.current(), kYawBandwidth).value;
  opt.Run();
  const OptimizerSummary& s = opt.summary();
  EXPECT_NE(s.status, OptimizerStatus::kStalled) << s.message;
  EXPECT_EQ(s.phase, ObjectivePhase::kObjective);
  EXPECT_NE(s.soft_unmet.find("yaw bandwidth"), std::string::npos) << s.soft_unmet;
  EXPECT_NE(s.message.find("soft constraints not met"), std::string::npos) << s.message;
  EXPECT_TRUE(opt.current().feasible);
  const double g1 = ConstraintValueOf(opt.current(), kYawBandwidth).value;
  EXPECT_GT(g1, 0.0);
  EXPECT_LE(g1, g0);  // held no worse
}

// A soft constraint that can be met (yaw bandwidth, with the yaw pole free): soft, then objective,
// and it holds at the end.
TEST(OptimizerPhases, ASoftConstraintIsMetBeforeTheObjective) {
  Problem p = StandardProblem();
  p.settings.constraints.classes[std::string(kYawBandwidth)] = ConstraintClass::kSoft;
  Optimizer opt(p, DefaultDesign(), OnlyFree({kYawPole}, 4));
  opt.Run();
  const std::vector<std::string> phases = AcceptedPhases(opt);
  ASSERT_GE(phases.size(), 2u);
  EXPECT_EQ(phases.front(), "soft");
  EXPECT_EQ(phases.back(), "objective");
  EXPECT_LE(ConstraintValueOf(opt.current(), kYawBandwidth).value, 0.0);
  EXPECT_TRUE(opt.summary().soft_unmet.empty());
}

// The verdicts by phase on hand-made evaluations.
TEST(OptimizerPhases, CandidatesAreJudgedByThePhase) {
  auto ev = [](double hard, double soft, double effort) {
    Evaluation e;
    ConstraintValue h, s;
    h.name = "h";
    h.cls = ConstraintClass::kHard;
    h.value = hard;
    s.name = "s";
    s.cls = ConstraintClass::kSoft;
    s.enforced = false;
    s.value = soft;
    e.constraints = {h, s};
    e.control_effort = effort;
    SumConstraints(e, ConstraintSettings{});
    return e;
  };
  // Soft phase: a lower soft violation wins even at a higher effort; a hard violation loses.
  EXPECT_TRUE(JudgeCandidate(ev(-1, 0.5, 1), ev(-1, 0.4, 9), ObjectivePhase::kSoft).accept);
  EXPECT_FALSE(JudgeCandidate(ev(-1, 0.5, 1), ev(0.1, 0.0, 1), ObjectivePhase::kSoft).accept);
  // Objective phase: a met soft constraint must stay met; an unmet one must get no worse.
  EXPECT_FALSE(JudgeCandidate(ev(-1, -0.1, 9), ev(-1, 0.01, 1), ObjectivePhase::kObjective).accept);
  EXPECT_TRUE(JudgeCandidate(ev(-1, 0.3, 9), ev(-1, 0.3, 1), ObjectivePhase::kObjective).accept);
  EXPECT_FALSE(JudgeCandidate(ev(-1, 0.3, 9), ev(-1, 0.31, 1), ObjectivePhase::kObjective).accept);
  EXPECT_FALSE(JudgeCandidate(ev(-1, -0.1, 1), ev(-1, -0.2, 2), ObjectivePhase::kObjective).accept);
}

// The design-margin search with only the yaw pole free and yaw bandwidth hard: the pole can buy
// the yaw bandwidth any margin, so the limit is a constraint the pole does not move, the roll
// attitude hold (27.9 % of its tolerance band inside at the default design). The search must
// bracket that independent value.
TEST(DesignMarginSearch, FindsTheMarginOfTheConstraintTheFreeVariablesCannotMove) {
  Problem p = StandardProblem();
  p.settings.constraints.classes[std::string(kYawBandwidth)] = ConstraintClass::kHard;
  const Evaluation start = Evaluate(p, DefaultDesign());
  const double hold = -ConstraintValueOf(start, kRollAttitudeHold).value;
  ASSERT_GT(hold, 0.2);
  ASSERT_LT(hold, 0.35);
  MarginSearchOptions mo;
  mo.tolerance = 0.04;
  int calls = 0;
  const MarginSearchResult r =
      FindMaxDesignMargin(p, DefaultDesign(), OnlyFree({kYawPole}, 6), DesignBounds::Default(), mo,
                          [&](const MarginTrial&, int index) { EXPECT_EQ(index, calls++); });
  EXPECT_EQ(r.status, MarginSearchStatus::kOk) << r.message;
  EXPECT_EQ(calls, static_cast<int>(r.trials.size()));
  ASSERT_TRUE(r.not_met);
  EXPECT_LE(r.max_margin, hold + 1e-3);
  EXPECT_GE(*r.not_met, hold - 1e-3);
  EXPECT_LE(*r.not_met - r.max_margin, mo.tolerance + 1e-12);
  EXPECT_DOUBLE_EQ(r.trials.front().margin, 0.0);
  // The design found, evaluated again at its margin: every hard constraint met.
  Problem at = p;
  at.settings.constraints.design_margin = r.max_margin;
  const Evaluation check = Evaluate(at, r.design);
  EXPECT_TRUE(check.ok() && check.feasible);
}

TEST(DesignMarginSearch, OptionsAreValidated) {
  MarginSearchOptions o;
  o.tolerance = 0.0;
  EXPECT_THROW(o.Validate(), std::invalid_argument);
  o = {};
  o.max_margin = 0.6;
  EXPECT_THROW(o.Validate(), std::invalid_argument);
  o = {};
  o.max_optimizations = 1;
  EXPECT_THROW(o.Validate(), std::invalid_argument);
}

}  // namespace
}  // namespace rotorhq
