#include "core/optimize/margin_search.hpp"

#include <fmt/format.h>

#include <array>
#include <chrono>
#include <stdexcept>
#include <utility>

namespace rotorhq {

void MarginSearchOptions::Validate() const {
  // Both fractions of the Level 1-2 width lie in (0, kMaxDesignMargin].
  using Bound = std::pair<double, const char*>;
  for (const auto& [value, what] :
       std::initializer_list<Bound>{{tolerance, "tolerance"}, {max_margin, "upper end"}}) {
    if (!(value > 0.0 && value <= kMaxDesignMargin)) {
      throw std::invalid_argument(
          fmt::format("margin search {} must be within (0, {:g}].", what, kMaxDesignMargin));
    }
  }
  if (max_optimizations < 2)
    throw std::invalid_argument("margin search needs at least 2 optimizations.");
}

std::string_view ToString(MarginSearchStatus s) {
  static constexpr std::array<std::string_view, 4> kNames = {"ok", "infeasible at zero margin",
                                                             "cancelled", "failed"};
  const auto i = static_cast<std::size_t>(s);
  return i < kNames.size() ? kNames[i] : "?";
}

namespace {

// One complete optimization at `margin` from `start`; kEvaluationFailed means it could not start.
MarginTrial RunTrial(const Problem& base, double margin, const Design& start,
                     const OptimizerSettings& settings, const DesignBounds& bounds,
                     const std::atomic<bool>* cancel) {
  Problem p = base;
  p.settings.constraints.design_margin = margin;
  Optimizer opt(std::move(p), start, settings, bounds);
  while (!opt.done()) {
    if (cancel && cancel->load()) opt.RequestCancel();
    opt.Step();
  }
  MarginTrial t;
  t.margin = margin;
  t.start = start;
  t.design = opt.current().design;
  t.summary = opt.summary();
  // A cancelled run's design is not an optimum at this margin: not counted as met.
  t.met = opt.current().ok() && opt.current().feasible &&
          t.summary.status != OptimizerStatus::kCancelled;
  t.control_effort = opt.current().control_effort;
  if (!t.met && opt.current().ok()) {
    for (const ConstraintValue& c : opt.current().constraints) {
      if (!c.enforced || (c.known && c.value <= 0.0)) continue;
      t.blocking +=
          (t.blocking.empty() ? "" : ", ") +
          (c.known ? fmt::format("{} (g {:+.4g})", c.name, c.value) : c.name + " (unknown)");
    }
  }
  return t;
}

}  // namespace

MarginSearchResult FindMaxDesignMargin(const Problem& problem, const Design& start,
                                       const OptimizerSettings& settings,
                                       const DesignBounds& bounds,
                                       const MarginSearchOptions& options,
                                       const MarginTrialCallback& on_trial,
                                       const std::atomic<bool>* cancel) {
  options.Validate();
  settings.Validate();
  ValidateDesign(start, bounds);
  const auto t0 = std::chrono::steady_clock::now();
  MarginSearchResult r;
  r.design = start;
  auto cancelled = [&] { return cancel && cancel->load(); };
  // Runs a trial; false when the search must end (cancelled, or the start cannot be evaluated).
  auto trial = [&](double margin, const Design& from) {
    r.trials.push_back(RunTrial(problem, margin, from, settings, bounds, cancel));
    const MarginTrial& t = r.trials.back();
    if (on_trial) on_trial(t, static_cast<int>(r.trials.size()) - 1);
    if (t.summary.status == OptimizerStatus::kCancelled || cancelled()) {
      r.status = MarginSearchStatus::kCancelled;
      return false;
    }
    if (t.summary.status == OptimizerStatus::kEvaluationFailed) {
      r.status = MarginSearchStatus::kFailed;
      r.message = fmt::format("the optimization at a {:g} % margin could not start: {}",
                              100 * margin, t.summary.message);
      return false;
    }
    return true;
  };
  auto finish = [&] {
    r.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return r;
  };
  double met = 0.0;
  bool any_met = false;
  auto record = [&](const MarginTrial& t) {
    if (t.met) {
      met = t.margin;
      any_met = true;
      r.max_margin = t.margin;
      r.design = t.design;
    } else {
      r.not_met = t.margin;
    }
  };
  r.status = MarginSearchStatus::kOk;  // until a trial says otherwise
  if (!trial(0.0, start)) {
    if (r.status == MarginSearchStatus::kCancelled) r.message = "cancelled before any margin";
    return finish();
  }
  record(r.trials.back());
  if (!any_met) {
    r.status = MarginSearchStatus::kInfeasibleAtZero;
    r.message = fmt::format(
        "the hard constraints cannot be met even without a margin (the optimization ended {}: "
        "{})",
        ToString(r.trials.back().summary.status), r.trials.back().summary.message);
    return finish();
  }
  double hi = options.max_margin;
  bool bracketed = false;
  while (static_cast<int>(r.trials.size()) < options.max_optimizations) {
    if (bracketed && hi - met <= options.tolerance) break;
    const double margin = bracketed ? 0.5 * (met + hi) : hi;
    if (!trial(margin, r.design)) break;  // warm start: the optimum of the largest margin met
    const MarginTrial& t = r.trials.back();
    record(t);
    if (!t.met) {
      hi = margin;
      bracketed = true;
    } else if (!bracketed) {
      break;  // the upper end itself is met
    }
  }
  if (r.status == MarginSearchStatus::kFailed) return finish();
  const std::string bracket =
      r.not_met
          ? fmt::format("; {:.1f} % was not met, so the largest margin lies in {:.1f}-{:.1f} %",
                        100 * *r.not_met, 100 * met, 100 * *r.not_met)
          : fmt::format(" (the upper end of the search)");
  r.message = fmt::format(
      "{}largest design margin met: {:.1f} %{}, after {} optimizations; a margin counts as not met "
      "when its optimization, warm-started from the last optimum met, ends infeasible, so this is "
      "a lower bound",
      r.status == MarginSearchStatus::kCancelled ? "cancelled; " : "", 100 * met, bracket,
      r.trials.size());
  return finish();
}

// ---------------------------------------------------------------------------------------------------
// The worker

MarginSearchWorker::~MarginSearchWorker() {
  cancel_.store(true);
  if (thread_.joinable()) thread_.join();
}

void MarginSearchWorker::Start(std::shared_ptr<const Problem> problem, const Design& start,
                               const OptimizerSettings& settings, const DesignBounds& bounds,
                               const MarginSearchOptions& options, std::function<void()> wakeup) {
  Cancel();
  if (thread_.joinable()) thread_.join();
  {
    std::lock_guard lock(mutex_);
    trials_.clear();
    result_.reset();
    running_ = true;
  }
  cancel_.store(false);
  thread_ = std::thread([this, problem = std::move(problem), start, settings, bounds, options,
                         wakeup = std::move(wakeup)] {
    MarginSearchResult r;
    try {
      r = FindMaxDesignMargin(
          *problem, start, settings, bounds, options,
          [&](const MarginTrial& t, int) {
            {
              std::lock_guard lock(mutex_);
              trials_.push_back(t);
            }
            if (wakeup) wakeup();
          },
          &cancel_);
    } catch (const std::exception& e) {
      r.status = MarginSearchStatus::kFailed;
      r.design = start;
      r.message = e.what();
    }
    {
      std::lock_guard lock(mutex_);
      result_ = std::move(r);
      running_ = false;
    }
    if (wakeup) wakeup();
  });
}

void MarginSearchWorker::Cancel() { cancel_.store(true); }

bool MarginSearchWorker::running() const {
  std::lock_guard lock(mutex_);
  return running_;
}

bool MarginSearchWorker::done() const {
  std::lock_guard lock(mutex_);
  return result_.has_value();
}

std::vector<MarginTrial> MarginSearchWorker::progress() const {
  std::lock_guard lock(mutex_);
  return trials_;
}

std::optional<MarginSearchResult> MarginSearchWorker::result() const {
  std::lock_guard lock(mutex_);
  return result_;
}

void MarginSearchWorker::Wait() {
  if (thread_.joinable()) thread_.join();
}

}  // namespace rotorhq
