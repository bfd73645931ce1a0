// The workbench's design-margin search (F): it starts on the current design and problem (refused
// while the optimizer runs, never twice), shows its progress on the status line, stops on x, and
// its result is adopted as one undoable edit of the design and the margin, or changes nothing and
// says why.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <thread>

#include "tests/ui/bench.hpp"
#include "tests/ui/test_support.hpp"
#include "ui/app/controller.hpp"
#include "ui/model/workbench.hpp"

namespace rotorhq::ui {
namespace {

bool Has(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

double MarginOf(const Workbench& wb) { return wb.problem()->settings.constraints.design_margin; }

// A design the search could have found: the default with k_p and a1 moved inside the bounds.
Design Found() {
  Design d = DefaultDesign();
  d[0] *= 1.1;
  d[4] *= 0.95;
  return d;
}

struct Bench : testing::Bench {
  Bench() : testing::Bench(NewDocument(), "", testing::BenchSetup()) {}
  const Workbench& wb() const { return ctl->workbench(); }
  /// Evaluated, then F: returns the design the search starts from.
  Design StartSearch() {
    Settle();
    Keys("F");
    return design();
  }
};

MarginSearchResult Result(MarginSearchStatus status, double margin, const Design& d,
                          std::string message) {
  MarginSearchResult r;
  r.status = status;
  r.max_margin = margin;
  r.design = d;
  r.message = std::move(message);
  r.wall_time_s = 41.0;
  return r;
}

// AdoptDesignAndMargin changes both, and one undo gives back both (the design and the very problem
// before it); redo repeats both; a design outside the bounds changes nothing.
TEST(MarginSearchAdopt, DesignAndMarginAreOneUndoStep) {
  Workbench wb(NewDocument(), testing::BuiltInCharts(), "");
  const Design before = wb.design();
  const auto problem_before = wb.problem();
  ASSERT_EQ(wb.AdoptDesignAndMargin(Found(), 0.25, "design-margin search: 25.0 %"), std::nullopt);
  EXPECT_EQ(wb.design(), Found());
  EXPECT_DOUBLE_EQ(MarginOf(wb), 0.25);
  EXPECT_DOUBLE_EQ(wb.document().problem.constraints.design_margin, 0.25);  // the session's too
  EXPECT_EQ(wb.UndoLabel(), "design-margin search: 25.0 %");
  EXPECT_TRUE(wb.modified());
  ASSERT_TRUE(wb.Undo());
  EXPECT_EQ(wb.design(), before);
  EXPECT_DOUBLE_EQ(MarginOf(wb), 0.0);
  EXPECT_EQ(wb.problem(), problem_before);
  EXPECT_FALSE(wb.CanUndo());  // one step, not two
  ASSERT_TRUE(wb.Redo());
  EXPECT_EQ(wb.design(), Found());
  EXPECT_DOUBLE_EQ(MarginOf(wb), 0.25);
  EXPECT_FALSE(wb.CanRedo());

  // The margin already in force: the design alone, still one step.
  Design other = Found();
  other[1] *= 1.05;
  ASSERT_EQ(wb.AdoptDesignAndMargin(other, 0.25, "again"), std::nullopt);
  ASSERT_TRUE(wb.Undo());
  EXPECT_EQ(wb.design(), Found());
  EXPECT_DOUBLE_EQ(MarginOf(wb), 0.25);

  // Outside the bounds: an error, nothing changed (neither the design nor the margin).
  Design outside = Found();
  outside[0] = wb.document().bounds.upper[0] + 1.0;
  const auto problem_now = wb.problem();
  EXPECT_NE(wb.AdoptDesignAndMargin(outside, 0.4, "bad"), std::nullopt);
  EXPECT_EQ(wb.design(), Found());
  EXPECT_EQ(wb.problem(), problem_now);
  EXPECT_EQ(wb.UndoLabel(), "design-margin search: 25.0 %");
}

// F starts the search on the design and problem on screen; the status line shows its trials and
// time; a second F does not start another, and edits are refused while it runs. Its result is
// adopted as one edit and evaluated for the new margin; u undoes design and margin together.
TEST(MarginSearchKey, StartsShowsProgressAndAdoptsTheResult) {
  Bench b;
  b.Settle();
  const Design start = b.design();
  b.Keys("F");
  ASSERT_EQ(b.margin_search.starts.size(), 1u);
  EXPECT_EQ(b.margin_search.starts[0].start, start);
  EXPECT_EQ(b.margin_search.starts[0].problem, b.wb().problem());
  EXPECT_TRUE(Has(b.Message(), "x stops it")) << b.Message();
  EXPECT_TRUE(b.ctl->Busy());
  EXPECT_TRUE(Has(b.Snap().status.activity, "margin search: at 0 % (x stops)"))
      << b.Snap().status.activity;
  EXPECT_EQ(b.Snap().optimizer.state, "margin search");  // the header's state, not "idle"

  b.margin_search.Trial(0.0, true);
  b.margin_search.Trial(0.5, false);
  b.margin_search.Trial(0.25, true);
  b.now += 41.0;
  EXPECT_TRUE(b.ctl->Poll());  // new trials: a new frame
  const StatusView st = b.Snap().status;
  EXPECT_TRUE(st.busy);
  EXPECT_EQ(st.activity, "margin search: 3 optimizations, 25.0 % met, 50.0 % not (x stops)");
  EXPECT_DOUBLE_EQ(st.busy_seconds, 41.0);

  b.Keys("F");
  EXPECT_EQ(b.margin_search.starts.size(), 1u);
  EXPECT_TRUE(Has(b.Message(), "already running")) << b.Message();
  b.Keys("+");
  EXPECT_EQ(b.design(), start);
  EXPECT_TRUE(Has(b.Message(), "design-margin search is running")) << b.Message();
  b.Keys("n");
  EXPECT_EQ(b.optimizer.steps, 0);

  b.margin_search.Finish(Result(MarginSearchStatus::kOk, 0.25, Found(),
                                "largest design margin met: 25.0 %, after 3 optimizations"));
  b.ctl->Poll();
  EXPECT_EQ(b.design(), Found());
  EXPECT_DOUBLE_EQ(MarginOf(b.wb()), 0.25);
  EXPECT_TRUE(Has(b.Message(), "3 optimizations, 41 s")) << b.Message();
  EXPECT_TRUE(Has(b.Message(), "largest design margin met: 25.0 %")) << b.Message();
  EXPECT_TRUE(Has(b.Message(), "u undoes both")) << b.Message();
  // Re-evaluated: the design found, for the problem with the margin.
  ASSERT_TRUE(b.evaluator.InFlight().has_value());
  EXPECT_EQ(*b.evaluator.InFlight(), Found());
  b.Settle();
  const EvaluationResult* r = b.ctl->Cached(Found());
  ASSERT_NE(r, nullptr);
  EXPECT_DOUBLE_EQ(r->problem->settings.constraints.design_margin, 0.25);

  b.Keys("u");
  EXPECT_EQ(b.design(), start);
  EXPECT_DOUBLE_EQ(MarginOf(b.wb()), 0.0);
  EXPECT_FALSE(b.ctl->workbench().CanUndo());
}

// The optimizer computing: F is refused with a sentence saying what to do.
TEST(MarginSearchKey, RefusedWhileTheOptimizerRuns) {
  Bench b;
  b.Settle();
  b.optimizer.state_now = OptimizerState::kRunning;
  b.Keys("F");
  EXPECT_TRUE(b.margin_search.starts.empty());
  EXPECT_TRUE(Has(b.Message(), "the optimizer is running")) << b.Message();
  EXPECT_EQ(b.ctl->severity(), Severity::kWarning);
}

// x stops the search; a stopped search changes nothing (even with a margin met before it
// stopped), and says so.
TEST(MarginSearchKey, StopKeyCancelsAndNothingChanges) {
  Bench b;
  const Design start = b.StartSearch();
  b.margin_search.Trial(0.0, true);
  b.Keys("x");
  EXPECT_EQ(b.margin_search.cancels, 1);
  EXPECT_EQ(b.optimizer.stops, 0);  // the optimizer is not what x stops now
  EXPECT_TRUE(Has(b.Message(), "stopping")) << b.Message();
  b.margin_search.Finish(Result(MarginSearchStatus::kCancelled, 0.0, Found(),
                                "cancelled; largest design margin met: 0.0 %"));
  b.ctl->Poll();
  EXPECT_EQ(b.design(), start);
  EXPECT_DOUBLE_EQ(MarginOf(b.wb()), 0.0);
  EXPECT_FALSE(b.wb().CanUndo());
  EXPECT_TRUE(Has(b.Message(), "stopped (1 optimization, 41 s): nothing changed (the largest margin "
                               "met before it stopped: 0.0 %)"))
      << b.Message();
  // Over: x is the optimizer's again.
  b.Keys("x");
  EXPECT_EQ(b.margin_search.cancels, 1);
}

// A search that met no margin (or failed) changes nothing; the warning gives its reason.
TEST(MarginSearchKey, InfeasibleSearchSaysWhy) {
  Bench b;
  const Design start = b.StartSearch();
  b.margin_search.Trial(0.0, false);
  b.margin_search.Finish(Result(MarginSearchStatus::kInfeasibleAtZero, 0.0, start,
                                "the hard constraints cannot be met even without a margin"));
  b.ctl->Poll();
  EXPECT_EQ(b.design(), start);
  EXPECT_FALSE(b.wb().CanUndo());
  EXPECT_EQ(b.ctl->severity(), Severity::kWarning);
  EXPECT_TRUE(Has(b.Message(), "cannot be met even without a margin; nothing changed"))
      << b.Message();
  // A new search may start now.
  b.Keys("F");
  EXPECT_EQ(b.margin_search.starts.size(), 2u);
}

// Core's search behind the driver, with a bracket as coarse as it gets (0, then 50 %: two
// optimizations), so that a real search ends within seconds.
class QuickCoreSearch final : public MarginSearchDriver {
 public:
  void Start(std::shared_ptr<const Problem> problem, const Design& start,
             const OptimizerSettings& settings, const DesignBounds& bounds,
             const MarginSearchOptions&) override {
    MarginSearchOptions quick;
    quick.tolerance = 0.5;
    quick.max_optimizations = 2;
    core_->Start(std::move(problem), start, settings, bounds, quick);
  }
  void Cancel() override { core_->Cancel(); }
  bool running() const override { return core_->running(); }
  std::vector<MarginTrial> progress() const override { return core_->progress(); }
  std::optional<MarginSearchResult> result() const override { return core_->result(); }
  void SetWakeup(std::function<void()> wakeup) override { core_->SetWakeup(std::move(wakeup)); }

 private:
  std::unique_ptr<MarginSearchDriver> core_ = MakeCoreMarginSearchDriver();
};

// The real search on its thread, for a problem with one free variable (k_p) and two iterations per
// optimization: F starts it, the driver wakes the UI after each trial and at the end, and the result
// sentence arrives with the run time; the margin adopted is one the search met.
TEST(MarginSearchKey, TheCoreSearchRunsOnItsThreadAndItsResultArrives) {
  WorkbenchDocument doc = NewDocument();
  doc.optimizer.frozen.fill(true);
  doc.optimizer.frozen[kGainRoll] = false;
  doc.optimizer.max_iterations = 2;
  testing::SyncEvaluator evaluator;
  testing::FakeOptimizer optimizer;
  const auto store = MakeSessionFileStore();
  QuickCoreSearch search;
  std::atomic<int> wakeups{0};
  search.SetWakeup([&] { ++wakeups; });
  Controller ctl(std::make_unique<Workbench>(doc, testing::BuiltInCharts(), ""),
                 testing::BuiltInCharts(),
                 Services{&evaluator, &optimizer, store.get(), nullptr, &search}, {80, 24});
  ctl.HandleKey(Key::Char(U'F'));
  ASSERT_TRUE(ctl.Busy());
  const auto t0 = std::chrono::steady_clock::now();
  while (search.running() && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(120)) {
    ctl.Poll();
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  ASSERT_FALSE(search.running()) << "the search did not end within 120 s";
  ctl.Poll();
  const std::optional<MarginSearchResult> r = search.result();
  ASSERT_TRUE(r.has_value());
  EXPECT_GE(wakeups.load(), static_cast<int>(r->trials.size()) + 1);  // each trial, and the end
  EXPECT_TRUE(Has(ctl.message(), "design-margin search")) << ctl.message();
  EXPECT_TRUE(Has(ctl.message(), r->message)) << ctl.message();
  if (r->status == MarginSearchStatus::kOk) {
    EXPECT_EQ(ctl.workbench().design(), r->design);
    EXPECT_DOUBLE_EQ(MarginOf(ctl.workbench()), r->max_margin);
    EXPECT_TRUE(r->max_margin == 0.0 || r->max_margin == 0.5) << r->max_margin;
    // Only k_p was free.
    for (int i = 0; i < kNumDesignVariables; ++i) {
      if (i != kGainRoll) {
        EXPECT_EQ(ctl.workbench().design()[i], doc.design[i]) << i;
      }
    }
  } else {
    EXPECT_EQ(ctl.workbench().design(), doc.design);
    EXPECT_TRUE(Has(ctl.message(), "nothing changed")) << ctl.message();
  }
  EXPECT_FALSE(ctl.Busy() && !evaluator.InFlight());
}

}  // namespace
}  // namespace rotorhq::ui
