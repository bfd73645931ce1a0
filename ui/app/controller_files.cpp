// The controller's files: save, open, quit, the journal of state changes and records, the view
// state saved with the document, and what is unsaved.
#include <fmt/format.h>

#include "sessions/session.hpp"
#include "ui/app/controller.hpp"
#include "ui/app/controller_support.hpp"
#include "ui/render/format.hpp"

namespace rotorhq::ui {

using namespace controller_support;

void Controller::MarkSavedBaseline() {
  saved_design_ = wb_->design();
  saved_problem_ = wb_->document().problem;
  saved_history_ = wb_->history().size();
  journaled_state_ = StateText();
  try {
    saved_settings_ = sessions::StateToJson({wb_->design(), wb_->settings(), {}, {}}).dump();
  } catch (const std::exception&) {
    saved_settings_.clear();
  }
}

std::string Controller::StateText() const {
  try {
    return sessions::StateToJson({wb_->design(), wb_->settings(), wb_->UiState(ViewJson(), false),
                                  wb_->document().problem})
        .dump();
  } catch (const std::exception&) {
    return "";
  }
}

std::string Controller::UnsavedSummary() const {
  std::vector<std::string> parts;
  std::vector<std::string> vars;
  for (int i = 0; i < kNumDesignVariables; ++i)
    if (wb_->design()[i] != saved_design_[i]) vars.push_back(VarName(i));
  if (!vars.empty()) parts.push_back(fmt::format("the changes to {}", JoinWords(vars)));
  try {
    // The saved design with the current settings: differs from the saved text only in settings.
    if (!saved_settings_.empty() &&
        sessions::StateToJson({saved_design_, wb_->settings(), {}, {}}).dump() != saved_settings_) {
      parts.push_back("the optimizer settings");
    }
  } catch (const std::exception&) {
  }
  for (std::string& p : ProblemChanges()) parts.push_back(std::move(p));
  const std::size_t n = wb_->history().size();
  if (n > saved_history_) {
    const std::size_t k = n - saved_history_;
    parts.push_back(fmt::format("{} history record{}", k, k == 1 ? "" : "s"));
  }
  if (parts.empty()) return "changes that were undone";
  return JoinWords(parts);
}

std::vector<std::string> Controller::ProblemChanges() const {
  std::vector<std::string> parts;
  const ConstraintSettings& was = saved_problem_.constraints;
  ProblemSettings now = wb_->document().problem;
  for (const ConstraintDefinition& def : wb_->problem()->constraints) {
    if (ClassOf(def, now.constraints) != ClassOf(def, was))
      parts.push_back(fmt::format("the class of {}", def.id));
    const bool on = IsOn(def, now.constraints);
    if (on != IsOn(def, was))
      parts.push_back(fmt::format("{} switched {}", def.id, on ? "on" : "off"));
  }
  if (now.constraints.design_margin != was.design_margin) {
    parts.push_back(fmt::format("the design margin {} %",
                                FormatShort(100 * now.constraints.design_margin, 3)));
  }
  // Anything else of the problem (not edited here today, but recovered from a journal).
  now.constraints.classes = was.classes;
  now.constraints.off = was.off;
  now.constraints.design_margin = was.design_margin;
  try {
    if (sessions::StateToJson({saved_design_, wb_->settings(), {}, now}) !=
        sessions::StateToJson({saved_design_, wb_->settings(), {}, saved_problem_})) {
      parts.push_back("the problem settings");
    }
  } catch (const std::exception&) {
  }
  return parts;
}

void Controller::JournalNewRecords() {
  if (wb_->path().empty() || !services_.store || read_only_) return;
  try {
    services_.store->JournalRecords(wb_->path(), wb_->document());
  } catch (const std::exception& e) {
    Error(fmt::format("journal: {}", e.what()));
  }
}

void Controller::JournalStateIfChanged() {
  if (wb_->path().empty() || !services_.store || read_only_) return;
  const std::string now = StateText();
  if (now == journaled_state_ || now.empty()) return;
  // Remembered first: a journal that cannot be written says so once per change, not every frame.
  journaled_state_ = now;
  try {
    services_.store->JournalState(wb_->path(),
                                  wb_->DocumentForSave(wb_->UiState(ViewJson(), false)));
  } catch (const std::exception& e) {
    Error(fmt::format("journal: {}", e.what()));
  }
}

nlohmann::json Controller::ViewJson() const {
  return {{"selected", VarKey(view_.selected)},
          {"focused_chart", view_.focused_chart},
          {"chart_layout", !view_.layout_chosen                       ? "auto"
                           : view_.chart_layout == ChartLayout::kGrid ? "grid"
                                                                      : "single"},
          {"compact_main", view_.compact_main == CompactMain::kCharts ? "charts" : "time-history"},
          {"compact_side",
           view_.compact_side == CompactSide::kConstraints ? "constraints" : "optimizer"},
          {"maneuver", view_.maneuver == 0 ? "roll" : "pitch"}};
}

void Controller::ApplyViewJson(const nlohmann::json& ui, Size screen) {
  view_ = ViewState{};
  // The layout follows the terminal (and its resizes) until the user chooses one with v.
  view_.chart_layout = DefaultLayout(screen);
  if (!ui.is_object()) return;
  auto str = [&](const char* key) {
    return ui.contains(key) && ui[key].is_string() ? ui[key].get<std::string>() : "";
  };
  if (auto v = FindDesignVariable(str("selected"))) view_.selected = *v;
  if (ui.contains("focused_chart") && ui["focused_chart"].is_number_integer())
    view_.focused_chart = std::clamp(ui["focused_chart"].get<int>(), 0,
                                     std::max(0, static_cast<int>(wb_->charts().size()) - 1));
  if (str("chart_layout") == "grid") view_.chart_layout = ChartLayout::kGrid;
  if (str("chart_layout") == "single") view_.chart_layout = ChartLayout::kSingle;
  view_.layout_chosen = str("chart_layout") == "grid" || str("chart_layout") == "single";
  if (str("compact_main") == "time-history") view_.compact_main = CompactMain::kTimeHistory;
  if (str("compact_side") == "optimizer") view_.compact_side = CompactSide::kOptimizer;
  if (str("maneuver") == "pitch") view_.maneuver = 1;
}

void Controller::Save(const std::string& path, bool then_quit) {
  const std::string old = wb_->path();
  const bool same = path == old && !read_only_;
  bool locked_here = false;
  try {
    if (!same) {
      // Another file: this workbench holds it from now on (nothing else may write it behind us).
      const LockStatus lock = services_.store->Lock(path);
      if (!lock.locked) {
        Error(fmt::format("Cannot save session file '{}': it is in use by {}.", path, lock.holder));
        return;
      }
      locked_here = true;
      if (!lock.notice.empty()) Info(lock.notice);
    }
    const std::string notice =
        services_.store->Save(path, wb_->DocumentForSave(wb_->UiState(ViewJson())));
    if (!same && !old.empty() && !read_only_) {
      // The old file stays as it was saved; its journal holds nothing the new file lacks.
      services_.store->DiscardJournal(old, false);
      services_.store->Unlock(old);
    }
    wb_->set_path(path);
    read_only_ = false;
    lock_holder_.clear();
    wb_->MarkSaved();
    MarkSavedBaseline();
    Info(notice.empty() ? fmt::format("saved {}", path)
                        : fmt::format("saved {}; {}", path, notice));
    if (then_quit) quit_ = true;
  } catch (const std::exception& e) {
    if (locked_here) services_.store->Unlock(path);
    Error(e.what());
  }
}

void Controller::TryOpen(const std::string& path) {
  if (path == wb_->path()) {
    Info(fmt::format("'{}' is the session open now", path));
    return;
  }
  if (!services_.store->Exists(path)) {
    Error(fmt::format("Session file '{}' does not exist.", path));
    return;
  }
  try {
    const LockStatus lock = services_.store->Lock(path);
    if (!lock.locked) {
      confirm_path_ = path;
      confirm_holder_ = lock.holder;
      confirm_ = ConfirmKind::kLocked;
      locked_at_start_ = false;
      return;
    }
    if (!lock.notice.empty()) Info(lock.notice);
  } catch (const std::exception& e) {
    Error(e.what());
    return;
  }
  Open(path, /*read_only=*/false);
}

void Controller::Open(const std::string& path, bool read_only) {
  const std::string old = wb_->path();
  try {
    WorkbenchDocument doc =
        read_only ? services_.store->LoadSaved(path) : services_.store->Load(path);
    hq::ChartSet charts = services_.store->Charts(path, doc);
    auto wb = std::make_unique<Workbench>(std::move(doc), charts, path);
    // The run belongs to the document being closed: stopped, and whatever it still reports is
    // dropped (it must not enter the new document or its journal).
    if (services_.optimizer->prepared()) services_.optimizer->Stop();
    (void)services_.optimizer->TakeEvents();
    optimizer_was_busy_ = false;
    in_run_ = false;
    if (!old.empty() && !read_only_) {
      const std::string where =
          services_.store->DiscardJournal(old, discard_on_open_ && wb_->modified());
      if (!where.empty()) Info(fmt::format("'{}': {}", old, where));
      services_.store->Unlock(old);
    }
    discard_on_open_ = false;
    charts_ = std::move(charts);
    wb_ = std::move(wb);
    ++tag_;
    cache_.clear();
    last_shown_.reset();
    read_only_ = read_only;
    lock_holder_ = read_only ? confirm_holder_ : std::string();
    optimizer_status_.clear();
    ApplyViewJson(wb_->document().view, screen_);
    MarkSavedBaseline();
    if (wb_->document().recovered_unsaved) wb_->MarkModified();
    for (const std::string& m : wb_->document().load_messages) Info(m);
    const std::string& message = wb_->document().load_message;
    std::string opened = fmt::format("opened {}", path);
    if (read_only) opened += fmt::format(" read-only (in use by {})", lock_holder_);
    Info(message.empty() ? opened : fmt::format("{}: {}", opened, message));
  } catch (const std::exception& e) {
    if (!read_only && path != old) services_.store->Unlock(path);
    Error(e.what());
  }
}

void Controller::Quit(bool discard_unsaved) {
  // The journal is for crashes: a deliberate quit leaves nothing to replay. Unsaved work the user
  // chose to discard is moved aside (recoverable by hand), not deleted; a journal of derived
  // records only (evaluations, the view) is removed.
  if (!read_only_ && !wb_->path().empty()) {
    try {
      const std::string where =
          services_.store->DiscardJournal(wb_->path(), discard_unsaved && wb_->modified());
      if (!where.empty()) Info(where);
    } catch (const std::exception& e) {
      Error(e.what());
    }
  }
  quit_ = true;
}

std::string Controller::SaveJournal() {
  try {
    if (read_only_) {
      if (!wb_->modified()) return "nothing needed saving (the session was open read-only)";
      // Not into the session another program holds: a file of its own.
      const std::string where =
          services_.store->SaveJournal("", wb_->DocumentForSave(wb_->UiState(ViewJson())));
      return fmt::format("the changes made in the read-only view were saved to {}", where);
    }
    JournalNewRecords();
    JournalStateIfChanged();
    const std::string where =
        services_.store->SaveJournal(wb_->path(), wb_->DocumentForSave(wb_->UiState(ViewJson())));
    return fmt::format("the session was saved to {}", where);
  } catch (const std::exception& e) {
    return fmt::format("the session could not be saved: {}", e.what());
  }
}

}  // namespace rotorhq::ui
