#pragma once
// The controller under test: a Controller with a synchronous evaluator (test_support.hpp), the
// session file store, a clock the test sets, an optimizer driven by the test (FakeOptimizer) or
// the "unavailable" one, and a design-margin search driven by the test (FakeMarginSearch); keys
// are typed in and the worker's results settled by hand.

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "tests/ui/test_support.hpp"
#include "ui/app/controller.hpp"
#include "ui/app/margin_search_driver.hpp"
#include "ui/app/response_overlay.hpp"

namespace rotorhq::ui::testing {

/// An optimizer driven by the test: its state is set directly (or moves as the test configured on
/// Prepare, Step and Stop), the calls are logged, and events are queued by the test (as the
/// worker thread would) or by Step (`on_step`).
class FakeOptimizer final : public OptimizerDriver {
 public:
  OptimizerState state_now = OptimizerState::kIdle;
  OptimizerState after_prepare = OptimizerState::kPaused;
  std::optional<OptimizerState> after_step;  ///< unchanged when empty
  std::optional<OptimizerState> after_stop = OptimizerState::kStopped;
  /// Queued by every Step() when set (an iteration the test prepared).
  std::optional<OptimizerEvent> on_step;
  bool is_prepared = false;
  std::vector<Design> prepared_from;
  std::vector<OptimizerSettings> prepared_with;
  int steps = 0, runs = 0, stops = 0;
  std::vector<OptimizerEvent> queue;

  bool available() const override { return true; }
  std::string unavailable_reason() const override { return ""; }
  void Prepare(std::shared_ptr<const Problem>, const Design& start, const DesignBounds&,
               const OptimizerSettings& settings, const std::vector<IterationRecord>&) override {
    is_prepared = true;
    prepared_from.push_back(start);
    prepared_with.push_back(settings);
    state_now = after_prepare;
  }
  bool prepared() const override { return is_prepared; }
  void Step() override {
    ++steps;
    if (after_step) state_now = *after_step;
    if (on_step) queue.push_back(*on_step);
  }
  void Run() override {
    ++runs;
    state_now = OptimizerState::kRunning;
  }
  void Pause() override {}
  void Stop() override {
    ++stops;
    is_prepared = false;
    if (after_stop) state_now = *after_stop;
  }
  OptimizerState state() const override { return state_now; }
  std::vector<OptimizerEvent> TakeEvents() override {
    std::vector<OptimizerEvent> out;
    out.swap(queue);
    return out;
  }
  void SetWakeup(std::function<void()>) override {}
};

/// A design-margin search driven by the test: Start records its arguments and runs; the test adds
/// trials and ends it with a result (as the driver's thread would).
class FakeMarginSearch final : public MarginSearchDriver {
 public:
  struct Started {
    std::shared_ptr<const Problem> problem;
    Design start;
    OptimizerSettings settings;
  };
  std::vector<Started> starts;
  int cancels = 0;
  bool is_running = false;
  std::vector<MarginTrial> trials;
  std::optional<MarginSearchResult> outcome;

  void Start(std::shared_ptr<const Problem> problem, const Design& start,
             const OptimizerSettings& settings, const DesignBounds&,
             const MarginSearchOptions&) override {
    starts.push_back({std::move(problem), start, settings});
    is_running = true;
    trials.clear();
    outcome.reset();
  }
  void Cancel() override { ++cancels; }
  bool running() const override { return is_running; }
  std::vector<MarginTrial> progress() const override { return trials; }
  std::optional<MarginSearchResult> result() const override { return outcome; }
  void SetWakeup(std::function<void()>) override {}
  /// A trial finished.
  void Trial(double margin, bool met) {
    MarginTrial t;
    t.margin = margin;
    t.met = met;
    trials.push_back(t);
  }
  /// The search ended with `r` (its trials those added so far unless `r` has its own).
  void Finish(MarginSearchResult r) {
    if (r.trials.empty()) r.trials = trials;
    outcome = std::move(r);
    is_running = false;
  }
};

/// How a Bench is made: BenchSetup().Screen({160, 48}).Overlay(MakeLowOrderOverlay) ...
struct BenchSetup {
  Size screen{80, 24};
  /// Empty: the FakeOptimizer; otherwise the "unavailable" optimizer with this reason.
  std::string unavailable;
  /// The overlay of the optimizer's evaluations (null: none).
  std::function<std::shared_ptr<const ResponseOverlay>()> overlay;
  double now = 100.0;  ///< the clock at start
  bool load = false;   ///< open `path` from the store when it exists (else a new document)
  ReportWriter report;  ///< the HTML report of H (null: not available)

  BenchSetup& Screen(Size s) { return screen = s, *this; }
  BenchSetup& Unavailable(std::string reason) { return unavailable = std::move(reason), *this; }
  BenchSetup& Overlay(std::shared_ptr<const ResponseOverlay> (*make)()) {
    return overlay = make, *this;
  }
  BenchSetup& Now(double t) { return now = t, *this; }
  BenchSetup& Load() { return load = true, *this; }
  BenchSetup& Report(ReportWriter w) { return report = std::move(w), *this; }
};

struct Bench {
  SyncEvaluator evaluator;
  FakeOptimizer optimizer;
  FakeMarginSearch margin_search;
  std::unique_ptr<OptimizerDriver> unavailable;
  std::unique_ptr<SessionStore> store = MakeSessionFileStore();
  std::unique_ptr<Controller> ctl;
  double now = 100.0;

  Bench(WorkbenchDocument doc, std::string path, const BenchSetup& setup) : now(setup.now) {
    if (setup.load && !path.empty() && store->Exists(path)) doc = store->Load(path);
    OptimizerDriver* opt = &optimizer;
    if (!setup.unavailable.empty()) {
      unavailable = MakeUnavailableOptimizer(setup.unavailable);
      opt = unavailable.get();
    }
    Services sv{&evaluator, opt, store.get(), setup.overlay ? setup.overlay() : nullptr,
                &margin_search, setup.report};
    auto wb = std::make_unique<Workbench>(std::move(doc), BuiltInCharts(), std::move(path));
    ctl = std::make_unique<Controller>(std::move(wb), BuiltInCharts(), sv, setup.screen);
    ctl->SetClock([this] { return now; });
  }
  void Keys(const std::string& keys) {
    for (char c : keys) ctl->HandleKey(Key::Char(static_cast<char32_t>(c)));
  }
  void Key(Key::Code c) { ctl->HandleKey(Key::Of(c)); }
  /// Types `text` into the open prompt and presses Enter.
  void Type(const std::string& text) {
    Keys(text);
    Key(Key::Code::kEnter);
  }
  /// Poll, evaluate what was asked, poll again: the state after the worker delivered.
  void Settle() {
    ctl->Poll();
    while (evaluator.RunPending()) ctl->Poll();
  }
  Snapshot Snap() const { return ctl->MakeSnapshot({}, 0); }
  const Design& design() const { return ctl->workbench().design(); }
  std::string Message() const { return ctl->message(); }
};

}  // namespace rotorhq::ui::testing
