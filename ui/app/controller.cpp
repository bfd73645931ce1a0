#include "ui/app/controller.hpp"

#include <fmt/format.h>

#include <chrono>

#include "ui/app/controller_support.hpp"
#include "ui/render/format.hpp"

namespace rotorhq::ui {

using namespace controller_support;

namespace {
constexpr std::size_t kCacheSize = 48;  // evaluations kept
}  // namespace

Controller::Controller(std::unique_ptr<Workbench> workbench, hq::ChartSet charts, Services services,
                       Size screen)
    : wb_(std::move(workbench)),
      charts_(std::move(charts)),
      services_(std::move(services)),
      screen_(screen) {
  ApplyViewJson(wb_->document().view, screen);
  if (!services_.optimizer->available())
    optimizer_status_ = services_.optimizer->unavailable_reason();
  MarkSavedBaseline();
  const WorkbenchDocument& doc = wb_->document();
  if (doc.recovered_unsaved) wb_->MarkModified();
  if (!doc.load_messages.empty()) {
    for (const std::string& m : doc.load_messages) Info(m);
    // The status line shows the first message (the log has them all).
    Notify(Severity::kInfo, doc.load_messages.size() == 1
                                ? doc.load_messages[0]
                                : fmt::format("{} (l shows all {} messages)", doc.load_messages[0],
                                              doc.load_messages.size()));
  } else if (!doc.load_message.empty()) {
    Info(doc.load_message);
  }
}

double Controller::Now() const {
  if (clock_) return clock_();
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

void Controller::Notify(Severity severity, std::string m) {
  if (m.empty()) return;
  if (log_.empty() || log_.back().text != m || log_.back().severity != severity) {
    log_.push_back({TimeOfDay(), severity, m});
    if (log_.size() > kLogSize) log_.erase(log_.begin());
  }
  message_ = std::move(m);
  severity_ = severity;
  dirty_ = true;
}

void Controller::AskReadOnly(const std::string& holder) {
  read_only_ = true;
  lock_holder_ = holder;
  confirm_ = ConfirmKind::kLocked;
  locked_at_start_ = true;
  confirm_path_ = wb_->path();
  confirm_holder_ = holder;
  Warn(fmt::format("'{}' is in use by {}.", wb_->path(), holder));
}

void Controller::SetScreen(Size screen) {
  screen_ = screen;
  if (!view_.layout_chosen) view_.chart_layout = DefaultLayout(screen);
}

void Controller::OpenReadOnly(const std::string& reason) {
  read_only_ = true;
  lock_holder_ = "no one (it cannot be locked)";
  Warn(fmt::format("read-only: {} Nothing is saved to it (S saves a copy).", reason));
}

Design Controller::ShownDesign() const {
  if (view_.history_cursor)
    return wb_->history()[static_cast<std::size_t>(*view_.history_cursor)].design;
  return wb_->design();
}

const EvaluationResult* Controller::Cached(const Design& d) const {
  for (auto it = cache_.rbegin(); it != cache_.rend(); ++it)
    if (it->design == d && it->problem == wb_->problem()) return &*it;
  return nullptr;
}

const EvaluationResult* Controller::CachedOfAnyProblem(const Design& d) const {
  for (auto it = cache_.rbegin(); it != cache_.rend(); ++it)
    if (it->design == d) return &*it;
  return nullptr;
}

void Controller::Remember(EvaluationResult r) {
  for (auto it = cache_.begin(); it != cache_.end(); ++it) {
    if (it->design == r.design && it->problem == r.problem) {
      cache_.erase(it);
      break;
    }
  }
  cache_.push_back(std::move(r));
  if (cache_.size() > kCacheSize) cache_.erase(cache_.begin());
}

void Controller::ShowExternalOutput(const std::string& first_line) {
  Warn(fmt::format("output caught from a library: {}", first_line));
  dirty_ = true;
}

bool Controller::Busy() const {
  return services_.evaluator->InFlight().has_value() || IsBusy(services_.optimizer->state()) ||
         MarginSearchRunning() || study_worker_->running() || report_.valid();
}

bool Controller::TakeRedrawRequest() {
  const bool r = redraw_;
  redraw_ = false;
  return r;
}

std::string Controller::Describe(const Design& d) const {
  // Name what differs from the current design, for the status line.
  const Design& cur = wb_->design();
  std::vector<std::string> parts;
  for (int i = 0; i < kNumDesignVariables; ++i)
    if (d[i] != cur[i]) parts.push_back(fmt::format("{} = {}", VarName(i), FormatValue(d[i])));
  if (parts.empty()) return last_edit_.empty() ? "the design" : last_edit_;
  if (parts.size() > 2) return fmt::format("a design with {} changes", parts.size());
  return parts.size() == 1 ? parts[0] : fmt::format("{}, {}", parts[0], parts[1]);
}

void Controller::ComputeOverlay(EvaluationResult& r) const {
  const OptimizerSettings& st = wb_->settings();
  if (services_.overlay && r.evaluation && r.evaluation->ok())
    r.overlay = services_.overlay->Compute(*wb_->problem(), *r.evaluation, st);
  r.overlay_done = services_.overlay != nullptr;
  r.overlay_roll = st.roll_quickness_gradient;
  r.overlay_pitch = st.pitch_quickness_gradient;
}

bool Controller::Poll() {
  bool changed = dirty_;
  dirty_ = false;
  for (EvaluationResult& r : services_.evaluator->TakeResults()) {
    if (r.tag != tag_) continue;  // a document that has been closed
    changed = true;
    if (!r.error.empty()) {
      Error(fmt::format("evaluation failed: {}", r.error));
    } else if (r.evaluation && !r.evaluation->ok()) {
      Warn(fmt::format("{}: {}", ToString(r.evaluation->status), r.evaluation->message));
    } else if (r.evaluation && r.design == wb_->design() && r.problem == wb_->problem()) {
      wb_->RecordEvaluation(*r.evaluation);
    }
    Remember(std::move(r));
  }
  if (TakeOptimizerEvents()) changed = true;
  if (TakeMarginSearch()) changed = true;
  if (TakeStudy()) changed = true;
  if (TakeReport()) changed = true;
  // Evaluate what the screen shows, unless it is known or on its way.
  const Design want = ShownDesign();
  if (Cached(want)) last_shown_ = want;
  // The overlay shows the chosen gradient method's low-order model: after g / G (or for an
  // evaluation that came without one) it is computed here (a fit or a condensation and a linear
  // simulation: a few ms, so not worth a trip to the worker).
  for (EvaluationResult& r : cache_) {
    const OptimizerSettings& st = wb_->settings();
    if (r.design == want && r.problem == wb_->problem() && r.evaluation && r.evaluation->ok() &&
        services_.overlay &&
        (!r.overlay_done || r.overlay_roll != st.roll_quickness_gradient ||
         r.overlay_pitch != st.pitch_quickness_gradient)) {
      ComputeOverlay(r);
      changed = true;
    }
  }
  if (!Cached(want)) {
    const auto in_flight = services_.evaluator->InFlight();
    if (!in_flight || !(*in_flight == want) || requested_problem_ != wb_->problem()) {
      requested_problem_ = wb_->problem();
      services_.evaluator->Request({wb_->problem(), want, wb_->settings(), Describe(want), tag_});
      changed = true;
    }
  }
  // Every new evaluation or iteration, and every change of the state on screen, is on disk before
  // the next frame: records first, then the state they lead to.
  JournalNewRecords();
  JournalStateIfChanged();
  return changed;
}

Snapshot Controller::MakeSnapshot(const DisplayCaps& display, int tick) const {
  SnapshotSources src;
  src.workbench = wb_.get();
  src.view = &view_;
  src.shown_design = ShownDesign();
  const EvaluationResult* r = Cached(src.shown_design);
  src.out_of_date = r == nullptr;
  // Until it is evaluated: the last design shown, of this problem or (after a class or margin
  // edit) of the one before, marked out of date.
  if (!r) r = CachedOfAnyProblem(src.shown_design);
  if (!r && last_shown_) r = Cached(*last_shown_);
  if (!r && last_shown_) r = CachedOfAnyProblem(*last_shown_);
  if (!r && !cache_.empty()) r = &cache_.back();
  if (r) {
    src.evaluation = r->evaluation.get();
    src.overlay = r->overlay ? &*r->overlay : nullptr;
    src.evaluation_error = r->error;
  }
  src.optimizer = OptimizerPanel();
  const OptimizerView& o = src.optimizer;
  const OptimizerDriver& opt = *services_.optimizer;
  // Status line.
  StatusView& s = src.status;
  const auto in_flight = services_.evaluator->InFlight();
  if (in_flight) {
    s.busy = true;
    s.activity = services_.evaluator->Activity();
    s.busy_seconds = services_.evaluator->BusySeconds();
  } else if (MarginSearchRunning()) {
    s.busy = true;
    s.activity = MarginSearchActivity();
    s.busy_seconds = std::max(0.0, Now() - search_since_);
  } else if (IsBusy(opt.state())) {
    s.busy = true;
    s.activity = o.in_run ? fmt::format("optimizer: iteration {} ({} of {} in this run)",
                                        o.iteration + 1, o.run_iteration + 1, o.max_iterations)
                          : std::string("optimizer: evaluating the starting design");
    s.busy_seconds = std::max(0.0, Now() - busy_since_);
  } else if (report_.valid()) {
    s.busy = true;
    s.activity = fmt::format("writing the HTML report to '{}'", report_path_);
    s.busy_seconds = std::max(0.0, Now() - report_since_);
  }
  s.message = message_;
  s.severity = severity_;
  src.log = log_;
  src.read_only = read_only_;
  src.prompt = PromptPanel();
  src.confirm = ConfirmPanel();
  src.display = display;
  src.tick = tick;
  Snapshot snap = BuildSnapshot(src);
  if (view_.study) snap.study = StudyPanel();
  return snap;
}

bool Controller::EditAllowed() {
  if (IsBusy(services_.optimizer->state())) {
    Warn("the optimizer is running: pause it (r) or stop it (x) before editing.");
    return false;
  }
  if (MarginSearchRunning()) {
    Warn("the design-margin search is running: stop it (x) before editing.");
    return false;
  }
  return true;
}

void Controller::LeaveHistory() {
  if (view_.history_cursor) {
    view_.history_cursor.reset();
    Info("back to the current design");
  }
}

}  // namespace rotorhq::ui
