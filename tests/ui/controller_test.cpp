// The controller driven by keys, with a synchronous evaluator running the real Evaluate(): edits,
// undo, exact values, steps, history browsing and restoring, quitting, the optimizer keys, save and
// reopen.
#include "ui/app/controller.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <thread>

#include "tests/ui/bench.hpp"
#include "tests/ui/test_support.hpp"
#include "ui/panels/panels.hpp"
#include "ui/panels/screen.hpp"

namespace rotorhq::ui {
namespace {

using testing::SyncEvaluator;

struct Bench : testing::Bench {
  explicit Bench(WorkbenchDocument doc = NewDocument(), std::string path = "")
      : testing::Bench(std::move(doc), std::move(path),
                       testing::BenchSetup().Unavailable("not in this build")) {}
};

TEST(Controller, FirstPollAsksForTheShownDesign) {
  Bench b;
  EXPECT_TRUE(b.ctl->Poll());
  ASSERT_TRUE(b.evaluator.InFlight());
  EXPECT_EQ(*b.evaluator.InFlight(), DefaultDesign());
  b.Settle();
  ASSERT_NE(b.ctl->Cached(DefaultDesign()), nullptr);
  EXPECT_EQ(b.ctl->workbench().history().size(), 1u);  // the start design is recorded
  EXPECT_FALSE(b.ctl->workbench().modified());         // but evaluating alone is not an edit
}

TEST(Controller, NudgeUndoRedo) {
  Bench b;
  b.Settle();
  b.Key(Key::Code::kUp);  // wraps to a_r (the yaw pole, the last row)
  b.Key(Key::Code::kUp);  // R (coupling)
  b.Key(Key::Code::kUp);  // k_zeta
  b.Key(Key::Code::kUp);  // k_beta
  EXPECT_EQ(b.ctl->view().selected, kFlapStiffness);
  const double k0 = b.design()[kFlapStiffness];
  b.Keys("++");
  EXPECT_DOUBLE_EQ(b.design()[kFlapStiffness], k0 + 2 * DesignTable()[kFlapStiffness].nudge_step);
  EXPECT_TRUE(b.ctl->workbench().modified());
  b.Keys("-");
  EXPECT_DOUBLE_EQ(b.design()[kFlapStiffness], k0 + DesignTable()[kFlapStiffness].nudge_step);
  b.Keys("uuu");
  EXPECT_DOUBLE_EQ(b.design()[kFlapStiffness], k0);
  b.ctl->HandleKey(Key::Char(kCtrlR));
  EXPECT_DOUBLE_EQ(b.design()[kFlapStiffness], k0 + DesignTable()[kFlapStiffness].nudge_step);
  EXPECT_NE(b.ctl->message().find("redid k_beta"), std::string::npos) << b.ctl->message();
}

TEST(Controller, StepKeysScaleTheNudge) {
  Bench b;
  const double base = DesignTable()[kGainRoll].nudge_step;
  b.Keys("]+");
  EXPECT_NEAR(b.design()[kGainRoll], DefaultDesign()[kGainRoll] + 10 * base, 1e-12);
  b.Keys("[[-");
  EXPECT_NEAR(b.design()[kGainRoll], DefaultDesign()[kGainRoll] + 10 * base - 0.1 * base, 1e-12);
}

TEST(Controller, NudgeStopsAtTheBound) {
  Bench b;
  b.Key(Key::Code::kUp);  // wraps to a_r
  b.Key(Key::Code::kUp);  // R = 0.90, upper bound 1.0, step 0.02
  b.Keys("++++++");       // 0.92 .. 1.00, then at the bound
  EXPECT_DOUBLE_EQ(b.design()[kCoupling], 1.0);
  EXPECT_NE(b.ctl->message().find("upper bound"), std::string::npos) << b.ctl->message();
  EXPECT_EQ(b.ctl->severity(), Severity::kWarning);
}

TEST(Controller, ExactValuesAreValidated) {
  Bench b;
  b.Key(Key::Code::kUp);  // a_r
  b.Key(Key::Code::kUp);  // R
  b.Key(Key::Code::kUp);  // k_zeta
  b.Key(Key::Code::kUp);  // k_beta
  b.Key(Key::Code::kEnter);
  ASSERT_TRUE(b.ctl->prompting());
  b.Keys("abc");
  b.Key(Key::Code::kEnter);
  ASSERT_TRUE(b.ctl->prompting());  // rejected, the prompt stays for a correction
  Snapshot s = b.ctl->MakeSnapshot({}, 0);
  EXPECT_EQ(s.prompt.error, "'abc' is not a number");
  EXPECT_EQ(b.design(), DefaultDesign());
  for (int i = 0; i < 3; ++i) b.Key(Key::Code::kBackspace);
  b.Keys("5e5");
  b.Key(Key::Code::kEnter);
  s = b.ctl->MakeSnapshot({}, 0);
  EXPECT_NE(s.prompt.error.find("outside the bounds of k_beta"), std::string::npos)
      << s.prompt.error;
  b.ctl->HandleKey(Key::Char(kCtrlU));
  b.Keys("6.1e4");
  b.Key(Key::Code::kEnter);
  EXPECT_FALSE(b.ctl->prompting());
  EXPECT_DOUBLE_EQ(b.design()[kFlapStiffness], 6.1e4);
  // Esc cancels without a change.
  b.Key(Key::Code::kEnter);
  b.Keys("7e4");
  b.Key(Key::Code::kEscape);
  EXPECT_FALSE(b.ctl->prompting());
  EXPECT_DOUBLE_EQ(b.design()[kFlapStiffness], 6.1e4);
}

TEST(Controller, HistoryIsBrowsedAndRestoredUndoably) {
  Bench b;
  b.Settle();  // entry 1: the start design
  b.Keys("+");
  b.Settle();  // entry 2: k_p + step
  b.Keys("+");
  b.Settle();  // entry 3
  ASSERT_EQ(b.ctl->workbench().history().size(), 3u);
  const Design current = b.design();
  b.Keys("<");  // the entry before the current design
  ASSERT_TRUE(b.ctl->view().history_cursor);
  EXPECT_EQ(*b.ctl->view().history_cursor, 1);
  b.Keys("<");
  EXPECT_EQ(*b.ctl->view().history_cursor, 0);
  EXPECT_EQ(b.ctl->ShownDesign(), DefaultDesign());
  EXPECT_EQ(b.design(), current);  // browsing does not change the current design
  const Snapshot s = b.ctl->MakeSnapshot({}, 0);
  EXPECT_TRUE(s.history.browsing);
  EXPECT_DOUBLE_EQ(s.design[kGainRoll].value, DefaultDesign()[kGainRoll]);
  const std::string frame = Render(s, 80, 24).ToText();
  EXPECT_NE(frame.find("HISTORY"), std::string::npos);
  b.Key(Key::Code::kEnter);  // restore entry 1
  EXPECT_FALSE(b.ctl->view().history_cursor);
  EXPECT_EQ(b.design(), DefaultDesign());
  b.Keys("u");
  EXPECT_EQ(b.design(), current);
  // > past the newest entry returns to the current design.
  b.Keys("<>");
  EXPECT_FALSE(b.ctl->view().history_cursor);
}

TEST(Controller, QuitAsksOnlyWithUnsavedChanges) {
  {
    Bench b;
    b.Keys("q");
    EXPECT_TRUE(b.ctl->quit_requested());
  }
  Bench b;
  b.Keys("+q");
  EXPECT_TRUE(b.ctl->confirming());
  EXPECT_FALSE(b.ctl->quit_requested());
  b.Keys("z");  // not an answer: the question stays
  EXPECT_TRUE(b.ctl->confirming());
  b.Keys("n");
  EXPECT_FALSE(b.ctl->confirming());
  EXPECT_FALSE(b.ctl->quit_requested());
  b.Keys("qy");
  EXPECT_TRUE(b.ctl->quit_requested());
}

TEST(Controller, OptimizerKeysSayItIsNotAvailable) {
  Bench b;
  for (const char* k : {"n", "r", "x"}) {
    b.Keys(k);
    EXPECT_NE(b.ctl->message().find("optimizer not available yet"), std::string::npos) << k;
  }
  EXPECT_TRUE(b.ctl->workbench().history().empty());  // nothing was faked
}

// Polls until the controller's message contains `what` (the report is written on its own thread).
bool PollUntil(testing::Bench& b, const std::string& what) {
  for (int i = 0; i < 500; ++i) {
    b.ctl->Poll();
    if (b.Message().find(what) != std::string::npos) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return false;
}

TEST(Controller, HWritesTheReportOfTheSessionAsItIsOnScreen) {
  Design reported;
  std::string to;
  testing::Bench b(NewDocument(), "",
                   testing::BenchSetup().Unavailable("no").Report(
                       [&](const sessions::Session& s, const hq::ChartSet& charts,
                           const std::string& path, const std::string& out, bool unsaved) {
                         EXPECT_TRUE(unsaved);
                         EXPECT_TRUE(path.empty());
                         EXPECT_NO_THROW(charts.Get("roll-quickness-tat"));
                         reported = s.design;
                         to = out;
                         if (out == "taken.html")
                           throw std::runtime_error("'taken.html' is not a report");
                       }));
  b.Settle();
  b.Keys("+");  // an unsaved edit: the report shows it
  b.Keys("H");
  ASSERT_TRUE(b.ctl->prompting());
  EXPECT_EQ(b.Snap().prompt.text, "rotorhq-report.html");
  b.Key(Key::Code::kEnter);
  EXPECT_TRUE(b.ctl->Busy());
  ASSERT_TRUE(PollUntil(b, "wrote the HTML report to 'rotorhq-report.html'")) << b.Message();
  EXPECT_EQ(to, "rotorhq-report.html");
  EXPECT_EQ(reported, b.design());
  EXPECT_NE(reported, DefaultDesign());
  // A refusal is said, nothing else happens.
  b.Keys("H");
  for (int i = 0; i < 19; ++i) b.Key(Key::Code::kBackspace);
  b.Type("taken.html");
  ASSERT_TRUE(PollUntil(b, "no report written: 'taken.html' is not a report")) << b.Message();
  // Without a report writer H says so.
  Bench plain;
  plain.Keys("H");
  EXPECT_NE(plain.Message().find("not available"), std::string::npos);
  EXPECT_FALSE(plain.ctl->prompting());
}

TEST(Controller, GradientAndAlgorithmCycleAndUndo) {
  Bench b;
  b.Keys("g");
  EXPECT_EQ(b.ctl->workbench().settings().roll_quickness_gradient, GradientMethod::kTf21);
  EXPECT_EQ(b.ctl->workbench().settings().pitch_quickness_gradient, GradientMethod::kTf21);
  b.Keys("GG");
  EXPECT_EQ(b.ctl->workbench().settings().roll_quickness_gradient, GradientMethod::kFullCentral);
  b.Keys("a");
  EXPECT_EQ(b.ctl->workbench().settings().algorithm, Algorithm::kCcsa);
  b.Keys("uuuu");
  EXPECT_EQ(b.ctl->workbench().settings().roll_quickness_gradient, GradientMethod::kTf3);
  EXPECT_EQ(b.ctl->workbench().settings().algorithm, Algorithm::kSlsqp);
}

TEST(Controller, EveryKeyOfTheHelpDoesSomething) {
  // Each key the help lists, pressed on a fresh workbench, must not be answered with "does
  // nothing".
  std::vector<Key> keys = {Key::Of(Key::Code::kUp), Key::Of(Key::Code::kEnter),
                           Key::Of(Key::Code::kLeft), Key::Of(Key::Code::kEscape),
                           Key::Of(Key::Code::kPageDown)};
  const std::u32string chars =
      std::u32string(U"kj+-[]JKceMFu") + kCtrlR + U"vtpmgGaAnrxlT<>sSoH" + kCtrlL + U"?q" + kCtrlC;
  for (char32_t c : chars) keys.push_back(Key::Char(c));
  EXPECT_EQ(KeyHelpTable().size(), 33u);  // keep this list in step with the help
  for (const Key& k : keys) {
    Bench b;
    b.ctl->HandleKey(k);
    EXPECT_EQ(b.ctl->message().find("does nothing"), std::string::npos) << b.ctl->message();
  }
  Bench b;
  b.Keys("Z");
  EXPECT_NE(b.ctl->message().find("does nothing"), std::string::npos);
}

TEST(Controller, SaveQuitReopenFindsTheSameState) {
  const std::string dir = ::testing::TempDir() + "rotorhq_ctl_save";
  std::filesystem::create_directories(dir);
  const std::string path = dir + "/s.json";
  std::filesystem::remove(path);
  Design saved;
  {
    Bench b(NewDocument(), path);
    b.Settle();
    b.Key(Key::Code::kDown);  // k_q
    b.Keys("]++");
    b.Settle();
    b.Keys("vg");
    saved = b.design();
    b.Keys("s");
    EXPECT_NE(b.ctl->message().find("saved"), std::string::npos) << b.ctl->message();
    EXPECT_FALSE(b.ctl->workbench().modified());
    b.Keys("q");
    EXPECT_TRUE(b.ctl->quit_requested());
  }
  auto store = MakeSessionFileStore();
  Bench b(store->Load(path), path);
  EXPECT_EQ(b.design(), saved);
  EXPECT_EQ(b.ctl->view().selected, kGainPitchRate);
  EXPECT_EQ(b.ctl->view().chart_layout,
            ChartLayout::kGrid);  // v toggled the 80x24 default (single)
  EXPECT_EQ(b.ctl->workbench().StepExponent(kGainPitchRate), 1);
  EXPECT_EQ(b.ctl->workbench().settings().roll_quickness_gradient, GradientMethod::kTf21);
  EXPECT_EQ(b.ctl->workbench().history().size(), 2u);
  EXPECT_EQ(b.ctl->workbench().document().initial_design, DefaultDesign());
  // The trail came back with the history: the first entry's roll-quickness point is known.
  ASSERT_TRUE(b.ctl->workbench().marks()[0].points[0]);
  EXPECT_DOUBLE_EQ(b.ctl->workbench().marks()[0].points[0]->x,
                   testing::DefaultEvaluation()->roll_quickness.point.x);
}

TEST(Controller, SaveErrorsAreOneSentenceAndKeepTheDocumentModified) {
  Bench b(NewDocument(), "/nonexistent-dir/x/s.json");
  b.Keys("+s");
  EXPECT_EQ(b.ctl->severity(), Severity::kError);
  EXPECT_NE(b.ctl->message().find("Cannot save session file '/nonexistent-dir/x/s.json'"),
            std::string::npos)
      << b.ctl->message();
  EXPECT_TRUE(b.ctl->workbench().modified());
}

TEST(Controller, OptimizerIterationsBecomeTheCurrentDesignAndTheTrail) {
  // The optimizer's Step() queues the iteration the test prepared.
  testing::Bench b(NewDocument(), "",
                   testing::BenchSetup().Screen({160, 48}).Overlay(MakeLinearizedOverlay));
  b.optimizer.after_stop = OptimizerState::kIdle;
  b.Settle();
  Design d = DefaultDesign();
  d[kRollPole] = 7.5;
  Problem p;
  p.charts = testing::BuiltInCharts();
  OptimizerEvent e;
  e.kind = OptimizerEvent::Kind::kIteration;
  e.evaluation = testing::EvaluateCached(p, d);
  e.record = RecordOf(*e.evaluation, 1, {});
  e.record.kind = "iteration";
  b.optimizer.on_step = e;
  testing::FakeOptimizer& opt = b.optimizer;
  Controller& ctl = *b.ctl;
  SyncEvaluator& evaluator = b.evaluator;
  ctl.HandleKey(Key::Char('n'));
  EXPECT_TRUE(opt.prepared());
  EXPECT_EQ(opt.steps, 1);
  ctl.Poll();
  EXPECT_EQ(ctl.workbench().design(), d);
  ASSERT_EQ(ctl.workbench().history().size(), 2u);
  EXPECT_EQ(ctl.workbench().history().back().kind, "iteration");
  EXPECT_EQ(evaluator.InFlight(),
            std::nullopt);  // the optimizer's evaluation is used, not recomputed
  const Snapshot s = ctl.MakeSnapshot({}, 0);
  EXPECT_FALSE(s.status.out_of_date);
  ASSERT_EQ(s.charts[0].trail.size(), 1u);  // the start design, drawn as the trail
  EXPECT_DOUBLE_EQ(s.charts[0].trail[0].x, testing::DefaultEvaluation()->roll_quickness.point.x);
  EXPECT_EQ(s.optimizer.iteration, 1);
  EXPECT_FALSE(s.time_history.overlay_label.empty());
  ctl.HandleKey(Key::Char('u'));  // an iteration is undoable like any edit
  EXPECT_EQ(ctl.workbench().design(), DefaultDesign());
}

}  // namespace
}  // namespace rotorhq::ui

namespace rotorhq::ui {
namespace {

TEST(Controller, ChangingTheGradientMethodChangesTheOverlaidModel) {
  testing::Bench b(NewDocument(), "",
                   testing::BenchSetup()
                       .Screen({160, 48})
                       .Unavailable("not in this build")
                       .Overlay(MakeLowOrderOverlay));
  b.Settle();
  Controller& ctl = *b.ctl;
  testing::SyncEvaluator& evaluator = b.evaluator;
  // The synchronous evaluator does not compute overlays: the controller fills it in for the method.
  ctl.Poll();
  EXPECT_NE(ctl.MakeSnapshot({}, 0).time_history.overlay_label.find("tf3"), std::string::npos);
  ctl.HandleKey(Key::Char('g'));
  EXPECT_TRUE(ctl.Poll());
  const Snapshot s = ctl.MakeSnapshot({}, 0);
  EXPECT_NE(s.time_history.overlay_label.find("tf21"), std::string::npos)
      << s.time_history.overlay_label;
  ASSERT_EQ(s.time_history.channels.size(), 3u);
  EXPECT_TRUE(s.time_history.channels[0].overlay);
  EXPECT_EQ(evaluator.requests, 1);  // the design was not evaluated again
}

}  // namespace
}  // namespace rotorhq::ui
