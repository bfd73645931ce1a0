#include "ui/app/controller.hpp"

#include <fmt/format.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>

#include "ui/render/format.hpp"

namespace rotorhq::ui {
namespace {

constexpr std::size_t kCacheSize = 48;

std::string VarName(int var) {
  return std::string(DesignTable()[static_cast<std::size_t>(var)].name);
}

// Parses a whole string as a number ("5.5e4", " -0.12 "); nullopt for anything else.
std::optional<double> ParseNumber(const std::string& text) {
  const char* begin = text.c_str();
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(begin, &end);
  if (end == begin || errno == ERANGE) return std::nullopt;
  while (*end == ' ' || *end == '\t') ++end;
  if (*end != '\0') return std::nullopt;
  return v;
}

void PopCodePoint(std::string& s) {
  while (!s.empty()) {
    const auto c = static_cast<unsigned char>(s.back());
    s.pop_back();
    if ((c & 0xC0) != 0x80) break;
  }
}

}  // namespace

Controller::Controller(std::unique_ptr<Workbench> workbench, hq::ChartSet charts, Services services,
                       Size screen)
    : wb_(std::move(workbench)),
      charts_(std::move(charts)),
      services_(std::move(services)),
      screen_(screen) {
  ApplyViewJson(wb_->document().ui_state, screen);
  if (!services_.optimizer->available())
    optimizer_status_ = services_.optimizer->unavailable_reason();
  if (!wb_->document().load_message.empty()) Info(wb_->document().load_message);
}

void Controller::JournalNewRecords() {
  if (wb_->path().empty() || !services_.store) return;
  try {
    services_.store->JournalRecords(wb_->path(), wb_->document());
  } catch (const std::exception& e) {
    Error(fmt::format("journal: {}", e.what()));
  }
}

Design Controller::ShownDesign() const {
  if (view_.history_cursor)
    return wb_->history()[static_cast<std::size_t>(*view_.history_cursor)].design;
  return wb_->design();
}

const EvaluationResult* Controller::Cached(const Design& d) const {
  for (auto it = cache_.rbegin(); it != cache_.rend(); ++it)
    if (it->design == d) return &*it;
  return nullptr;
}

void Controller::Remember(EvaluationResult r) {
  for (auto it = cache_.begin(); it != cache_.end(); ++it) {
    if (it->design == r.design) {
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
  const OptimizerState s = services_.optimizer->state();
  return services_.evaluator->InFlight().has_value() || s == OptimizerState::kRunning ||
         s == OptimizerState::kStepping;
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
    } else if (r.evaluation && r.design == wb_->design()) {
      wb_->RecordEvaluation(*r.evaluation);
    }
    Remember(std::move(r));
  }
  for (OptimizerEvent& e : services_.optimizer->TakeEvents()) {
    changed = true;
    switch (e.kind) {
      case OptimizerEvent::Kind::kIteration: {
        const int k = e.record.k;
        const bool accepted = e.record.accepted;
        const Design d = e.record.design;
        wb_->AppendRecord(e.record, e.evaluation.get());
        if (e.evaluation) {
          // The optimizer evaluated this design already; the overlay is a cheap linear simulation.
          EvaluationResult r;
          r.design = d;
          r.evaluation = e.evaluation;
          r.tag = tag_;
          if (services_.overlay && e.evaluation->ok())
            r.overlay = services_.overlay->Compute(*wb_->problem(), *e.evaluation, wb_->settings());
          r.overlay_done = services_.overlay != nullptr;
          r.overlay_roll = wb_->settings().roll_quickness_gradient;
          r.overlay_pitch = wb_->settings().pitch_quickness_gradient;
          Remember(std::move(r));
        }
        if (accepted) {
          if (auto err = wb_->SetDesign(d, fmt::format("optimizer iteration {}", k))) Error(*err);
          optimizer_status_ = fmt::format("iteration {} accepted", k);
        } else {
          optimizer_status_ = fmt::format("candidate of iteration {} rejected", k);
        }
        if (!e.record.note.empty()) optimizer_status_ += fmt::format(": {}", e.record.note);
        break;
      }
      case OptimizerEvent::Kind::kStateChanged:
      case OptimizerEvent::Kind::kMessage:
        if (!e.message.empty()) optimizer_status_ = e.message;
        break;
    }
  }
  // Evaluate what the screen shows, unless it is known or on its way.
  const Design want = ShownDesign();
  if (Cached(want)) last_shown_ = want;
  // The overlay shows the chosen gradient method's low-order model: after g / G (or for an
  // evaluation that came without one) it is computed here (a fit or a condensation and a linear
  // simulation: a few ms, so not worth a trip to the worker).
  for (EvaluationResult& r : cache_) {
    const OptimizerSettings& st = wb_->settings();
    if (r.design == want && r.evaluation && r.evaluation->ok() && services_.overlay &&
        (!r.overlay_done || r.overlay_roll != st.roll_quickness_gradient ||
         r.overlay_pitch != st.pitch_quickness_gradient)) {
      r.overlay = services_.overlay->Compute(*wb_->problem(), *r.evaluation, st);
      r.overlay_done = true;
      r.overlay_roll = st.roll_quickness_gradient;
      r.overlay_pitch = st.pitch_quickness_gradient;
      changed = true;
    }
  }
  if (!Cached(want)) {
    const auto in_flight = services_.evaluator->InFlight();
    if (!in_flight || !(*in_flight == want)) {
      services_.evaluator->Request({wb_->problem(), want, wb_->settings(), Describe(want), tag_});
      changed = true;
    }
  }
  JournalNewRecords();  // every new evaluation or iteration is on disk before the next frame
  return changed;
}

Snapshot Controller::MakeSnapshot(const DisplayCaps& display, int tick) const {
  SnapshotSources src;
  src.workbench = wb_.get();
  src.view = &view_;
  src.shown_design = ShownDesign();
  const EvaluationResult* r = Cached(src.shown_design);
  src.out_of_date = r == nullptr;
  if (!r && last_shown_) r = Cached(*last_shown_);
  if (!r && !cache_.empty()) r = &cache_.back();
  if (r) {
    src.evaluation = r->evaluation.get();
    src.overlay = r->overlay ? &*r->overlay : nullptr;
    src.evaluation_error = r->error;
  }
  // Optimizer panel.
  OptimizerDriver& opt = *services_.optimizer;
  const OptimizerSettings& st = wb_->settings();
  OptimizerView& o = src.optimizer;
  o.available = opt.available();
  o.algorithm = std::string(ToString(st.algorithm));
  o.roll_gradient = std::string(ToString(st.roll_quickness_gradient));
  o.pitch_gradient = std::string(ToString(st.pitch_quickness_gradient));
  o.gradient_description = std::string(rotorhq::Describe(st.roll_quickness_gradient));
  if (st.fit_weighting != FitWeighting::kPerPoint && UsesTransferFunctionFits(st)) {
    o.gradient_description += fmt::format(", fits weighted {}", ToString(st.fit_weighting));
  }
  o.max_iterations = st.max_iterations;
  for (const auto& rec : wb_->history()) {
    if (rec.kind != "iteration") continue;
    o.iteration = rec.k;
    o.function_evaluations = rec.function_evaluations;
    o.gradient_evaluations = rec.gradient_evaluations;
    if (rec.accepted) o.objective_history.push_back(rec.objective);
  }
  o.state = std::string(ToString(opt.state()));
  o.status = optimizer_status_;
  // Status line.
  StatusView& s = src.status;
  const auto in_flight = services_.evaluator->InFlight();
  if (in_flight) {
    s.busy = true;
    s.activity = services_.evaluator->Activity();
    s.busy_seconds = services_.evaluator->BusySeconds();
  } else if (opt.state() == OptimizerState::kRunning || opt.state() == OptimizerState::kStepping) {
    s.busy = true;
    s.activity = fmt::format("optimizer {}", optimizer_status_);
  }
  s.message = message_;
  s.severity = severity_;
  if (prompt_) {
    PromptView& p = src.prompt;
    p.active = true;
    p.text = prompt_->text;
    p.error = prompt_->error;
    if (prompt_->kind == PromptKind::kValue) {
      const auto& info = DesignTable()[static_cast<std::size_t>(prompt_->var)];
      const auto i = static_cast<std::size_t>(prompt_->var);
      p.label = fmt::format("{} [{}] =", info.link, info.unit);
      p.hint = fmt::format("{} .. {}, now {}; Enter accepts, Esc cancels",
                           FormatShort(wb_->document().bounds.lower[i], 4),
                           FormatShort(wb_->document().bounds.upper[i], 4),
                           FormatValue(wb_->design()[prompt_->var]));
    } else if (prompt_->kind == PromptKind::kSaveAs) {
      p.label = "save as:";
      p.hint = "Enter saves, Esc cancels";
    } else {
      p.label = "open:";
      p.hint = "session file; Enter opens, Esc cancels";
    }
  }
  if (confirm_) {
    src.confirm.active = true;
    if (*confirm_ == ConfirmKind::kQuit) {
      src.confirm.question = "Unsaved changes.";
      src.confirm.choices = "y quit without saving · s save and quit · n stay";
    } else {
      src.confirm.question = "Unsaved changes.";
      src.confirm.choices = "y discard them and open another file · n stay";
    }
  }
  src.display = display;
  src.tick = tick;
  return BuildSnapshot(src);
}

bool Controller::EditAllowed() {
  const OptimizerState s = services_.optimizer->state();
  if (s == OptimizerState::kRunning || s == OptimizerState::kStepping) {
    Warn("the optimizer is running: pause it (r) or stop it (x) before editing.");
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
  const IterationRecord& r = wb_->history()[static_cast<std::size_t>(*view_.history_cursor)];
  Info(fmt::format("history {}/{}: {} k={}; Enter restores it, Esc returns",
                   *view_.history_cursor + 1, n, r.kind, r.k));
}

void Controller::OptimizerCommand(char32_t key) {
  OptimizerDriver& opt = *services_.optimizer;
  if (!opt.available()) {
    Warn(fmt::format("optimizer not available yet: {}", opt.unavailable_reason()));
    return;
  }
  const OptimizerState s = opt.state();
  const bool busy = s == OptimizerState::kRunning || s == OptimizerState::kStepping;
  auto prepare_if_needed = [&] {
    if (!opt.prepared()) {
      LeaveHistory();
      opt.Prepare(wb_->problem(), wb_->design(), wb_->document().bounds, wb_->settings(),
                  wb_->history());
    }
  };
  if (key == U'n') {
    if (busy) {
      Info("the optimizer is already computing an iteration");
      return;
    }
    prepare_if_needed();
    opt.Step();
    Info("optimizer: one iteration");
  } else if (key == U'r') {
    if (busy) {
      opt.Pause();
      Info("optimizer: pausing after this iteration");
    } else {
      prepare_if_needed();
      opt.Run();
      Info("optimizer: running (r pauses, x stops)");
    }
  } else if (key == U'x') {
    if (!opt.prepared()) {
      Info("the optimizer is not running");
      return;
    }
    opt.Stop();
    Info("optimizer: stopped");
  }
}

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
      view_.focused_chart = (view_.focused_chart + 3) % 4;
      return;
    case C::kRight:
      view_.focused_chart = (view_.focused_chart + 1) % 4;
      return;
    case C::kTab:
      view_.focused_chart = (view_.focused_chart + 1) % 4;
      return;
    case C::kBackTab:
      view_.focused_chart = (view_.focused_chart + 3) % 4;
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
      prompt_ = Prompt{PromptKind::kValue, view_.selected, "", ""};
      return;
    case C::kBackspace:
    case C::kDelete:
    case C::kHome:
    case C::kEnd:
    case C::kPageUp:
    case C::kPageDown:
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
    case U'u':
      if (!EditAllowed()) return;
      LeaveHistory();
      {
        const std::string what = wb_->UndoLabel();
        if (wb_->Undo())
          Info(fmt::format("undid {}", what));
        else
          Info("nothing to undo");
      }
      return;
    case kCtrlR:
      if (!EditAllowed()) return;
      LeaveHistory();
      {
        const std::string what = wb_->RedoLabel();
        if (wb_->Redo())
          Info(fmt::format("redid {}", what));
        else
          Info("nothing to redo");
      }
      return;
    case U'v':
      view_.chart_layout =
          view_.chart_layout == ChartLayout::kGrid ? ChartLayout::kSingle : ChartLayout::kGrid;
      return;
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
    case U'g':
    case U'G': {
      if (!EditAllowed()) return;
      const int cur = static_cast<int>(wb_->settings().roll_quickness_gradient);
      const auto next = static_cast<GradientMethod>(
          (cur + (key.ch == U'g' ? 1 : kNumGradientMethods - 1)) % kNumGradientMethods);
      wb_->SetGradientMethod(next);
      Info(fmt::format("quickness gradients: {} ({})", ToString(next), rotorhq::Describe(next)));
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
      if (wb_->path().empty()) {
        prompt_ = Prompt{PromptKind::kSaveAs, 0, "", ""};
      } else {
        Save(wb_->path(), false);
      }
      return;
    case U'S':
      prompt_ = Prompt{PromptKind::kSaveAs, 0, wb_->path(), ""};
      return;
    case U'o':
      if (wb_->modified()) {
        confirm_ = ConfirmKind::kOpen;
      } else {
        prompt_ = Prompt{PromptKind::kOpen, 0, "", ""};
      }
      return;
    case U'?':
      view_.help = true;
      return;
    case U'q':
    case kCtrlC:
      if (wb_->modified())
        confirm_ = ConfirmKind::kQuit;
      else
        quit_ = true;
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

void Controller::HandleConfirmKey(const Key& key) {
  const ConfirmKind kind = *confirm_;
  const bool yes = key.Is(U'y') || key.Is(U'Y');
  const bool save = key.Is(U's') && kind == ConfirmKind::kQuit;
  const bool no = key.Is(U'n') || key.Is(U'N') || key.code == Key::Code::kEscape;
  if (!yes && !save && !no) return;  // the question stays until it is answered
  confirm_.reset();
  if (no) {
    Info("cancelled");
    return;
  }
  if (kind == ConfirmKind::kQuit) {
    if (save) {
      if (wb_->path().empty()) {
        prompt_ =
            Prompt{PromptKind::kSaveAs, 0, "", "choose a file; the workbench quits after saving"};
        quit_after_save_ = true;
        return;
      }
      Save(wb_->path(), true);
      return;
    }
    quit_ = true;
    return;
  }
  prompt_ = Prompt{PromptKind::kOpen, 0, "", ""};
}

void Controller::HandlePromptKey(const Key& key) {
  Prompt& p = *prompt_;
  using C = Key::Code;
  if (key.code == C::kEscape) {
    prompt_.reset();
    quit_after_save_ = false;
    Info("cancelled");
    return;
  }
  if (key.code == C::kEnter) {
    SubmitPrompt();
    return;
  }
  if (key.code == C::kBackspace || key.code == C::kDelete) {
    PopCodePoint(p.text);
    p.error.clear();
    return;
  }
  if (key.code != C::kChar) return;
  if (key.ch == kCtrlU) {
    p.text.clear();
    return;
  }
  if (key.ch < 0x20 || key.ch == 0x7f) return;
  if (p.text.size() < 512) AppendUtf8(p.text, key.ch);
  p.error.clear();
}

void Controller::SubmitPrompt() {
  Prompt p = *prompt_;
  switch (p.kind) {
    case PromptKind::kValue: {
      const auto v = ParseNumber(p.text);
      if (!v) {
        prompt_->error = p.text.empty() ? "type a number (Esc cancels)"
                                        : fmt::format("'{}' is not a number", p.text);
        return;
      }
      if (auto err = wb_->SetValue(p.var, *v)) {
        prompt_->error = *err;
        return;
      }
      prompt_.reset();
      last_edit_ = fmt::format("{} = {}", VarName(p.var), FormatValue(*v));
      Info(fmt::format("{} set to {}", VarName(p.var), FormatValue(*v)));
      return;
    }
    case PromptKind::kSaveAs: {
      if (p.text.empty()) {
        prompt_->error = "type a file name (Esc cancels)";
        return;
      }
      prompt_.reset();
      const bool then_quit = quit_after_save_;
      quit_after_save_ = false;
      Save(p.text, then_quit);
      return;
    }
    case PromptKind::kOpen: {
      if (p.text.empty()) {
        prompt_->error = "type a file name (Esc cancels)";
        return;
      }
      prompt_.reset();
      Open(p.text);
      return;
    }
  }
}

nlohmann::json Controller::ViewJson() const {
  return {{"selected", VarName(view_.selected)},
          {"focused_chart", view_.focused_chart},
          {"chart_layout", view_.chart_layout == ChartLayout::kGrid ? "grid" : "single"},
          {"compact_main", view_.compact_main == CompactMain::kCharts ? "charts" : "time-history"},
          {"compact_side",
           view_.compact_side == CompactSide::kConstraints ? "constraints" : "optimizer"},
          {"maneuver", view_.maneuver == 0 ? "roll" : "pitch"}};
}

void Controller::ApplyViewJson(const nlohmann::json& ui, Size screen) {
  view_ = ViewState{};
  view_.chart_layout =
      screen.w >= 120 && screen.h >= 36 ? ChartLayout::kGrid : ChartLayout::kSingle;
  if (!ui.is_object()) return;
  auto str = [&](const char* key) {
    return ui.contains(key) && ui[key].is_string() ? ui[key].get<std::string>() : "";
  };
  if (auto v = FindDesignVariable(str("selected"))) view_.selected = *v;
  if (ui.contains("focused_chart") && ui["focused_chart"].is_number_integer())
    view_.focused_chart = std::clamp(ui["focused_chart"].get<int>(), 0, 3);
  if (str("chart_layout") == "grid") view_.chart_layout = ChartLayout::kGrid;
  if (str("chart_layout") == "single") view_.chart_layout = ChartLayout::kSingle;
  if (str("compact_main") == "time-history") view_.compact_main = CompactMain::kTimeHistory;
  if (str("compact_side") == "optimizer") view_.compact_side = CompactSide::kOptimizer;
  if (str("maneuver") == "pitch") view_.maneuver = 1;
}

void Controller::Save(const std::string& path, bool then_quit) {
  try {
    const std::string notice =
        services_.store->Save(path, wb_->DocumentForSave(wb_->UiState(ViewJson())));
    wb_->set_path(path);
    wb_->MarkSaved();
    Info(notice.empty() ? fmt::format("saved {}", path) : fmt::format("saved {}; {}", path, notice));
    if (then_quit) quit_ = true;
  } catch (const std::exception& e) {
    Error(e.what());
  }
}

void Controller::Open(const std::string& path) {
  try {
    WorkbenchDocument doc = services_.store->Load(path);
    hq::ChartSet charts = services_.store->Charts(path, doc);
    const std::string message = doc.load_message;
    auto wb = std::make_unique<Workbench>(std::move(doc), charts, path);
    charts_ = std::move(charts);
    if (services_.optimizer->prepared()) services_.optimizer->Stop();
    wb_ = std::move(wb);
    ++tag_;
    cache_.clear();
    last_shown_.reset();
    ApplyViewJson(wb_->document().ui_state, screen_);
    Info(message.empty() ? fmt::format("opened {}", path) : fmt::format("opened {}: {}", path, message));
  } catch (const std::exception& e) {
    Error(e.what());
  }
}

std::string Controller::SaveJournal() {
  try {
    const std::string where =
        services_.store->SaveJournal(wb_->path(), wb_->DocumentForSave(wb_->UiState(ViewJson())));
    return fmt::format("the session was saved to {}", where);
  } catch (const std::exception& e) {
    return fmt::format("the session could not be saved: {}", e.what());
  }
}

}  // namespace rotorhq::ui
