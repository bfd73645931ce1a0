// The screen of a real evaluation of the default design: every panel is present and the numbers on
// it are the Evaluation's (structure, not a golden file: the physics may move the numbers).
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <chrono>

#include "core/design/gradient.hpp"
#include "core/hq/metrics.hpp"
#include "tests/ui/test_support.hpp"
#include "ui/model/snapshot_builder.hpp"
#include "ui/panels/screen.hpp"
#include "ui/render/format.hpp"

namespace rotorhq::ui {
namespace {

struct RealScreen {
  std::shared_ptr<const Evaluation> ev = testing::DefaultEvaluation();
  Workbench wb{NewDocument(), testing::BuiltInCharts(), "default.json"};
  ViewState view;
  std::optional<ModelResponses> overlay;
  Snapshot Build(DisplayCaps caps = {}) {
    overlay = MakeLinearizedOverlay()->Compute(*wb.problem(), *ev, wb.settings());
    SnapshotSources src;
    src.workbench = &wb;
    src.view = &view;
    src.shown_design = wb.design();
    src.evaluation = ev.get();
    src.overlay = overlay ? &*overlay : nullptr;
    src.display = caps;
    return BuildSnapshot(src);
  }
};

bool Contains(const std::string& hay, const std::string& needle) {
  return hay.find(needle) != std::string::npos;
}

TEST(RealEvaluation, SnapshotCarriesTheEvaluation) {
  RealScreen r;
  ASSERT_TRUE(r.ev->ok()) << r.ev->message;
  const Snapshot s = r.Build();
  ASSERT_EQ(s.design.size(), static_cast<std::size_t>(kNumDesignVariables));
  EXPECT_DOUBLE_EQ(s.design[kFlapStiffness].value, DefaultDesign()[kFlapStiffness]);
  ASSERT_TRUE(s.design[kFlapStiffness].coupled_frequency_per_rev);
  EXPECT_DOUBLE_EQ(*s.design[kFlapStiffness].coupled_frequency_per_rev,
                   r.ev->frequencies.flap_per_rev);
  ASSERT_TRUE(s.design[kLagStiffness].coupled_frequency_per_rev);
  EXPECT_DOUBLE_EQ(*s.design[kLagStiffness].coupled_frequency_per_rev,
                   r.ev->frequencies.lag_per_rev);
  EXPECT_FALSE(s.design[kGainRoll].coupled_frequency_per_rev);

  // The criteria beyond the paper read as what they are, checked only: the heave fit's T and tau,
  // the coupling ratio, and yaw quickness differenced as a whole evaluation ("check" while it is
  // not a constraint).
  for (const ConstraintRow& row : s.constraints) {
    if (row.name == kHeaveResponse) {
      EXPECT_EQ(row.value_text,
                fmt::format("T {:.2f} s, τ {:.2f} s", r.ev->heave.t_hdot1_s, r.ev->heave.tau_heq_s));
    }
    if (row.name == kPitchDueToRoll) {
      EXPECT_EQ(row.value_text, fmt::format("ratio {:.3f}", *r.ev->pitch_due_to_roll.ratio));
    }
    if (row.name == kRollQuickness || row.name == kPitchQuickness) {
      EXPECT_EQ(row.cls, ConstraintClass::kHard);
    }
    if (row.name == kYawQuickness) {
      EXPECT_EQ(row.cls, ConstraintClass::kCheckOnly);
    }
  }
  ASSERT_EQ(s.charts.size(), 6u);  // the four of the paper, then yaw quickness and bandwidth
  const ChartEvaluation* ces[4] = {&r.ev->roll_quickness, &r.ev->pitch_quickness,
                                   &r.ev->roll_bandwidth_chart, &r.ev->pitch_bandwidth_chart};
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(s.charts[i].chart.id, ces[i]->chart_id);
    EXPECT_EQ(s.charts[i].has_point, ces[i]->defined);
    EXPECT_DOUBLE_EQ(s.charts[i].point.x, ces[i]->point.x);
    EXPECT_DOUBLE_EQ(s.charts[i].point.y, ces[i]->point.y);
    EXPECT_DOUBLE_EQ(s.charts[i].g, ces[i]->distance.g);
    EXPECT_DOUBLE_EQ(s.charts[i].foot.x, ces[i]->distance.foot.x);
    EXPECT_EQ(s.charts[i].level, ces[i]->level.level);
  }
  ASSERT_EQ(s.constraints.size(), r.ev->constraints.size());
  for (std::size_t i = 0; i < s.constraints.size(); ++i) {
    EXPECT_DOUBLE_EQ(s.constraints[i].g, r.ev->constraints[i].value);
    EXPECT_EQ(s.constraints[i].state == ConstraintState::kViolated, !r.ev->constraints[i].feasible)
        << i;
  }
  EXPECT_EQ(s.summary.feasible, r.ev->feasible);
  EXPECT_DOUBLE_EQ(s.summary.control_effort, r.ev->control_effort);
  // The time history is the roll manoeuvre, attitude from trim in degrees, with the linear overlay.
  ASSERT_EQ(s.time_history.channels.size(), 3u);
  const TimeChannel& phi = s.time_history.channels[0];
  ASSERT_EQ(phi.primary.y.size(), r.ev->roll.simulation.time_s.size());
  const double phi_end =
      (r.ev->roll.simulation.states(r.ev->roll.simulation.states.rows() - 1, kPhi) -
       r.ev->trim.state[kPhi]) *
      180.0 / 3.14159265358979323846;
  EXPECT_NEAR(phi.primary.y.back(), phi_end, 1e-9);
  ASSERT_TRUE(phi.overlay);
  // The overlay is the linearization: close to the nonlinear response for this 20 deg step (within
  // 1 deg).
  EXPECT_NEAR(phi.overlay->y[200], phi.primary.y[200], 1.0);
}

TEST(RealEvaluation, FramesShowPanelsAndNumbers) {
  RealScreen r;
  for (Size size : {Size{80, 24}, Size{160, 48}}) {
    // The layout the workbench starts with at this size: one chart on a small terminal, the grid on
    // a large one.
    r.view.chart_layout = size.w >= 120 ? ChartLayout::kGrid : ChartLayout::kSingle;
    const Snapshot s = r.Build();
    const std::string text = Render(s, size.w, size.h).ToText();
    SCOPED_TRACE(fmt::format("{}x{}\n{}", size.w, size.h, text));
    EXPECT_TRUE(Contains(text, "Design variables"));
    EXPECT_TRUE(Contains(text, "Constraints"));
    EXPECT_TRUE(Contains(text, "Level 1"));
    EXPECT_TRUE(Contains(text, "PROVISIONAL"));  // the roll charts are grade C
    EXPECT_TRUE(Contains(text, "\u2800") || Contains(text, "\xe2\xa0") ||
                Contains(text, "\xe2\xa1"));  // Braille
    // The design's numbers.
    EXPECT_TRUE(Contains(text, FormatValue(DefaultDesign()[kFlapStiffness])));
    EXPECT_TRUE(Contains(text, FormatFixed(r.ev->frequencies.flap_per_rev, 3) + "/rev"));
    // The roll-quickness read-out: g and the point.
    EXPECT_TRUE(Contains(text, "g " + FormatFixed(r.ev->roll_quickness.distance.g, 3)));
    EXPECT_TRUE(Contains(
        text, FormatFixed(r.ev->roll_quickness.point.x * 180.0 / 3.14159265358979323846, 1)));
    // The margin of the roll-quickness constraint.
    EXPECT_TRUE(Contains(text, FormatFixed(-ConstraintValueOf(*r.ev, kRollQuickness).value, 3)));
  }
  const std::string wide = Render(r.Build(), 160, 48).ToText();
  EXPECT_TRUE(Contains(wide, "Time history: roll manoeuvre"));
  EXPECT_TRUE(Contains(wide, "Optimizer"));
  EXPECT_TRUE(Contains(wide, "linear 34-state"));
  for (std::string_view name : ConstraintNames()) {
    EXPECT_TRUE(Contains(wide, std::string(name))) << name;
  }
}

TEST(RealEvaluation, AsciiMonochromeFrameIsAsciiAndStillMarksStates) {
  RealScreen r;
  const Snapshot s = r.Build({false, false});
  const CellBuffer b = Render(s, 160, 48);
  const std::string text = b.ToText();
  for (char c : text) ASSERT_LT(static_cast<unsigned char>(c), 0x80);
  for (int y = 0; y < b.height(); ++y)
    for (int x = 0; x < b.width(); ++x) ASSERT_EQ(b.at(x, y).style.fg, Color::kDefault);
  // Every constraint row shown carries the symbol of its state, without colour: 'X' violated, '!'
  // active (within kActiveBand of the boundary), '+' satisfied.
  int checked = 0;
  for (std::size_t i = 0; i < r.ev->constraints.size(); ++i) {
    const auto& c = r.ev->constraints[i];
    const std::string name = c.name;  // (the evaluation has more than the paper's names)
    bool shown = false;
    for (const char* g : {"X ", "! ", "+ "}) shown |= Contains(text, g + name);
    if (!shown) continue;  // folded into the "N more" line
    const char* want = !c.feasible ? "X " : (c.value > -kActiveBand ? "! " : "+ ");
    EXPECT_TRUE(Contains(text, want + name)) << want << name;
    ++checked;
  }
  EXPECT_GE(checked, 4);
}

TEST(RealEvaluation, RenderingIsFast) {
  // Not a timing assertion (that is bench/ui_latency_bench.cpp): a sanity bound against accidental
  // quadratic work, generous enough for sanitizer builds.
  RealScreen r;
  const Snapshot s = r.Build();
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < 10; ++i) Render(s, 160, 48);
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count() / 10;
  EXPECT_LT(ms, 250.0);
}

}  // namespace
}  // namespace rotorhq::ui

namespace rotorhq::ui {
namespace {

// The low-order overlay is the model the quickness gradient differences: the quickness of its
// curves is LowOrderChartPoint's chart point (the gradient code's own computation), for each fitted
// form.
TEST(LowOrderOverlay, CurvesAreTheGradientsModel) {
  Problem p;
  p.charts = testing::BuiltInCharts();
  const auto ev = testing::DefaultEvaluation();
  for (GradientMethod m : {GradientMethod::kTf3, GradientMethod::kTf21, GradientMethod::kSs10}) {
    OptimizerSettings st;
    st.roll_quickness_gradient = st.pitch_quickness_gradient = m;
    const auto ov = MakeLowOrderOverlay()->Compute(p, *ev, st);
    ASSERT_TRUE(ov);
    SCOPED_TRACE(std::string(ToString(m)));
    EXPECT_NE(ov->roll.label.find(std::string(ToString(m))), std::string::npos) << ov->roll.label;
    ASSERT_FALSE(ov->roll.t_s.empty()) << ov->roll.note;
    const hq::QuicknessResult q =
        hq::ComputeQuickness(ExtremaFromSamples(ov->roll.t_s, ov->roll.attitude_rad),
                             ExtremaFromSamples(ov->roll.t_s, ov->roll.rate_rad_s), 0.0);
    const LowOrderPoint lp = LowOrderChartPoint(
        ev->linearization.closed_loop, m, LegOf(kRollQuickness), p, GradientOptions{}, nullptr);
    ASSERT_TRUE(lp.ok) << lp.message;
    ASSERT_TRUE(q.quickness_per_s);
    // Same model, same input: the curves' sampled extrema (parabolic, O(dt^3)) agree with the
    // gradient's exact ones to well below what another model would give.
    EXPECT_NEAR(q.delta_min_rad, lp.point.x, 1e-5 * std::max(1.0, std::abs(lp.point.x)));
    EXPECT_NEAR(*q.quickness_per_s, lp.point.y, 1e-5 * std::max(1.0, lp.point.y));
    EXPECT_EQ(ov->roll.swashplate_rad.empty(),
              m != GradientMethod::kSs10);  // only a condensed model has one
  }
}

TEST(LowOrderOverlay, AModelThatCannotBeFormedIsANoteNotCurves) {
  Problem p;
  p.charts = testing::BuiltInCharts();
  OptimizerSettings st;
  st.roll_quickness_gradient = st.pitch_quickness_gradient = GradientMethod::kSs4;
  // A closed loop whose roll rate diverges: its condensation is unstable (as in
  // GradientAtDefault.UnstableCondensedModelIsAReportedFailure).
  Evaluation ev = *testing::DefaultEvaluation();
  ev.linearization.closed_loop.A(kP, kP) += 60.0;
  const auto ov = MakeLowOrderOverlay()->Compute(p, ev, st);
  ASSERT_TRUE(ov);
  const LowOrderPoint lp = LowOrderChartPoint(ev.linearization.closed_loop, GradientMethod::kSs4,
                                              LegOf(kRollQuickness), p, GradientOptions{}, nullptr);
  // The overlay draws no curves and says why.
  ASSERT_FALSE(lp.ok);
  EXPECT_TRUE(ov->roll.t_s.empty());
  EXPECT_NE(ov->roll.note.find("unstable"), std::string::npos) << ov->roll.note;
}

TEST(LowOrderOverlay, FullMethodsShowTheLinearization) {
  Problem p;
  p.charts = testing::BuiltInCharts();
  OptimizerSettings st;
  st.roll_quickness_gradient = GradientMethod::kFull;
  const auto ov = MakeLowOrderOverlay()->Compute(p, *testing::DefaultEvaluation(), st);
  ASSERT_TRUE(ov);
  EXPECT_EQ(ov->roll.label, "linear 34-state");
  EXPECT_FALSE(ov->roll.swashplate_rad.empty());
  EXPECT_NE(ov->pitch.label.find("tf3"), std::string::npos);
}

}  // namespace
}  // namespace rotorhq::ui

namespace rotorhq::ui {
namespace {

// The overlay's condensed model is the gradient's: asking BuildLowOrderModel for the swashplate
// output as well changes neither the dynamics nor the attitude and rate rows, and the stability
// verdict is the one LowOrderChartPoint reports.
TEST(LowOrderOverlay, TheSwashplateOutputLeavesTheGradientsModelAsItIs) {
  const Evaluation& ev = *testing::DefaultEvaluation();
  const LinearModel& cl = ev.linearization.closed_loop;
  for (GradientMethod m : {GradientMethod::kSs4, GradientMethod::kSs10, GradientMethod::kSs14}) {
    const QuicknessLeg leg = LegOf(kRollQuickness);
    const LowOrderModel plain = BuildLowOrderModel(cl, m, leg, GradientOptions{}, nullptr);
    const LowOrderModel with_swash =
        BuildLowOrderModel(cl, m, leg, GradientOptions{}, nullptr, {kNumStates + 1});
    ASSERT_TRUE(plain.ok) << plain.message;
    ASSERT_TRUE(with_swash.ok) << with_swash.message;
    EXPECT_EQ(plain.split_radius_rad_s, with_swash.split_radius_rad_s);
    EXPECT_EQ((plain.model.A - with_swash.model.A).cwiseAbs().maxCoeff(), 0.0) << ToString(m);
    EXPECT_EQ((plain.model.B - with_swash.model.B).cwiseAbs().maxCoeff(), 0.0) << ToString(m);
    ASSERT_EQ(with_swash.model.C.rows(), 3);
    EXPECT_EQ((plain.model.C - with_swash.model.C.topRows(2)).cwiseAbs().maxCoeff(), 0.0);
    EXPECT_EQ(plain.input, leg.input);
  }
  // An unstable condensation: the builder and the chart point give the same reason.
  Evaluation bad = ev;
  bad.linearization.closed_loop.A(kP, kP) += 60.0;
  const LowOrderModel low = BuildLowOrderModel(bad.linearization.closed_loop, GradientMethod::kSs4,
                                               LegOf(kRollQuickness), GradientOptions{}, nullptr);
  Problem p;
  p.charts = testing::BuiltInCharts();
  const LowOrderPoint lp = LowOrderChartPoint(bad.linearization.closed_loop, GradientMethod::kSs4,
                                              LegOf(kRollQuickness), p, GradientOptions{}, nullptr);
  EXPECT_FALSE(low.ok);
  EXPECT_EQ(low.message, lp.message);
  EXPECT_NE(low.message.find("unstable"), std::string::npos) << low.message;
}

}  // namespace
}  // namespace rotorhq::ui
