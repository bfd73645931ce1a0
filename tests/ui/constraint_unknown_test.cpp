// A constraint that cannot be evaluated (a rotor mode that is not identified) is shown as unknown
// in the constraints panel: the unknown symbol, no margin, "unknown" as its value, kept among the
// rows shown when the panel is too short for all of them, and never counted as satisfied.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <sstream>

#include "tests/ui/synthetic_snapshot.hpp"
#include "tests/ui/test_support.hpp"
#include "ui/model/snapshot_builder.hpp"
#include "ui/panels/screen.hpp"

namespace rotorhq::ui {
namespace {

TEST(ConstraintUnknown, RowsFromAnEvaluationWithAnUnknownConstraint) {
  Evaluation ev = *testing::DefaultEvaluation();
  ConstraintValue& c = ev.constraints[DefaultConstraints().IndexOf(kFlapRegressiveStability)];
  c.known = false;
  c.feasible = false;
  c.value = -7.9;  // the best guess, which must not be shown
  c.detail = "unknown: the flap regressive mode is not identified: no mode of its own carries 20 %";
  Problem p;
  p.charts = testing::BuiltInCharts();
  const auto rows = ConstraintRows(p, ev, OptimizerSettings{});
  const ConstraintRow& r = rows[DefaultConstraints().IndexOf(kFlapRegressiveStability)];
  EXPECT_EQ(r.state, ConstraintState::kUnknown);
  EXPECT_TRUE(std::isnan(r.g));
  EXPECT_EQ(r.value_text, "unknown");
  EXPECT_NE(r.detail.find("not identified"), std::string::npos);
  EXPECT_EQ(rows[DefaultConstraints().IndexOf(kLagRegressiveStability)].state,
            ConstraintState::kSatisfied);
}

// A criterion the problem only checks keeps that class in its row (the panel shows it as "check"),
// taken from the problem's settings; every other row stays a hard constraint of the optimization.
TEST(ConstraintUnknown, RowsCarryTheProblemsClass) {
  Evaluation ev = *testing::DefaultEvaluation();
  const std::size_t checked = DefaultConstraints().IndexOf(kClosedLoopStability);
  Problem p;
  p.charts = testing::BuiltInCharts();
  p.constraints = StandardConstraints();  // the evaluation's: the paper's and the checked criteria
  p.settings.constraints.classes[std::string(kClosedLoopStability)] = ConstraintClass::kCheckOnly;
  const auto rows = ConstraintRows(p, ev, OptimizerSettings{});
  ASSERT_EQ(rows.size(), ev.constraints.size());
  const std::size_t paper = DefaultConstraints().size();
  for (std::size_t i = 0; i < rows.size(); ++i) {
    EXPECT_EQ(rows[i].cls, i == checked || i >= paper ? ConstraintClass::kCheckOnly
                                                      : ConstraintClass::kHard)
        << i;
  }
  Snapshot s = testing::SyntheticSnapshot();
  s.constraints = rows;
  s.status.out_of_date = false;
  const std::string text = Render(s, 160, 48).ToText();
  EXPECT_NE(text.find("check: reported only"), std::string::npos) << text;
}

// The last line of `text` that contains `what` ("" when none): a constraint's row in a panel.
std::string LastLineWith(const std::string& text, const std::string& what) {
  std::istringstream lines(text);
  std::string line, row;
  while (std::getline(lines, line)) {
    if (line.find(what) != std::string::npos) row = line;
  }
  return row;
}

TEST(ConstraintUnknown, PanelShowsItAsUnknownAndKeepsItInView) {
  Snapshot s = testing::SyntheticSnapshot();
  ConstraintRow& r = s.constraints[DefaultConstraints().IndexOf(kFlapRegressiveStability)];
  r.g = std::numeric_limits<double>::quiet_NaN();
  r.state = ConstraintState::kUnknown;
  r.value_text = "unknown";
  r.detail = "unknown: the flap regressive mode is not identified";
  // Short enough that most rows are hidden behind "N more".
  for (const Size size : {Size{60, 8}, Size{120, 20}}) {
    const std::string text = RenderPanel(PanelId::kConstraints, s, size, Frame::kBox).ToText();
    const std::string row = LastLineWith(text, "flap regr");
    ASSERT_FALSE(row.empty()) << text;
    EXPECT_NE(row.find("?"), std::string::npos) << row;
    EXPECT_EQ(row.find("✓"), std::string::npos) << row;
    EXPECT_EQ(row.find("7.9"), std::string::npos) << row;
    if (size.h == 8) {
      EXPECT_EQ(text.find("all satisfied"), std::string::npos) << text;
    }
  }
}

// A chart constraint whose metric is undefined (no point on the chart) counts as violated with the
// penalty g = +1: the row says "undefined", shows no margin ("n/a", not -1.000) and its detail says
// that +1 is a penalty, not a distance.
TEST(ConstraintUnknown, AnUndefinedChartPointShowsNoMargin) {
  Evaluation ev = *testing::DefaultEvaluation();
  Problem p;
  p.charts = testing::BuiltInCharts();
  ev.roll_quickness.defined = false;
  ev.roll_quickness.note = "no attitude change";
  const std::size_t i = DefaultConstraints().IndexOf(kRollQuickness);
  ev.constraints[i] = EvaluateConstraint(DefaultConstraints()[i], p, ev);
  const ConstraintValue& c = ev.constraints[i];
  EXPECT_TRUE(c.known);
  EXPECT_FALSE(c.feasible);
  EXPECT_EQ(c.value, 1.0);
  EXPECT_NE(c.detail.find("no attitude change; no point on the chart"), std::string::npos)
      << c.detail;
  EXPECT_NE(c.detail.find("a penalty, not a distance"), std::string::npos) << c.detail;
  const auto rows = ConstraintRows(p, ev, OptimizerSettings{});
  const ConstraintRow& r = rows[i];
  EXPECT_TRUE(r.undefined_point);
  EXPECT_EQ(r.value_text, "undefined");
  EXPECT_EQ(r.state, ConstraintState::kViolated);
  EXPECT_FALSE(rows[DefaultConstraints().IndexOf(kPitchQuickness)].undefined_point);
  Snapshot s = testing::SyntheticSnapshot();
  s.constraints = rows;
  s.status.out_of_date = false;
  const std::string text = RenderPanel(PanelId::kConstraints, s, {120, 30}, Frame::kBox).ToText();
  const std::string row = LastLineWith(text, "roll quick");
  ASSERT_FALSE(row.empty()) << text;
  EXPECT_NE(row.find("n/a"), std::string::npos) << row;
  EXPECT_EQ(row.find("1.000"), std::string::npos) << row;
}

// A quickness gradient that fell back from its low-order method to `full` in the step to the design
// shown: the row's gradient column says "full*" and its detail the reason; other rows, and rows of
// a record without fallbacks, are as before.
// The default problem with the built-in charts, and optimizer settings with `method` on both axes.
Problem ChartedProblem() {
  Problem p;
  p.charts = testing::BuiltInCharts();
  return p;
}
OptimizerSettings BothAxes(GradientMethod method) {
  OptimizerSettings st;
  st.roll_quickness_gradient = st.pitch_quickness_gradient = method;
  return st;
}

TEST(ConstraintFallback, RowsShowTheFallbackOfTheRecord) {
  const Evaluation ev = *testing::DefaultEvaluation();
  const Problem p = ChartedProblem();
  const OptimizerSettings st = BothAxes(GradientMethod::kSs4);
  IterationRecord rec;
  rec.fallbacks.push_back(
      {"roll quickness", "ss4", "the baseline low-order model fails the accuracy guard"});
  const auto rows = ConstraintRows(p, ev, st, &rec);
  EXPECT_EQ(rows[DefaultConstraints().IndexOf(kRollQuickness)].gradient, "full*");
  EXPECT_NE(rows[DefaultConstraints().IndexOf(kRollQuickness)].detail.find(
                "ss4 failed, full gradient used: the baseline"),
            std::string::npos)
      << rows[DefaultConstraints().IndexOf(kRollQuickness)].detail;
  EXPECT_EQ(rows[DefaultConstraints().IndexOf(kPitchQuickness)].gradient, "ss4");
  EXPECT_TRUE(rows[DefaultConstraints().IndexOf(kPitchQuickness)].fallback.empty());
  const auto plain = ConstraintRows(p, ev, st, nullptr);
  EXPECT_EQ(plain[DefaultConstraints().IndexOf(kRollQuickness)].gradient, "ss4");
  // In the panel the marker is in the gradient column at every width, the reason where the detail
  // column fits.
  Snapshot s = testing::SyntheticSnapshot();
  s.constraints[DefaultConstraints().IndexOf(kRollQuickness)].gradient = "full*";
  s.constraints[DefaultConstraints().IndexOf(kRollQuickness)].detail =
      rows[DefaultConstraints().IndexOf(kRollQuickness)].detail;
  for (const Size size : {Size{60, 20}, Size{120, 20}}) {
    const std::string text = RenderPanel(PanelId::kConstraints, s, size, Frame::kBox).ToText();
    const std::string row = LastLineWith(text, "roll quick");
    ASSERT_FALSE(row.empty()) << text;
    EXPECT_NE(row.find("full*"), std::string::npos) << row;
    if (size.w == 120) {
      EXPECT_NE(row.find("ss4 failed"), std::string::npos) << row;
    }
  }
}

// With the exact method on both axes the linearization's rows are exact too (the grad column says
// so, not "fd"); with any other method they are differenced; an exact row that fell back says "fd*".
TEST(ConstraintFallback, RowsSayWhichRowsTheExactMethodDifferentiatesExactly) {
  const Evaluation ev = *testing::DefaultEvaluation();
  const Problem p = ChartedProblem();
  OptimizerSettings st = BothAxes(GradientMethod::kExact);
  auto row = [&](const std::vector<ConstraintRow>& rows, std::string_view id) {
    return rows[DefaultConstraints().IndexOf(id)];
  };
  const auto exact = ConstraintRows(p, ev, st);
  for (std::string_view id : {kRollQuickness, kRollBandwidth, kLagRegressiveStability,
                              kClosedLoopStability, kPitchAttitudeHold})
    EXPECT_EQ(row(exact, id).gradient, "exact") << id;
  st.pitch_quickness_gradient = GradientMethod::kFull;
  const auto mixed = ConstraintRows(p, ev, st);
  EXPECT_EQ(row(mixed, kRollBandwidth).gradient, "fd");
  EXPECT_EQ(row(mixed, kPitchQuickness).gradient, "full");
  st.pitch_quickness_gradient = GradientMethod::kExact;
  IterationRecord rec;
  rec.fallbacks.push_back({std::string(kRollBandwidth), "exact", "the phase is stationary"});
  const auto fell = ConstraintRows(p, ev, st, &rec);
  EXPECT_EQ(row(fell, kRollBandwidth).gradient, "fd*");
  EXPECT_NE(row(fell, kRollBandwidth).detail.find("exact failed, finite differences used"),
            std::string::npos)
      << row(fell, kRollBandwidth).detail;
}

}  // namespace
}  // namespace rotorhq::ui
