#include "core/design/problem.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <thread>
#include <utility>
#include <vector>

#include "core/design/design_model.hpp"
#include "tests/core/support/problems.hpp"

namespace rotorhq {
namespace {

using testing::DefaultProblem;

const Evaluation& DefaultEvaluation() { return testing::DefaultEvaluated().ev; }

TEST(ControlEffort, SinusoidMatchesTheClosedForm) {
  // u = A sin(w t) on one channel over whole periods: integral of A^2 sin^2 + tau^2 A^2 w^2 cos^2
  // = (A^2 T / 2)(1 + tau^2 w^2), in deg.
  const double A = 2.0 * std::numbers::pi / 180.0, w = 3.0, T = 2.0 * std::numbers::pi / w * 4;
  const int n = 4001;
  std::vector<double> t(n);
  Eigen::MatrixXd u = Eigen::MatrixXd::Zero(n, 3);
  for (int i = 0; i < n; ++i) {
    t[static_cast<std::size_t>(i)] = T * i / (n - 1);
    u(i, 1) = A * std::sin(w * t[static_cast<std::size_t>(i)]);
  }
  ObjectiveSettings s;
  s.rate_time_constant_s = 0.1;
  const double a_deg = 2.0;
  const double exact = a_deg * a_deg * T / 2.0 * (1.0 + 0.01 * w * w);
  EXPECT_NEAR(ControlEffort(t, u, s), exact, 1e-4 * exact);
  s.rate_time_constant_s = 0.0;
  EXPECT_NEAR(ControlEffort(t, u, s), a_deg * a_deg * T / 2.0, 1e-4 * exact);
}

TEST(Problem, DefaultDesignIsFeasibleWithEveryConstraint) {
  const Evaluation& ev = DefaultEvaluation();
  ASSERT_TRUE(ev.ok()) << ev.message;
  ASSERT_EQ(ev.constraints.size(), DefaultProblem().constraints.size());
  ASSERT_EQ(ev.constraints.size(), ConstraintNames().size());
  for (std::size_t i = 0; i < ev.constraints.size(); ++i) {
    EXPECT_EQ(ev.constraints[i].name, ConstraintNames()[i]);
    EXPECT_TRUE(std::isfinite(ev.constraints[i].value));
    EXPECT_TRUE(ev.constraints[i].feasible) << ev.constraints[i].name;
  }
  EXPECT_TRUE(ev.feasible);
  EXPECT_GT(ev.control_effort, 0.0);
  EXPECT_DOUBLE_EQ(ev.objective(), ev.control_effort);
  // Level 1 everywhere, the manoeuvres about the sizes they were designed for.
  EXPECT_EQ(*ConstraintValueOf(ev, kRollQuickness).level, 1);
  EXPECT_EQ(*ConstraintValueOf(ev, kPitchQuickness).level, 1);
  EXPECT_NEAR(ev.roll.quickness.delta_pk_rad * 180 / std::numbers::pi, 20.0, 2.0);
  EXPECT_NEAR(ev.pitch.quickness.delta_pk_rad * 180 / std::numbers::pi, 10.0, 1.0);
  // The chart point is the quickness of the simulated manoeuvre.
  EXPECT_DOUBLE_EQ(ev.roll_quickness.point.y, *ev.roll.quickness.quickness_per_s);
  EXPECT_DOUBLE_EQ(ev.roll_quickness.point.x, ev.roll.quickness.delta_min_rad);
  EXPECT_DOUBLE_EQ(ConstraintValueOf(ev, kRollQuickness).value, ev.roll_quickness.distance.g);
  // Lag regressive constraint is its mode's real part plus the margin.
  EXPECT_NEAR(ConstraintValueOf(ev, kLagRegressiveStability).value, -0.2344 + 0.05, 0.02);
}

// The FCS is attitude command / attitude hold in roll and pitch at the default design: the linear
// criterion holds, and the full nonlinear model holds a 1 deg and a 10 deg command within 10 % for
// 6 s.
TEST(Problem, DefaultDesignHoldsAttitudeInRollAndPitch) {
  const Evaluation& ev = DefaultEvaluation();
  ASSERT_TRUE(ev.ok()) << ev.message;
  EXPECT_TRUE(ev.roll_hold.holds) << ev.roll_hold.summary;
  EXPECT_TRUE(ev.pitch_hold.holds) << ev.pitch_hold.summary;
  EXPECT_TRUE(ConstraintValueOf(ev, kRollAttitudeHold).feasible);
  EXPECT_DOUBLE_EQ(ConstraintValueOf(ev, kPitchAttitudeHold).value, ev.pitch_hold.margin);
  const ModelParameters m = BuildModelParameters(DefaultProblem().aircraft, DefaultDesign());
  SimulationOptions o;
  o.duration_s = 6.0;
  o.relative_tolerance = 1e-8;
  for (int axis : {kLateral, kLongitudinal}) {
    const int att = axis == kLateral ? kPhi : kTheta;
    for (double deg : {1.0, 10.0}) {
      const double amp = deg * std::numbers::pi / 180.0;
      const SimulationResult r = SimulateNonlinear(m, ev.trim, {{axis, amp, 0.0, 0.2}}, o,
                                                   &ev.linearization.closed_loop.A);
      ASSERT_TRUE(r.ok()) << r.message;
      const double held = r.states(r.states.rows() - 1, att) - ev.trim.state[att];
      EXPECT_NEAR(held / amp, 1.0, 0.1) << (axis == kLateral ? "roll " : "pitch ") << deg << " deg";
    }
  }
}

TEST(Problem, SlowerCommandModelsCutTheEffortAndStayFeasible) {
  // What an optimizer can exploit: the default design is not at an optimum.
  Design d = DefaultDesign();
  d[kRollPole] *= 0.8;
  d[kPitchPole] *= 0.85;
  const Evaluation ev = Evaluate(DefaultProblem(), d);
  ASSERT_TRUE(ev.ok());
  EXPECT_TRUE(ev.feasible);
  EXPECT_LT(ev.control_effort, 0.8 * DefaultEvaluation().control_effort);
  // ... and the quickness margin shrinks (the constraint that will stop it).
  EXPECT_GT(ConstraintValueOf(ev, kRollQuickness).value,
            ConstraintValueOf(DefaultEvaluation(), kRollQuickness).value - 1e-9);
  EXPECT_LT(*ev.roll.quickness.quickness_per_s,
            *DefaultEvaluation().roll.quickness.quickness_per_s);
}

TEST(Problem, InfeasibleDesignReportsViolationsAsTheObjective) {
  Design d = DefaultDesign();
  d[kRollPole] = 2.0;  // far too slow a roll command model for Level 1 quickness
  const Evaluation ev = Evaluate(DefaultProblem(), d);
  ASSERT_TRUE(ev.ok());
  EXPECT_FALSE(ev.feasible);
  EXPECT_FALSE(ConstraintValueOf(ev, kRollQuickness).feasible);
  EXPECT_GT(*ConstraintValueOf(ev, kRollQuickness).level, 1);
  double sum = 0;
  for (const auto& c : ev.constraints) sum += std::max(c.value, 0.0);
  EXPECT_DOUBLE_EQ(ev.violation, sum);
  EXPECT_DOUBLE_EQ(ev.objective(), ev.violation);
}

TEST(Problem, NumericalFailureIsAStatus) {
  Problem p = DefaultProblem();
  p.aircraft.fuselage.gross_mass_kg = 20000.0;  // the rotor cannot lift it
  const Evaluation ev = Evaluate(p, DefaultDesign());
  EXPECT_EQ(ev.status, EvaluationStatus::kTrimFailed);
  EXPECT_FALSE(ev.message.empty());
  EXPECT_TRUE(ev.constraints.empty());
}

// The progress callback counts the evaluation's stages (fractions of a stage during a manoeuvre),
// out of kEvaluationStages, never backwards; returning false cancels at the next stage.
TEST(Problem, ProgressCountsTheStagesAndCancels) {
  std::vector<std::pair<double, double>> calls;
  EvaluateOptions eo;
  eo.progress = [&](double done, double total) {
    calls.emplace_back(done, total);
    return true;
  };
  const Evaluation ev = Evaluate(DefaultProblem(), DefaultDesign(), eo);
  ASSERT_TRUE(ev.ok()) << ev.message;
  ASSERT_GT(calls.size(), 3u);
  EXPECT_DOUBLE_EQ(calls.front().first, 1.0);
  EXPECT_NEAR(calls.back().first, kEvaluationStages, 1e-9);  // the pitch manoeuvre's last sample
  for (std::size_t i = 0; i < calls.size(); ++i) {
    EXPECT_DOUBLE_EQ(calls[i].second, kEvaluationStages);
  }
  for (std::size_t i = 1; i < calls.size(); ++i) {
    EXPECT_GE(calls[i].first, calls[i - 1].first);
  }
  // Cancelled during the roll manoeuvre (stage 3).
  double last = 0;
  eo.progress = [&](double done, double) {
    last = done;
    return done < 2.5;
  };
  const Evaluation cancelled = Evaluate(DefaultProblem(), DefaultDesign(), eo);
  EXPECT_EQ(cancelled.status, EvaluationStatus::kCancelled);
  EXPECT_GE(last, 2.5);
  EXPECT_LT(last, 3.0);
}

// With two threads the manoeuvres run half on a second thread: the evaluation is the same bits.
TEST(Problem, TwoThreadsGiveTheSameEvaluation) {
  const Problem p = testing::StandardProblem();  // with the pedal pulse and the collective step
  Design d = DefaultDesign();
  d[kRollPole] = 2.0;  // an infeasible design too: the same violations
  for (const Design& design : {DefaultDesign(), d}) {
    const Evaluation one = Evaluate(p, design);
    const Evaluation two = Evaluate(p, design, EvaluateOptions::OnTheCores());
    ASSERT_TRUE(one.ok() && two.ok()) << one.message << two.message;
    ASSERT_EQ(one.constraints.size(), two.constraints.size());
    for (std::size_t i = 0; i < one.constraints.size(); ++i) {
      EXPECT_EQ(one.constraints[i].known, two.constraints[i].known) << one.constraints[i].name;
      EXPECT_EQ(one.constraints[i].value, two.constraints[i].value) << one.constraints[i].name;
    }
    for (const auto& [a, b] : {std::pair{&one.roll, &two.roll}, std::pair{&one.pitch, &two.pitch},
                               std::pair{&one.yaw, &two.yaw}}) {
      EXPECT_EQ(a->simulation.states, b->simulation.states);
      EXPECT_EQ(a->control_effort, b->control_effort);
      EXPECT_EQ(a->quickness.quickness_per_s, b->quickness.quickness_per_s);
    }
    EXPECT_GT(one.yaw.simulation.states.rows(), 0);  // the pedal pulse ran
    EXPECT_EQ(one.heave_simulation.states, two.heave_simulation.states);
    EXPECT_GT(one.heave_simulation.states.rows(), 0);  // the collective step ran
    EXPECT_EQ(one.control_effort, two.control_effort);
    EXPECT_EQ(one.worker_cpu_seconds, 0.0);  // one thread: all of it on the caller's
    EXPECT_GT(two.worker_cpu_seconds, 0.0);  // the second thread's manoeuvres are counted
    EXPECT_EQ(one.violation, two.violation);
    EXPECT_EQ(one.feasible, two.feasible);
    EXPECT_EQ(one.pitch_due_to_roll.ratio, two.pitch_due_to_roll.ratio);
  }
}

// Two threads: progress still comes from the caller's thread, never backwards, and a cancellation
// stops the second thread's manoeuvre too (the evaluation returns, cancelled).
TEST(Problem, TwoThreadsReportProgressAndCancel) {
  const std::thread::id caller = std::this_thread::get_id();
  std::vector<double> calls;
  bool other_thread = false;
  EvaluateOptions eo;
  eo.threads = 2;
  eo.progress = [&](double done, double) {
    other_thread = other_thread || std::this_thread::get_id() != caller;
    calls.push_back(done);
    return true;
  };
  const Evaluation ev = Evaluate(DefaultProblem(), DefaultDesign(), eo);
  ASSERT_TRUE(ev.ok()) << ev.message;
  EXPECT_FALSE(other_thread);
  ASSERT_GT(calls.size(), 3u);
  EXPECT_NEAR(calls.back(), kEvaluationStages, 1e-9);
  for (std::size_t i = 1; i < calls.size(); ++i) EXPECT_GE(calls[i], calls[i - 1]);
  for (const double stop_at : {2.5, 4.2}) {
    eo.progress = [stop_at](double done, double) { return done < stop_at; };
    const Evaluation cancelled = Evaluate(DefaultProblem(), DefaultDesign(), eo);
    EXPECT_EQ(cancelled.status, EvaluationStatus::kCancelled) << stop_at;
    EXPECT_EQ(cancelled.message, "evaluation cancelled");
    EXPECT_TRUE(cancelled.constraints.empty());
  }
}

TEST(Problem, UnknownChartIsAnError) {
  Problem p = DefaultProblem();
  p.settings.constraints.roll_quickness_chart = "no-such-chart";
  EXPECT_THROW(Evaluate(p, DefaultDesign()), std::invalid_argument);
}

TEST(StabilityConstraints, UseEachRotorModeAndSkipTheCommandModel) {
  auto mode = [](StateGroup g, double re, double im, std::optional<RotorGroup> rg,
                 bool coupled = false) {
    Mode m;
    m.group = g;
    m.eigenvalue = {re, im};
    m.rotor_group = rg;
    m.coupled = coupled;
    m.group_participation[static_cast<std::size_t>(g)] = 1.0;
    m.name = rg ? std::string(RotorGroupName(*rg)) : std::string(GroupName(g));
    return m;
  };
  ModeSet set;
  set.modes = {mode(StateGroup::kLag, -0.3, 12, RotorGroup::kLagRegressive),
               mode(StateGroup::kLag, -0.1, 13, RotorGroup::kLagRegressive, true),
               mode(StateGroup::kLag, -0.5, 76, RotorGroup::kLagProgressive),
               mode(StateGroup::kFlap, -20, 40, RotorGroup::kFlapCollective),
               mode(StateGroup::kRigidBody, -0.4, 0, std::nullopt),
               mode(StateGroup::kFcs, 0.0, 0, std::nullopt)};
  for (RotorGroup g : AllRotorGroups()) {
    set.rotor[static_cast<std::size_t>(g)].group = g;
    set.rotor[static_cast<std::size_t>(g)].reason = "no mode of its own carries 20 % of the states";
  }
  auto own = [&](RotorGroup g, int k) {
    auto& id = set.rotor[static_cast<std::size_t>(g)];
    id.identified = true;
    id.mode = k;
    id.reason.clear();
  };
  own(RotorGroup::kLagRegressive, 0);
  set.rotor[static_cast<std::size_t>(RotorGroup::kLagRegressive)].coupled_modes = {1};
  own(RotorGroup::kLagProgressive, 2);
  own(RotorGroup::kFlapCollective, 3);
  ConstraintSettings s;
  s.rotor_stability_margin_per_s = 0.05;
  const auto c = StabilityConstraints(set, s);
  ASSERT_EQ(c.size(), 9u);
  // StabilityConstraints lists the groups in AllRotorGroups() order, as the default registry does.
  const ConstraintRegistry defaults = DefaultConstraints();
  auto at = [&](std::string_view id) {
    return c[defaults.IndexOf(id) - defaults.IndexOf(kFlapCollectiveStability)];
  };
  // The least stable of the group's own and coupled modes.
  EXPECT_NEAR(at(kLagRegressiveStability).value, -0.05, 1e-12);
  EXPECT_NE(at(kLagRegressiveStability).detail.find("coupled mode"), std::string::npos);
  EXPECT_NEAR(at(kLagProgressiveStability).value, -0.45, 1e-12);
  EXPECT_TRUE(at(kLagProgressiveStability).known && at(kLagProgressiveStability).feasible);
  // Not identified: unknown, never feasible, with the reason; the value is only a best guess.
  const ConstraintValue& lc = at(kLagCollectiveStability);
  EXPECT_FALSE(lc.known);
  EXPECT_FALSE(lc.feasible);
  EXPECT_NE(lc.detail.find("unknown"), std::string::npos);
  EXPECT_NE(lc.detail.find("20 %"), std::string::npos);
  EXPECT_TRUE(std::isfinite(lc.value));
  // Closed loop: the roll mode, not the exact zero of the heading command model nor a rotor mode.
  EXPECT_NEAR(c.back().value, -0.4, 1e-12);
  EXPECT_TRUE(c.back().known);
}

// The published anomaly design: every rotor constraint known, none the old -1 placeholder, eight
// distinct eigenvalues, and the design's feasibility counted from all thirteen.
TEST(StabilityConstraints, PublishedAnomalyDesignIsIdentified) {
  const Design d = testing::PublishedAnomalyDesign();
  const Evaluation ev = Evaluate(DefaultProblem(), d);
  ASSERT_TRUE(ev.ok()) << ev.message;
  EXPECT_EQ(ev.unknown_constraints, 0);
  std::vector<double> values;
  for (const ConstraintValue& c : ev.constraints) {
    if (c.kind != ConstraintKind::kRotorStability) continue;
    EXPECT_TRUE(c.known) << c.name << ": " << c.detail;
    EXPECT_NE(c.value, -1.0) << c.name;
    EXPECT_LT(c.value, 0.0) << c.name;
    EXPECT_EQ(c.detail.find("no rotor mode"), std::string::npos) << c.detail;
    values.push_back(c.value);
  }
  ASSERT_EQ(values.size(), 8u);  // the eight rotor groups, all of them checked above
  std::sort(values.begin(), values.end());
  EXPECT_EQ(std::adjacent_find(values.begin(), values.end()), values.end());
  for (const Mode& m : ev.closed_loop_modes.modes) {
    for (double p : m.group_participation) EXPECT_TRUE(std::isfinite(p)) << m.name;
  }
  EXPECT_EQ(
      ev.closed_loop_modes
          .modes[static_cast<std::size_t>(ev.closed_loop_modes[RotorGroup::kFlapRegressive].mode)]
          .name,
      "flap regressive");
}

}  // namespace
}  // namespace rotorhq
