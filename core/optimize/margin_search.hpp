#pragma once
/// \file
/// Design-margin optimization (CONDUIT's): the largest design margin m (ConstraintSettings::
/// design_margin, 0..kMaxDesignMargin) at which every hard constraint can still be met, found by a
/// one-dimensional search over complete optimizations, each warm-started from the optimum of the
/// largest margin met so far; and the design at that margin. How robust the design is, in one
/// number.
///
/// The search: optimize at m = 0 (the problem's own margin is replaced); if that ends infeasible,
/// no margin can be met (status kInfeasibleAtZero). Then try m = max; if met, done. Otherwise
/// bisect [met, not met] until the bracket is below `tolerance`. A margin is "met" when its
/// optimization ends with every hard constraint satisfied at that margin (OptimizerSummary::
/// final_feasible, checked by rotorhq's own evaluation). An optimization that cannot make the
/// hard constraints hold at a margin is taken as not met, though a different start might: the
/// result is the largest margin this search met, a lower bound, said so in the result's message.
///
/// MarginSearchWorker runs a search on its own thread for the workbench, reporting each trial.

#include <atomic>
#include <condition_variable>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "core/design/design.hpp"
#include "core/design/problem.hpp"
#include "core/optimize/optimizer.hpp"
#include "core/optimize/settings.hpp"

namespace rotorhq {

struct MarginSearchOptions {
  double tolerance = 0.01;               ///< bracket width at which the bisection stops (1 %)
  double max_margin = kMaxDesignMargin;  ///< upper end of the search, <= kMaxDesignMargin
  int max_optimizations = 12;            ///< complete optimizations at most
  /// Throws std::invalid_argument for a tolerance outside (0, 0.5], a max_margin outside
  /// (0, kMaxDesignMargin] or max_optimizations < 2.
  void Validate() const;
};

/// One complete optimization of the search.
struct MarginTrial {
  double margin = 0;  ///< the design margin of this optimization (fraction)
  bool met = false;   ///< it ended with every hard constraint satisfied at this margin
  Design start;       ///< its warm start
  Design design;      ///< its final design
  OptimizerSummary summary;
  double control_effort = 0;  ///< J of the final design, deg^2 s
  /// Not met: the hard constraints violated (or unknown) at its final design, with g, e.g. "roll
  /// attitude hold (g +0.021)"; "" when met.
  std::string blocking;
};

enum class MarginSearchStatus {
  kOk,                ///< max_margin and design hold the result
  kInfeasibleAtZero,  ///< even m = 0 could not be met: no design margin
  kCancelled,         ///< stopped; the best margin met so far is reported
  kFailed,            ///< an optimization could not start (evaluation failure); see message
};

std::string_view ToString(MarginSearchStatus status);

struct MarginSearchResult {
  MarginSearchStatus status = MarginSearchStatus::kFailed;
  /// The largest margin met (fraction); meaningful when a trial met its margin (kOk, or kCancelled
  /// after one), else 0.
  double max_margin = 0;
  /// The smallest margin tried that was not met (the bracket's upper end), or std::nullopt when
  /// max_margin itself was met.
  std::optional<double> not_met;
  Design design;                    ///< the design at max_margin (the start when none was met)
  std::vector<MarginTrial> trials;  ///< in the order run
  std::string message;              ///< one or two sentences: the result, or why none
  double wall_time_s = 0;
};

/// Called after each trial with it and the trials so far (including it).
using MarginTrialCallback = std::function<void(const MarginTrial& trial, int index)>;

/// Runs the search for `problem` (its design margin replaced by each trial's) from `start`.
/// `cancel` (may be null) is polled between and inside the optimizations. Throws
/// std::invalid_argument for invalid options or settings, or a start outside `bounds`.
MarginSearchResult FindMaxDesignMargin(const Problem& problem, const Design& start,
                                       const OptimizerSettings& settings,
                                       const DesignBounds& bounds,
                                       const MarginSearchOptions& options = {},
                                       const MarginTrialCallback& on_trial = {},
                                       const std::atomic<bool>* cancel = nullptr);

/// A search on a thread of its own. Start() returns at once; the wake-up function is called (from
/// the worker's thread) after each trial and at the end; the controller then reads progress() and,
/// once done(), result(). Cancel() stops the search at the end of the iteration in progress.
class MarginSearchWorker {
 public:
  MarginSearchWorker() = default;
  ~MarginSearchWorker();  ///< cancels and joins
  MarginSearchWorker(const MarginSearchWorker&) = delete;
  MarginSearchWorker& operator=(const MarginSearchWorker&) = delete;
  /// Starts a search (cancelling and joining a previous one). The wake-up may be empty.
  void Start(std::shared_ptr<const Problem> problem, const Design& start,
             const OptimizerSettings& settings, const DesignBounds& bounds,
             const MarginSearchOptions& options, std::function<void()> wakeup);
  void Cancel();
  bool running() const;  ///< started and not yet done
  bool done() const;     ///< finished (result() available)
  /// The trials finished so far (a copy).
  std::vector<MarginTrial> progress() const;
  /// The result once done(); std::nullopt before.
  std::optional<MarginSearchResult> result() const;
  /// Blocks until the search in progress ends (tests, command line).
  void Wait();

 private:
  mutable std::mutex mutex_;
  std::vector<MarginTrial> trials_;
  std::optional<MarginSearchResult> result_;
  bool running_ = false;
  std::atomic<bool> cancel_{false};
  std::thread thread_;
};

}  // namespace rotorhq
