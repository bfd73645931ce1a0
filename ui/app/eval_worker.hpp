#pragma once
/// \file
/// Evaluation off the UI thread. The newest request wins: a request for another design cancels the
/// evaluation in progress (through EvaluateOptions::progress, checked between stages and at every
/// output sample of the simulations), so an obsolete result never costs the user more than a few
/// ms.

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>
#include <vector>

#include "core/design/problem.hpp"
#include "ui/app/response_overlay.hpp"

namespace rotorhq::ui {

struct EvaluationRequest {
  std::shared_ptr<const Problem> problem;
  Design design;
  OptimizerSettings settings;  ///< chooses the overlaid model
  std::string label;           ///< what is being computed, for the status line ("k_beta = 55900")
  std::uint64_t tag =
      0;  ///< returned with the result (the controller drops results of a closed document)
};

struct EvaluationResult {
  Design design;
  /// The problem it was evaluated for: an evaluation of another problem (before a class or margin
  /// edit) is not the design's evaluation now.
  std::shared_ptr<const Problem> problem;
  std::shared_ptr<const Evaluation> evaluation;  ///< null when `error` is set
  std::optional<ModelResponses> overlay;
  /// Whether `overlay` was computed (it may still be empty), and for which gradient methods (the
  /// overlay shows their low-order models).
  bool overlay_done = false;
  GradientMethod overlay_roll = GradientMethod::kTf3, overlay_pitch = GradientMethod::kTf3;
  std::string error;  ///< an exception's sentence (e.g. a design outside the model's domain)
  std::uint64_t tag = 0;
};

/// The interface the controller schedules evaluations through (a synchronous stand-in in tests).
class Evaluator {
 public:
  virtual ~Evaluator() = default;
  /// Evaluate `r.design`; supersedes any waiting request and cancels a running one for another
  /// design.
  virtual void Request(EvaluationRequest r) = 0;
  /// Finished (not cancelled) results since the last call, oldest first.
  virtual std::vector<EvaluationResult> TakeResults() = 0;
  /// The design being evaluated or waiting, if any.
  virtual std::optional<Design> InFlight() const = 0;
  /// What is being computed and for how long.
  virtual std::string Activity() const = 0;
  virtual double BusySeconds() const = 0;
};

/// The real thing: one worker thread.
class EvalWorker final : public Evaluator {
 public:
  /// `wakeup` is called from the worker thread whenever a result is ready.
  EvalWorker(std::shared_ptr<const ResponseOverlay> overlay, std::function<void()> wakeup);
  ~EvalWorker() override;
  EvalWorker(const EvalWorker&) = delete;
  EvalWorker& operator=(const EvalWorker&) = delete;

  void Request(EvaluationRequest r) override;
  std::vector<EvaluationResult> TakeResults() override;
  std::optional<Design> InFlight() const override;
  std::string Activity() const override;
  double BusySeconds() const override;
  /// Evaluations started, finished and cancelled so far (for tests and benchmarks).
  int started() const { return started_count_; }
  int finished() const { return finished_; }
  int cancelled() const { return cancelled_; }

 private:
  void Loop();

  std::shared_ptr<const ResponseOverlay> overlay_;
  std::function<void()> wakeup_;
  mutable std::mutex mu_;
  std::condition_variable cv_;
  std::optional<EvaluationRequest> pending_;
  std::optional<EvaluationRequest> running_;
  std::chrono::steady_clock::time_point started_;
  /// When the design now wanted was requested: the busy time the user sees counts from there (not
  /// from the start of an earlier job).
  std::chrono::steady_clock::time_point requested_;
  std::vector<EvaluationResult> results_;
  std::atomic<bool> cancel_{false};
  std::atomic<bool> stop_{false};
  std::atomic<int> started_count_{0}, finished_{0}, cancelled_{0};
  std::thread thread_;  // last: starts after everything above is constructed
};

}  // namespace rotorhq::ui
