#pragma once
/// \file
/// What the workbench needs from a design-margin search (core/optimize/margin_search.hpp): one
/// search at a time on a thread of its own, its trials so far while it runs, its result when it
/// ends, and a way to stop it. MakeCoreMarginSearchDriver runs core's MarginSearchWorker; the
/// controller's tests drive a stand-in.
///
/// Threading contract: every method is called on the UI thread and returns at once; the driver
/// calls the wake-up function (from its thread) after each trial and at the end.

#include <functional>
#include <memory>
#include <optional>
#include <vector>

#include "core/optimize/margin_search.hpp"

namespace rotorhq::ui {

class MarginSearchDriver {
 public:
  virtual ~MarginSearchDriver() = default;
  /// Starts a search for `problem` from `start` (a previous search is cancelled first).
  virtual void Start(std::shared_ptr<const Problem> problem, const Design& start,
                     const OptimizerSettings& settings, const DesignBounds& bounds,
                     const MarginSearchOptions& options) = 0;
  /// Stops the search at the end of the optimizer iteration in progress; its result follows.
  virtual void Cancel() = 0;
  /// Started and no result yet.
  virtual bool running() const = 0;
  /// The trials finished so far, oldest first.
  virtual std::vector<MarginTrial> progress() const = 0;
  /// The result of the last search once it ended; std::nullopt before.
  virtual std::optional<MarginSearchResult> result() const = 0;
  /// The function called (from the driver's thread) after each trial and at the end.
  virtual void SetWakeup(std::function<void()> wakeup) = 0;
};

/// A driver running core's design-margin search on its own thread.
std::unique_ptr<MarginSearchDriver> MakeCoreMarginSearchDriver();

}  // namespace rotorhq::ui
