// The controller's key dispatch: design edits, view changes, history browsing; optimizer, file,
// dialog and constraint keys are handed on (controller_optimizer.cpp, controller_files.cpp,
// controller_dialogs.cpp, controller_constraints.cpp).
#include <fmt/format.h>

#include "ui/app/controller.hpp"
#include "ui/app/controller_support.hpp"
#include "ui/panels/panels.hpp"
#include "ui/panels/screen.hpp"
#include "ui/render/format.hpp"

namespace rotorhq::ui {

using namespace controller_support;

void Controller::HandleKey(const Key& key) {
  dirty_ = true;
  if (key.code == Key::Code::kResize || key.code == Key::Code::kNone) return;
  if (view_.help) {
    view_.help = false;  // any key closes the help
    return;
  }
  if (confirm_) {
    HandleConfirmKey(key);
    return;
  }
  if (prompt_) {
    HandlePromptKey(key);
    return;
  }
  if (view_.log) {
    HandleLogKey(key);
    return;
  }
  if (view_.study || key.Is(U'T')) {  // T opens the study view; its keys are its own
    HandleStudyKey(key);
    return;
  }
  using C = Key::Code;
  const int n = kNumDesignVariables;
  switch (key.code) {
    case C::kUp:
      view_.selected = (view_.selected + n - 1) % n;
      return;
    case C::kDown:
      view_.selected = (view_.selected + 1) % n;
      return;
    case C::kLeft:
    case C::kBackTab:
      FocusChart(-1);
      return;
    case C::kRight:
    case C::kTab:
      FocusChart(+1);
      return;
    case C::kEscape:
      if (view_.history_cursor)
        LeaveHistory();
      else
        message_.clear();
      return;
    case C::kEnter:
      if (view_.history_cursor) {
        if (!EditAllowed()) return;
        const int i = *view_.history_cursor;
        const IterationRecord r = wb_->history()[static_cast<std::size_t>(i)];
        view_.history_cursor.reset();
        if (auto err = wb_->RestoreHistory(i)) {
          Error(*err);
        } else {
          Info(fmt::format("restored history entry {} ({} k={}); u undoes", i + 1, r.kind, r.k));
        }
        return;
      }
      if (!EditAllowed()) return;
      prompt_ = Prompt{PromptKind::kValue, view_.selected, "", "", ""};
      return;
    case C::kPageUp:
    case C::kPageDown:
      PageConstraints(key.code == C::kPageDown ? +1 : -1);
      return;
    case C::kBackspace:
    case C::kDelete:
    case C::kHome:
    case C::kEnd:
      return;
    default:
      break;
  }
  if (key.code != C::kChar) return;
  switch (key.ch) {
    case U'k':
      view_.selected = (view_.selected + n - 1) % n;
      return;
    case U'j':
      view_.selected = (view_.selected + 1) % n;
      return;
    case U'+':
    case U'=':
      Nudge(+1);
      return;
    case U'-':
    case U'_':
      Nudge(-1);
      return;
    case U'[':
    case U']': {
      const int var = view_.selected;
      wb_->ScaleStep(var, key.ch == U']' ? +1 : -1);
      Info(fmt::format("step of {}: {} {}", VarName(var), FormatShort(wb_->Step(var), 3),
                       DesignTable()[static_cast<std::size_t>(var)].unit));
      return;
    }
    case U'J':
    case U'K':
      SelectConstraint(key.ch == U'J' ? +1 : -1);
      return;
    case U'c':
    case U'C':
      CycleConstraintClass(key.ch == U'c' ? +1 : -1);
      return;
    case U'e':
      ToggleConstraint();
      return;
    case U'M':
      if (!EditAllowed()) return;
      prompt_ = Prompt{PromptKind::kMargin, 0, "", "", ""};
      return;
    case U'F':
      StartMarginSearch();
      return;
    case U'u':
      UndoRedo(false);
      return;
    case kCtrlR:
      UndoRedo(true);
      return;
    case U'v': {
      view_.chart_layout =
          view_.chart_layout == ChartLayout::kGrid ? ChartLayout::kSingle : ChartLayout::kGrid;
      view_.layout_chosen = true;
      if (view_.chart_layout == ChartLayout::kGrid) {
        Snapshot probe = MakeSnapshot({}, 0);
        const Size grid = ChartGridShape(static_cast<int>(probe.charts.size()));
        if (!ChartGridFitsScreen(probe, screen_.w, screen_.h)) {
          const ChartPage page = ChartPageOnScreen(probe, screen_.w, screen_.h);
          Info(fmt::format(
              "the {}×{} grid does not fit {}×{}: the charts are paged, {} at a time, until the "
              "terminal is larger (← → page them)",
              grid.w, grid.h, screen_.w, screen_.h,
              CountWord(static_cast<std::size_t>(std::max(1, page.per_page)))));
          return;
        }
        Info(fmt::format("the {} charts as a {}×{} grid", CountWord(probe.charts.size()), grid.w,
                         grid.h));
        return;
      }
      Info("one chart (← → choose it)");
      return;
    }
    case U't':
      view_.compact_main = view_.compact_main == CompactMain::kCharts ? CompactMain::kTimeHistory
                                                                      : CompactMain::kCharts;
      return;
    case U'p':
      view_.compact_side = view_.compact_side == CompactSide::kConstraints
                               ? CompactSide::kOptimizer
                               : CompactSide::kConstraints;
      return;
    case U'm':
      view_.maneuver = 1 - view_.maneuver;
      return;
    case U'l':
      view_.log = true;
      view_.log_scroll = 0;
      return;
    case U'g':
    case U'G': {
      if (!EditAllowed()) return;
      const int cur = static_cast<int>(wb_->settings().roll_quickness_gradient);
      const auto next = static_cast<GradientMethod>(
          (cur + (key.ch == U'g' ? 1 : kNumGradientMethods - 1)) % kNumGradientMethods);
      wb_->SetGradientMethod(next);
      Info(fmt::format("{}: {} ({})",
                       next == GradientMethod::kExact ? "gradients" : "quickness gradients",
                       ToString(next), rotorhq::Describe(next)));
      return;
    }
    case U'a':
    case U'A': {
      if (!EditAllowed()) return;
      constexpr int kAlgorithms = 3;
      const int cur = static_cast<int>(wb_->settings().algorithm);
      const auto next =
          static_cast<Algorithm>((cur + (key.ch == U'a' ? 1 : kAlgorithms - 1)) % kAlgorithms);
      wb_->SetAlgorithm(next);
      Info(fmt::format("optimizer algorithm: {}", ToString(next)));
      return;
    }
    case U'n':
    case U'r':
    case U'x':
      OptimizerCommand(key.ch);
      return;
    case U'<':
    case U',':
      HistoryStep(-1);
      return;
    case U'>':
    case U'.':
      HistoryStep(+1);
      return;
    case U's':
      if (read_only_ && !wb_->path().empty()) {
        Warn(fmt::format("read-only: S saves a copy under another name ('{}' is in use by {}).",
                         wb_->path(), lock_holder_));
      } else if (wb_->path().empty()) {
        prompt_ = Prompt{PromptKind::kSaveAs, 0, "", "", ""};
      } else {
        Save(wb_->path(), false);
      }
      return;
    case U'H':
      AskReport();
      return;
    case U'S':
      prompt_ = Prompt{PromptKind::kSaveAs, 0, read_only_ ? std::string() : wb_->path(), "", ""};
      return;
    case U'o':
      TakeOptimizerEvents();  // what the optimizer made counts as unsaved work
      if (IsBusy(services_.optimizer->state())) {
        Warn("the optimizer is running: stop it (x) or pause it (r) before opening another file.");
        return;
      }
      if (MarginSearchRunning()) {
        Warn("the design-margin search is running: stop it (x) before opening another file.");
        return;
      }
      discard_on_open_ = false;
      if (wb_->modified()) {
        confirm_ = ConfirmKind::kOpen;
      } else {
        prompt_ = Prompt{PromptKind::kOpen, 0, "", "", ""};
      }
      return;
    case U'?':
      view_.help = true;
      return;
    case U'q':
    case kCtrlC:
      TakeOptimizerEvents();
      if (TakeReport(), report_.valid()) {
        Warn(fmt::format("the HTML report is still being written to '{}': quit when it is done.",
                         report_path_));
        return;
      }
      if (wb_->modified())
        confirm_ = ConfirmKind::kQuit;
      else
        Quit(false);
      return;
    case kCtrlL:
      redraw_ = true;
      return;
    default: {
      std::string k;
      if (key.ch >= 0x20)
        AppendUtf8(k, key.ch);
      else
        k = fmt::format("Ctrl-{}", static_cast<char>('@' + key.ch));
      Info(fmt::format("'{}' does nothing here (? lists the keys)", k));
      return;
    }
  }
}

void Controller::HandleLogKey(const Key& key) {
  using C = Key::Code;
  switch (key.code) {
    case C::kUp:
      ++view_.log_scroll;
      return;
    case C::kDown:
      view_.log_scroll = std::max(0, view_.log_scroll - 1);
      return;
    case C::kPageUp:
      view_.log_scroll += 10;
      return;
    case C::kPageDown:
      view_.log_scroll = std::max(0, view_.log_scroll - 10);
      return;
    case C::kHome:
      view_.log_scroll = 1 << 20;  // the renderer clamps it to the oldest line
      return;
    case C::kEnd:
      view_.log_scroll = 0;
      return;
    default:
      break;
  }
  if (key.code == C::kEscape || key.Is(U'l') || key.Is(U'q') || key.Is(kCtrlC) ||
      key.code == C::kEnter) {
    view_.log = false;
    view_.log_scroll = 0;
  }
}

void Controller::FocusChart(int direction) {
  const int n = static_cast<int>(wb_->charts().size());
  if (n == 0) return;
  view_.focused_chart = ((view_.focused_chart + direction) % n + n) % n;
}

void Controller::PageConstraints(int direction) {
  const int pages = ConstraintPagesOnScreen(MakeSnapshot({}, 0), screen_.w, screen_.h);
  if (pages <= 1) {
    view_.constraint_page = 0;
    Info("every constraint is shown: there is nothing to page");
    return;
  }
  view_.compact_side = CompactSide::kConstraints;  // paging what is not shown would do nothing
  const int page = std::min(view_.constraint_page, pages - 1) + direction;
  if (page < 0 || page >= pages) {
    Info(page < 0 ? "the first page of the constraints: the rows nearest to violation"
                  : "the last page of the constraints (PgUp goes back)");
    return;
  }
  view_.constraint_page = page;
}

void Controller::UndoRedo(bool redo) {
  if (!EditAllowed()) return;
  LeaveHistory();
  const std::string what = redo ? wb_->RedoLabel() : wb_->UndoLabel();
  if (redo ? wb_->Redo() : wb_->Undo())
    Info(fmt::format("{} {}", redo ? "redid" : "undid", what));
  else
    Info(redo ? "nothing to redo" : "nothing to undo");
}

void Controller::Nudge(int direction) {
  if (!EditAllowed()) return;
  LeaveHistory();
  const int var = view_.selected;
  if (auto err = wb_->Nudge(var, direction)) {
    Warn(*err);
    return;
  }
  last_edit_ = fmt::format("{} = {}", VarName(var), FormatValue(wb_->design()[var]));
  Info(fmt::format("{} nudged {}{}", VarName(var), direction > 0 ? "+" : "-",
                   FormatShort(wb_->Step(var), 3)));
}

void Controller::HistoryStep(int direction) {
  const int n = static_cast<int>(wb_->history().size());
  if (n == 0) {
    Warn("no history yet: evaluations and optimizer iterations are recorded as they complete.");
    return;
  }
  if (!view_.history_cursor) {
    if (direction > 0) {
      Info("already at the current design (< goes back in the history)");
      return;
    }
    int start = n - 1;
    if (wb_->history().back().design == wb_->design())
      --start;  // the last entry is what is shown anyway
    if (start < 0) {
      Info("the history holds only the current design");
      return;
    }
    view_.history_cursor = start;
  } else {
    const int next = *view_.history_cursor + direction;
    // Past the newest entry, or onto a newest entry that is the current design: back to the current
    // design.
    if (next >= n || (next == n - 1 && wb_->history().back().design == wb_->design())) {
      LeaveHistory();
      return;
    }
    if (next < 0) {
      Info("this is the oldest history entry");
      return;
    }
    view_.history_cursor = next;
  }
  // No count here: the history grows while it is browsed, and the header shows the live count.
  const IterationRecord& r = wb_->history()[static_cast<std::size_t>(*view_.history_cursor)];
  Info(fmt::format("history entry {}: {} k={}; Enter restores it, Esc returns",
                   *view_.history_cursor + 1, r.kind, r.k));
}

}  // namespace rotorhq::ui
