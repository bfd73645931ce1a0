// The workbench's specification classes and design margin: the class and on-off keys and the
// margin prompt edit the problem (undoably, re-evaluated); the rows show the class and the margins
// to both boundaries; the charts draw the shifted Level 1 boundary; the summary names the phase.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>

#include "core/hq/normalize.hpp"
#include "tests/ui/bench.hpp"
#include "tests/ui/synthetic_snapshot.hpp"
#include "tests/ui/test_support.hpp"
#include "ui/app/controller.hpp"
#include "ui/panels/screen.hpp"
#include "ui/render/theme.hpp"

namespace rotorhq::ui {
namespace {

struct Bench : testing::Bench {
  Bench()
      : testing::Bench(NewDocument(), "",
                       testing::BenchSetup().Unavailable("not in this build")) {}
  const ConstraintSettings& constraints() const {
    return ctl->workbench().problem()->settings.constraints;
  }
  ConstraintClass ClassOfId(std::string_view id) const {
    return ClassOf(*ctl->workbench().problem()->constraints.Find(id), constraints());
  }
};

// J selects pitch quickness (the second row); c cycles its class through every class back to hard,
// C goes back; each is an undoable edit of the problem that the session saves.
TEST(ConstraintClasses, ClassKeysCycleAndUndo) {
  Bench b;
  b.Settle();
  EXPECT_FALSE(b.ctl->workbench().modified());
  const auto before = b.ctl->workbench().problem();
  b.Keys("J");
  EXPECT_EQ(b.ctl->view().selected_constraint, 1);
  EXPECT_NE(b.ctl->message().find("pitch quickness: hard"), std::string::npos) << b.ctl->message();
  b.Keys("c");
  EXPECT_EQ(b.ClassOfId(kPitchQuickness), ConstraintClass::kSoft);
  EXPECT_EQ(b.ctl->workbench().document().problem.constraints.classes.at("pitch quickness"),
            ConstraintClass::kSoft);
  EXPECT_NE(b.ctl->workbench().problem(), before);  // rebuilt
  EXPECT_TRUE(b.ctl->workbench().modified());
  b.Keys("c");
  EXPECT_EQ(b.ClassOfId(kPitchQuickness), ConstraintClass::kObjective);
  b.Keys("c");
  EXPECT_EQ(b.ClassOfId(kPitchQuickness), ConstraintClass::kCheckOnly);
  b.Keys("c");
  EXPECT_EQ(b.ClassOfId(kPitchQuickness), ConstraintClass::kHard);
  // Back at the default: the session keeps no entry for it.
  EXPECT_TRUE(b.constraints().classes.empty());
  b.Keys("C");
  EXPECT_EQ(b.ClassOfId(kPitchQuickness), ConstraintClass::kCheckOnly);
  b.Keys("uuuuu");
  EXPECT_EQ(b.ClassOfId(kPitchQuickness), ConstraintClass::kHard);
  EXPECT_EQ(b.ctl->workbench().problem(), before);  // undo gives back the very problem
  b.Keys("uu");
  EXPECT_NE(b.ctl->message().find("nothing to undo"), std::string::npos);
  b.ctl->HandleKey(Key::Char(kCtrlR));
  EXPECT_EQ(b.ClassOfId(kPitchQuickness), ConstraintClass::kSoft);
}

// The class edit is re-evaluated: the evaluation the panels show afterwards is of the new problem
// (its value carries the class), and a check-only constraint no longer counts in the feasibility.
TEST(ConstraintClasses, AClassEditIsEvaluatedForTheNewProblem) {
  Bench b;
  b.Settle();
  b.Keys("Jc");
  const Snapshot stale = b.Snap();
  EXPECT_TRUE(stale.status.out_of_date);  // the old problem's evaluation, dimmed
  EXPECT_EQ(stale.constraints[1].cls, ConstraintClass::kSoft);  // the class is the new one at once
  b.Settle();
  const EvaluationResult* r = b.ctl->Cached(b.design());
  ASSERT_NE(r, nullptr);
  ASSERT_TRUE(r->evaluation && r->evaluation->ok());
  EXPECT_EQ(r->problem, b.ctl->workbench().problem());
  const std::size_t pq = b.ctl->workbench().problem()->constraints.IndexOf(kPitchQuickness);
  EXPECT_EQ(r->evaluation->constraints[pq].cls, ConstraintClass::kSoft);
  EXPECT_FALSE(b.Snap().status.out_of_date);
}

TEST(ConstraintClasses, OnOffKeyIsUndoableAndTheRowSaysOff) {
  Bench b;
  b.Settle();
  b.Keys("e");  // the first row: roll quickness
  EXPECT_EQ(b.constraints().off.count("roll quickness"), 1u);
  EXPECT_NE(b.ctl->message().find("roll quickness switched off"), std::string::npos);
  b.Settle();
  const Snapshot s = b.Snap();
  EXPECT_FALSE(s.constraints[0].on);
  EXPECT_EQ(s.constraints[0].value_text, "off");
  EXPECT_TRUE(std::isnan(s.constraints[0].g));
  EXPECT_FALSE(s.charts[0].has_point);
  const std::string text = Render(s, 160, 48).ToText();
  EXPECT_NE(text.find("off"), std::string::npos);
  b.Keys("e");
  EXPECT_TRUE(b.constraints().off.empty());
  b.Keys("e");
  b.Keys("u");
  EXPECT_TRUE(b.constraints().off.empty());
}

TEST(ConstraintClasses, TheMarginPromptIsValidated) {
  Bench b;
  b.Settle();
  b.Keys("M");
  ASSERT_TRUE(b.ctl->prompting());
  EXPECT_NE(b.Snap().prompt.label.find("design margin [%]"), std::string::npos);
  b.Type("60");
  EXPECT_TRUE(b.ctl->prompting());  // refused: the prompt stays open with the reason
  EXPECT_EQ(b.Snap().prompt.error,
            "the design margin must be between 0 and 50 % (of the Level 1-2 width).");
  EXPECT_EQ(b.Snap().prompt.error_short, "0 .. 50 %");
  b.ctl->HandleKey(Key::Char(kCtrlU));
  b.Type("-1");
  EXPECT_TRUE(b.ctl->prompting());
  b.ctl->HandleKey(Key::Char(kCtrlU));
  b.Type("ten");
  EXPECT_TRUE(b.ctl->prompting());
  EXPECT_FALSE(b.Snap().prompt.error.empty());
  EXPECT_EQ(b.constraints().design_margin, 0.0);
  b.ctl->HandleKey(Key::Char(kCtrlU));
  b.Type("12.5");
  EXPECT_FALSE(b.ctl->prompting());
  EXPECT_DOUBLE_EQ(b.constraints().design_margin, 0.125);
  EXPECT_DOUBLE_EQ(b.ctl->workbench().document().problem.constraints.design_margin, 0.125);
  b.Keys("u");
  EXPECT_EQ(b.constraints().design_margin, 0.0);
  // The workbench refuses out-of-range margins itself, too.
  Workbench wb(NewDocument(), testing::BuiltInCharts(), "");
  EXPECT_TRUE(wb.SetDesignMargin(0.51).has_value());
  EXPECT_TRUE(wb.SetDesignMargin(std::nan("")).has_value());
  EXPECT_FALSE(wb.CanUndo());
}

// With a 10 % margin each row gives the margin to the real Level 1 boundary and to the shifted one:
// -100 normalized and -100 (normalized + m) for a chart constraint; -g to the real and to the
// multiplied requirement for a rotor stability, in 1/s.
TEST(ConstraintClasses, RowsShowTheMarginsToBothBoundaries) {
  Bench b;
  b.Settle();
  b.Keys("M");
  b.Type("10");
  b.Settle();
  const EvaluationResult* r = b.ctl->Cached(b.design());
  ASSERT_NE(r, nullptr);
  const Evaluation& ev = *r->evaluation;
  const Snapshot s = b.Snap();
  EXPECT_DOUBLE_EQ(s.summary.design_margin, 0.1);
  const auto& reg = b.ctl->workbench().problem()->constraints;
  const ConstraintValue& rq = ev.constraints[reg.IndexOf(kRollQuickness)];
  ASSERT_TRUE(rq.normalized);
  auto pct = [](double v) {
    const double x = std::round(v);
    return fmt::format("{:+.0f}", x == 0 ? 0.0 : x);
  };
  const ConstraintRow& row = s.constraints[reg.IndexOf(kRollQuickness)];
  EXPECT_EQ(row.margins, fmt::format("L1 {} % / shifted {} %", pct(-100 * *rq.normalized),
                                     pct(-100 * (*rq.normalized + 0.1))));
  const ConstraintValue& lag = ev.constraints[reg.IndexOf(kLagRegressiveStability)];
  EXPECT_FALSE(lag.normalized);
  EXPECT_NEAR(lag.value - lag.boundary_value, 0.1 * lag.margin_unit, 1e-12);
  const ConstraintRow& lag_row = s.constraints[reg.IndexOf(kLagRegressiveStability)];
  EXPECT_EQ(lag_row.margins, fmt::format("L1 {:+.3f} / shifted {:+.3f} 1/s", -lag.boundary_value,
                                         -lag.value));
  EXPECT_EQ(row.margins_short, fmt::format("{} / {} %", pct(-100 * *rq.normalized),
                                           pct(-100 * (*rq.normalized + 0.1))));
  // On the wide screen both margins (the short form beside the physical values) and the class
  // are in the row.
  const std::string text = Render(s, 160, 48).ToText();
  EXPECT_NE(text.find("L1 / shifted"), std::string::npos) << text;
  EXPECT_NE(text.find(row.margins_short), std::string::npos) << text;
  EXPECT_NE(text.find("margin 10 %"), std::string::npos);
  EXPECT_NE(text.find("hard"), std::string::npos);
  EXPECT_NE(text.find("check"), std::string::npos);
}

// The chart draws the shifted Level 1 boundary, in its own colour and labelled, only with a margin.
TEST(ConstraintClasses, TheChartDrawsTheShiftedBoundary) {
  Snapshot s = testing::SyntheticSnapshot();
  s.chart_layout = ChartLayout::kSingle;
  s.focused_chart = 0;
  const Theme& th = ThemeFor(true);
  auto count_shifted = [&](const CellBuffer& buf) {
    int n = 0;
    for (int y = 0; y < buf.height(); ++y)
      for (int x = 0; x < buf.width(); ++x)
        if (buf.at(x, y).style.fg == th.boundary1_shifted) ++n;
    return n;
  };
  const CellBuffer plain = Render(s, 160, 48);
  EXPECT_EQ(plain.ToText().find("L1-10%"), std::string::npos);
  EXPECT_EQ(count_shifted(plain), 0);
  s.charts[0].design_margin = 0.1;
  s.charts[0].shifted_level1 = hq::ShiftedLevel1Boundary(s.charts[0].chart, 0.1);
  ASSERT_FALSE(s.charts[0].shifted_level1.empty());
  const CellBuffer shifted = Render(s, 160, 48);
  EXPECT_NE(shifted.ToText().find("L1-10%"), std::string::npos) << shifted.ToText();
  EXPECT_GT(count_shifted(shifted), 10);
}

// The summary names the phase of the design (ObjectivePhaseOf), and the soft constraints an
// optimizer run gave up on.
TEST(ConstraintClasses, ThePhaseIsTheDesignsOwn) {
  Bench b;
  b.Settle();
  const EvaluationResult* r = b.ctl->Cached(b.design());
  ASSERT_NE(r, nullptr);
  EXPECT_EQ(b.Snap().summary.phase, ToString(ObjectivePhaseOf(*r->evaluation)));
  EXPECT_TRUE(b.Snap().summary.phase == "feasibility" || b.Snap().summary.phase == "objective");
  Evaluation ev = *r->evaluation;
  ConstraintValue& pq = ev.constraints[1];
  pq.cls = ConstraintClass::kSoft;
  pq.known = true;
  pq.value = 0.2;
  EXPECT_EQ(SoftUnmetNames(ev), "pitch quickness");
  Snapshot s = testing::SyntheticSnapshot();
  s.summary.feasible = true;
  s.summary.phase = "objective";
  s.summary.soft_unmet = "pitch quickness";
  s.status.out_of_date = false;
  const std::string text = Render(s, 160, 48).ToText();
  EXPECT_NE(text.find("phase objective  soft unmet: pitch quickness"), std::string::npos) << text;
}

}  // namespace
}  // namespace rotorhq::ui
