#pragma once
/// \file
/// The controller: turns keys into workbench edits, view changes, saves and optimizer commands;
/// collects the worker's results and the optimizer's events; decides what must be evaluated; and
/// builds the Snapshot of each frame. It does no computation itself and never blocks: evaluations
/// go to an Evaluator (the worker thread), iterations to an OptimizerDriver, files to a
/// SessionStore. No terminal here either, so the whole key handling is unit-tested with a
/// synchronous evaluator.

#include <cstdint>
#include <functional>
#include <future>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "ui/app/eval_worker.hpp"
#include "ui/app/margin_search_driver.hpp"
#include "ui/app/optimizer_driver.hpp"
#include "ui/app/session_store.hpp"
#include "ui/app/study_worker.hpp"
#include "ui/model/snapshot_builder.hpp"
#include "ui/model/study_table.hpp"
#include "ui/model/workbench.hpp"
#include "ui/render/geometry.hpp"
#include "ui/term/keys.hpp"

namespace rotorhq::ui {

/// Writes the HTML design-review report of `session` (its charts `charts`, its file
/// `session_path`, "" when not saved yet) to `out`; throws std::exception with one sentence when it
/// cannot (src/html_report.hpp's WriteReport: it never replaces a file that is not a report).
/// Called on a thread of its own.
/// `unsaved`: the session differs from its file (the report says so).
using ReportWriter =
    std::function<void(const sessions::Session& session, const hq::ChartSet& charts,
                       const std::string& session_path, const std::string& out, bool unsaved)>;

/// Where the report of `session_path` goes by default: its name with .html
/// ("rotorhq-report.html" for a session not saved yet).
std::string ReportPathFor(const std::string& session_path);

/// The collaborators of the controller (not owned; they outlive it).
struct Services {
  Evaluator* evaluator = nullptr;
  OptimizerDriver* optimizer = nullptr;
  const SessionStore* store = nullptr;
  std::shared_ptr<const ResponseOverlay> overlay;  ///< for evaluations handed over by the optimizer
  /// The design-margin search (F); null: not available here (F says so).
  MarginSearchDriver* margin_search = nullptr;
  /// The HTML report (H); null: not available here (H says so).
  ReportWriter report = nullptr;
};

class Controller {
 public:
  /// `charts` is the chart set documents are opened with; `screen` the terminal size at start
  /// (chooses the default chart layout when the document has no ui state).
  Controller(std::unique_ptr<Workbench> workbench, hq::ChartSet charts, Services services,
             Size screen);

  /// One key press.
  void HandleKey(const Key& key);
  /// Takes the worker's results and the optimizer's events and schedules the evaluation the screen
  /// needs. Returns true when anything the screen shows changed.
  bool Poll();
  /// Appends the history records not yet on disk to the session's journal (errors go to the status
  /// line).
  void JournalNewRecords();
  /// The frame's data.
  Snapshot MakeSnapshot(const DisplayCaps& display, int tick) const;

  /// q (confirmed) was pressed.
  bool quit_requested() const { return quit_; }
  /// Ctrl-L was pressed since the last call (the terminal redraws everything).
  bool TakeRedrawRequest();
  /// Saves what SIGHUP / SIGTERM must not lose; returns a sentence saying where (or why not).
  std::string SaveJournal();
  /// Something wrote to stdout/stderr while the UI ran (caught by the terminal layer): shown as a
  /// warning.
  void ShowExternalOutput(const std::string& first_line);
  /// An evaluation, an optimizer iteration or a design-margin search is in progress (the screen
  /// animates).
  bool Busy() const;
  /// The clock of the busy timer, monotonic seconds (tests); std::chrono::steady_clock by default.
  void SetClock(std::function<double()> clock) { clock_ = std::move(clock); }
  /// The terminal's size changed (the default chart layout of a newly opened document depends on
  /// it; the grid is shown only where it fits).
  void SetScreen(Size screen);
  /// The session file is held by another program (`holder` says who, SessionStore::Lock): the
  /// workbench asks whether to view it read-only or to cancel (quit).
  void AskReadOnly(const std::string& holder);
  /// The session's lock could not be taken (`reason`, e.g. no permission in its folder): it is
  /// shown read-only.
  void OpenReadOnly(const std::string& reason);
  /// Shows a message (and logs it), e.g. a stale lock that was taken over at start.
  void Notify(Severity severity, std::string message);
  /// Nothing is saved here: another program holds the session, or the user chose to view it.
  bool read_only() const { return read_only_; }
  /// The message log, oldest first.
  const std::vector<LogLine>& log() const { return log_; }

  const Workbench& workbench() const { return *wb_; }
  const ViewState& view() const { return view_; }
  /// The design the panels show (the current design, or the history entry being browsed).
  Design ShownDesign() const;
  /// The cached evaluation of `d`, if any.
  /// The cached evaluation of `d` for the problem now, if any.
  const EvaluationResult* Cached(const Design& d) const;
  /// The newest cached evaluation of `d` for any problem (shown out of date while the problem's
  /// own is computed).
  const EvaluationResult* CachedOfAnyProblem(const Design& d) const;
  /// The last status message and its severity.
  const std::string& message() const { return message_; }
  Severity severity() const { return severity_; }
  /// Whether a prompt or question is open.
  bool prompting() const { return prompt_.has_value(); }
  bool confirming() const { return confirm_.has_value(); }

 private:
  enum class PromptKind { kValue, kSaveAs, kOpen, kMargin, kReport };
  struct Prompt {
    PromptKind kind;
    int var = 0;
    std::string text;
    std::string error;
    std::string error_short;
  };
  enum class ConfirmKind {
    kQuit,     ///< q with unsaved changes
    kOpen,     ///< o with unsaved changes
    kReplace,  ///< save as onto another session's file
    kLocked,   ///< the session (at start) or the file o opens is held by another program
  };

  void Info(std::string m) { Notify(Severity::kInfo, std::move(m)); }
  void Warn(std::string m) { Notify(Severity::kWarning, std::move(m)); }
  void Error(std::string m) { Notify(Severity::kError, std::move(m)); }
  double Now() const;

  /// What the prompt, the question and the optimizer panel show now.
  PromptView PromptPanel() const;
  ConfirmView ConfirmPanel() const;
  OptimizerView OptimizerPanel() const;
  void HandlePromptKey(const Key& key);
  void HandleConfirmKey(const Key& key);
  void SubmitPrompt();
  bool EditAllowed();
  void LeaveHistory();
  /// Moves the chart focus by `direction` over the problem's charts (wrapping).
  void FocusChart(int direction);
  /// Pages the constraint list (PgUp PgDn) by `direction`, stopping at its first and last page.
  void PageConstraints(int direction);
  void Nudge(int direction);
  /// J / K: the constraint row the class and on-off keys act on.
  void SelectConstraint(int direction);
  /// c / C: the selected constraint's next / previous class (kConstraintClasses' order).
  void CycleConstraintClass(int direction);
  /// e: switches the selected constraint on or off.
  void ToggleConstraint();
  /// The design margin prompt's text (percent) taken: an error sentence, or std::nullopt when set.
  std::optional<std::string> SubmitMargin(const std::string& text);
  /// The selected constraint's definition (the problem's registry), or null for an empty one.
  const ConstraintDefinition* SelectedConstraint() const;
  /// "pitch quickness: soft, L1 +23 % / shifted +13 %": the selected row in words.
  std::string DescribeConstraint() const;
  /// u (undo) or Ctrl-R (redo).
  void UndoRedo(bool redo);
  void Save(const std::string& path, bool then_quit);
  void Open(const std::string& path, bool read_only);
  void TryOpen(const std::string& path);
  void Quit(bool discard_unsaved);
  /// Takes the optimizer's events into the document (Poll's first part).
  bool TakeOptimizerEvents();
  void OptimizerCommand(char32_t key);
  void PrepareOptimizer(const std::string& why);
  /// F: starts the design-margin search on the current design and problem.
  void StartMarginSearch();
  /// A search of this document was started and its result not yet taken.
  bool MarginSearchRunning() const;
  /// Takes the search's progress and, once it ended, its result (Poll's part): adopts the design
  /// and margin found as one edit, or says why nothing changed. True when the screen changed.
  bool TakeMarginSearch();
  /// "margin search (x stops): 3 optimizations, 25.0 % met, 37.5 % not met".
  std::string MarginSearchActivity() const;
  /// The state journaled last (or that of the file as opened), as JSON text.
  std::string StateText() const;
  void JournalStateIfChanged();
  /// Marks the current document as what its file holds (after opening or saving).
  void MarkSavedBaseline();
  /// What quitting now would lose, in words ("changes to k_p and a1, 3 history records").
  std::string UnsavedSummary() const;
  /// The problem's edits since the file, in words ("the class of yaw bandwidth", "heave response
  /// switched off", "the design margin 10 %").
  std::vector<std::string> ProblemChanges() const;
  void HandleLogKey(const Key& key);
  void HistoryStep(int direction);
  void Remember(EvaluationResult r);
  /// The low-order model's responses of `r` for the chosen gradient methods (the overlay).
  void ComputeOverlay(EvaluationResult& r) const;
  nlohmann::json ViewJson() const;
  void ApplyViewJson(const nlohmann::json& ui, Size screen);
  std::string Describe(const Design& d) const;
  // The study view (controller_study.cpp).
  void ToggleStudyView();
  /// A key while the study view is open, or T, which opens it.
  void HandleStudyKey(const Key& key);
  /// Reads the shown study's CSV again (after a selection or while it runs).
  void ReloadStudyTable();
  /// r in the study view: runs (or resumes) the shown study; with none, adds a 12 x 12 map of the
  /// selected design variable and the next one over their bounds and runs it.
  void RunStudy();
  /// Takes a finished study run into the document (Poll's part). True when the screen changed.
  bool TakeStudy();
  StudyView StudyPanel() const;
  // The HTML report (controller_report.cpp).
  /// H: asks for the report's file name.
  void AskReport();
  /// Starts writing the report of the session as it is now to `out`, on a thread of its own.
  void StartReport(const std::string& out);
  /// Takes a finished report (Poll's part): says where it went or why not. True when it ended.
  bool TakeReport();

  std::unique_ptr<Workbench> wb_;
  hq::ChartSet charts_;
  Services services_;
  ViewState view_;
  std::optional<Prompt> prompt_;
  std::optional<ConfirmKind> confirm_;
  std::string confirm_path_;      ///< the file a kReplace / kLocked question is about
  std::string confirm_holder_;    ///< who holds confirm_path_ (kLocked)
  bool locked_at_start_ = false;  ///< kLocked is about the session opened at start
  std::string lock_holder_;       ///< who holds the session when read_only_
  bool read_only_ = false;
  bool discard_on_open_ = false;  ///< kOpen was answered "discard": the old journal goes aside
  std::vector<LogLine> log_;
  std::string journaled_state_;  ///< StateText() as last journaled (or as opened / saved)
  // What the file holds (the baseline of UnsavedSummary).
  Design saved_design_;
  ProblemSettings saved_problem_;
  std::string saved_settings_;
  std::size_t saved_history_ = 0;
  // Where the prepared optimizer run is: edits while paused restart it from the screen's design.
  Design optimizer_design_;
  std::string optimizer_settings_;
  int run_start_k_ = 0;
  bool in_run_ = false;  ///< a run of this document was prepared and has not ended
  bool optimizer_was_busy_ = false;
  bool search_pending_ = false;    ///< StartMarginSearch started one; its result is not taken yet
  std::size_t search_trials_ = 0;  ///< the trials shown so far
  double search_since_ = 0;        ///< when it started (Now())
  double busy_since_ = 0;          ///< when the optimizer's current iteration began (Now())
  std::function<double()> clock_;  ///< SetClock; null: std::chrono::steady_clock
  std::vector<EvaluationResult> cache_;  ///< most recently used last
  std::optional<Design> last_shown_;     ///< the design of the evaluation the panels showed last
  std::shared_ptr<const Problem> requested_problem_;  ///< of the last evaluation requested
  std::shared_ptr<const Problem> optimizer_problem_;  ///< of the prepared optimizer run
  std::uint64_t tag_ = 1;  ///< document generation: results of a closed document are dropped
  std::string message_;
  Severity severity_ = Severity::kInfo;
  std::string optimizer_status_;
  std::string last_edit_;
  Size screen_;
  bool quit_ = false;
  bool quit_after_save_ = false;
  bool redraw_ = false;
  bool dirty_ = true;
  std::unique_ptr<StudyWorker> study_worker_ = std::make_unique<StudyWorker>();
  StudyTable study_table_;
  double study_loaded_at_ = 0;
  std::future<void> report_;  ///< the report being written (valid until TakeReport takes it)
  std::string report_path_;   ///< where it goes
  double report_since_ = 0;   ///< when it started (Now())
};

}  // namespace rotorhq::ui
