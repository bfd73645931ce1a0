#pragma once
/// \file
/// What the workbench needs from an optimizer: a stepping optimization on its own thread that can
/// be advanced one iteration, run, paused after any iteration, and stopped, and that reports each
/// iteration as an IterationRecord. CoreOptimizerDriver (core_optimizer_driver.hpp) implements it
/// with core/optimize's Optimizer; MakeUnavailableOptimizer is a stand-in for tests and benchmarks.
///
/// Threading contract: every method is called on the UI thread and must return at once (no
/// optimization work inside them). The driver runs the optimization on its own worker thread,
/// queues events, and calls the wakeup function (from any thread) whenever events are waiting; the
/// UI then calls TakeEvents().

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/design/problem.hpp"
#include "core/optimize/settings.hpp"

namespace rotorhq::ui {

enum class OptimizerState {
  kUnavailable,  ///< no optimizer in this build
  kIdle,         ///< nothing prepared
  kRunning,      ///< iterating (r)
  kStepping,     ///< computing one iteration (n), pauses after it
  kPaused,       ///< prepared, waiting for n or r
  kStopped,      ///< stopped by the user (x)
  kConverged,    ///< met its tolerance
  kFailed,       ///< stopped on an error (see the event's message)
};
std::string_view ToString(OptimizerState s);

struct OptimizerEvent {
  enum class Kind {
    kIteration,  ///< an accepted (or rejected) iteration: `record`, and `evaluation` when available
    kStateChanged,  ///< `state` is the new state, `message` says why
    kMessage,       ///< progress within an iteration ("gradient 4 of 9"), shown in the status line
  };
  Kind kind = Kind::kMessage;
  IterationRecord record;
  /// The full evaluation of record.design (the optimizer evaluates every candidate with the full
  /// model): lets the workbench show the new design on every panel and draw the trail without
  /// re-evaluating.
  std::shared_ptr<const Evaluation> evaluation;
  OptimizerState state = OptimizerState::kIdle;
  std::string message;
};

class OptimizerDriver {
 public:
  virtual ~OptimizerDriver() = default;
  /// False for the placeholder; then every other call is a no-op and unavailable_reason() says why.
  virtual bool available() const = 0;
  virtual std::string unavailable_reason() const = 0;
  /// Sets up an optimization from `start` (history: the iterations so far, k continues from them).
  /// The optimization waits (kPaused) until Step() or Run(). Replaces any previous one (stopping
  /// it).
  virtual void Prepare(std::shared_ptr<const Problem> problem, const Design& start,
                       const DesignBounds& bounds, const OptimizerSettings& settings,
                       const std::vector<IterationRecord>& history) = 0;
  /// Whether an optimization is prepared (paused, running or stepping).
  virtual bool prepared() const = 0;
  /// One accepted iteration, then pause.
  virtual void Step() = 0;
  /// Iterate until converged, stopped, paused or max_iterations.
  virtual void Run() = 0;
  /// Pause after the iteration in progress.
  virtual void Pause() = 0;
  /// Abandon the optimization (the iteration in progress is cancelled; accepted iterations stay).
  virtual void Stop() = 0;
  virtual OptimizerState state() const = 0;
  /// Events since the last call, oldest first.
  virtual std::vector<OptimizerEvent> TakeEvents() = 0;
  /// The function the driver calls (from its thread) when events are waiting.
  virtual void SetWakeup(std::function<void()> wakeup) = 0;
};

/// Where a session's counts stand: the k of its last accepted iteration and its function and
/// gradient evaluations so far. Each run's optimizer counts from 0; the driver adds these, so that
/// the session's numbers go on across runs.
struct SessionCounts {
  int k = 0;
  int function_evaluations = 0;
  int gradient_evaluations = 0;
};
SessionCounts CountsSoFar(const std::vector<IterationRecord>& history);

/// A driver without an optimizer: available() is false and `reason` is shown when the user presses
/// n, r or x. It never reports an iteration.
std::unique_ptr<OptimizerDriver> MakeUnavailableOptimizer(std::string reason);

}  // namespace rotorhq::ui
