// The controller's design-margin search (F): started on the current design and problem, its
// progress on the status line while it runs on the driver's thread, stopped by x, and its result
// adopted (design and margin, one undoable edit) or explained.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "ui/app/controller.hpp"
#include "ui/app/controller_support.hpp"
#include "ui/render/format.hpp"

namespace rotorhq::ui {

using namespace controller_support;

namespace {

std::string Percent(double fraction) { return fmt::format("{:.1f} %", 100 * fraction); }

std::string Optimizations(std::size_t n) {
  return fmt::format("{} optimization{}", n, n == 1 ? "" : "s");
}

std::string Duration(double seconds) {
  if (seconds < 120) return fmt::format("{:.0f} s", seconds);
  return fmt::format("{:.0f} min {:.0f} s", std::floor(seconds / 60),
                     seconds - 60 * std::floor(seconds / 60));
}

}  // namespace

bool Controller::MarginSearchRunning() const { return search_pending_; }

void Controller::StartMarginSearch() {
  MarginSearchDriver* search = services_.margin_search;
  if (!search) {
    Warn("the design-margin search is not available here (optimize --max-margin runs it).");
    return;
  }
  if (search_pending_) {
    Info("the design-margin search is already running (x stops it)");
    return;
  }
  TakeOptimizerEvents();
  if (IsBusy(services_.optimizer->state())) {
    Warn("the optimizer is running: pause it (r) or stop it (x) before the design-margin search.");
    return;
  }
  LeaveHistory();  // the search starts from the current design, as the optimizer does
  const MarginSearchOptions options;
  search->Start(wb_->problem(), wb_->design(), wb_->settings(), wb_->document().bounds, options);
  search_pending_ = true;
  search_trials_ = 0;
  search_since_ = Now();
  Info(fmt::format(
      "design-margin search: complete optimizations ({}, {} gradients) at margins from 0 to {} %, "
      "bisected to {} %, each warm-started from the last optimum met; x stops it",
      ToString(wb_->settings().algorithm), ToString(wb_->settings().roll_quickness_gradient),
      FormatShort(100 * options.max_margin, 3), FormatShort(100 * options.tolerance, 3)));
}

std::string Controller::MarginSearchActivity() const {
  const std::vector<MarginTrial> trials = services_.margin_search->progress();
  std::optional<double> met, not_met;
  for (const MarginTrial& t : trials) {
    if (t.met)
      met = std::max(met.value_or(t.margin), t.margin);
    else
      not_met = std::min(not_met.value_or(t.margin), t.margin);
  }
  // Short enough for 80 columns with the elapsed time the status bar adds.
  std::string text = "margin search: ";
  text += trials.empty() ? std::string("at 0 %") : Optimizations(trials.size());
  if (met) text += fmt::format(", {} met", Percent(*met));
  if (not_met) text += fmt::format(", {} not", Percent(*not_met));
  return text + " (x stops)";
}

bool Controller::TakeMarginSearch() {
  if (!search_pending_) return false;
  MarginSearchDriver& search = *services_.margin_search;
  if (search.running()) {
    const std::size_t n = search.progress().size();
    const bool changed = n != search_trials_;
    search_trials_ = n;
    return changed;
  }
  const std::optional<MarginSearchResult> r = search.result();
  if (!r) return false;
  search_pending_ = false;
  const std::string ran =
      fmt::format("{}, {}", Optimizations(r->trials.size()), Duration(r->wall_time_s));
  switch (r->status) {
    case MarginSearchStatus::kOk: {
      const std::string what = fmt::format("design-margin search: {}", Percent(r->max_margin));
      if (auto err = wb_->AdoptDesignAndMargin(r->design, r->max_margin, what)) {
        Error(fmt::format("design-margin search ({}): the design found cannot be adopted: {}", ran,
                          *err));
        return true;
      }
      LeaveHistory();
      Info(
          fmt::format("design-margin search ({}): {}. Adopted: its design with a {} design margin, "
                      "being evaluated; u undoes both",
                      ran, r->message, Percent(r->max_margin)));
      return true;
    }
    case MarginSearchStatus::kCancelled: {
      // Core's sentence reads as if the bracket were complete; the trials say what was reached.
      std::optional<double> met;
      for (const MarginTrial& t : r->trials)
        if (t.met) met = std::max(met.value_or(t.margin), t.margin);
      Info(fmt::format(
          "design-margin search stopped ({}): nothing changed{}", ran,
          met ? fmt::format(" (the largest margin met before it stopped: {})", Percent(*met))
              : std::string()));
      return true;
    }
    case MarginSearchStatus::kInfeasibleAtZero:
    case MarginSearchStatus::kFailed:
      Warn(fmt::format("design-margin search ({}): {}; nothing changed", ran, r->message));
      return true;
  }
  return true;
}

}  // namespace rotorhq::ui
