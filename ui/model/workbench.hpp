#pragma once
/// \file
/// The workbench model: the document and every edit the user makes to it (undoable), the recorded
/// history with each entry's chart points (the trail), and the interactive step of each design
/// variable. Pure state, no threads, no terminal: the controller (ui/app/controller.hpp) drives it
/// from keys and from the results of the worker thread.

#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/design/problem.hpp"
#include "ui/model/document.hpp"
#include "ui/model/problem_charts.hpp"

namespace rotorhq::ui {

/// The chart points of one history entry, one per chart of the problem (ProblemCharts order), SI;
/// empty where unknown (e.g. an entry loaded from a file without a trail, or an undefined metric).
struct ChartMarks {
  std::vector<std::optional<hq::ChartPoint>> points;
  bool empty() const {
    for (const auto& p : points)
      if (p) return false;
    return true;
  }
};

/// The chart points of an evaluation on `charts`.
ChartMarks MarksOf(const std::vector<ProblemChart>& charts, const Evaluation& ev);

/// The history record of a user evaluation (kind "evaluation") of `ev`, numbered `k`.
IterationRecord RecordOf(const Evaluation& ev, int k, const OptimizerSettings& settings);

/// Step exponents: the step of variable i is DesignTable()[i].nudge_step * 10^exponent.
inline constexpr int kMinStepExponent = -3;
inline constexpr int kMaxStepExponent = 3;

class Workbench {
 public:
  /// `charts` must hold the charts of the default constraint settings (the built-in ADS-33 set
  /// does). `path` is the session file ("" for a session not saved yet).
  Workbench(WorkbenchDocument doc, hq::ChartSet charts, std::string path);

  const WorkbenchDocument& document() const { return doc_; }
  /// The problem evaluations use (the document's aircraft and problem settings, the charts).
  std::shared_ptr<const Problem> problem() const { return problem_; }
  /// The problem's charts (ProblemCharts), in the order of every ChartMarks and chart view.
  const std::vector<ProblemChart>& charts() const { return charts_; }
  const std::string& path() const { return path_; }
  void set_path(std::string path) { path_ = std::move(path); }

  /// Unsaved changes since the document was opened or last saved.
  bool modified() const { return modified_; }
  /// The document as saved now, with the ui state recorded in it (MarkSaved() clears `modified`).
  WorkbenchDocument DocumentForSave(const nlohmann::json& ui_state) const;
  void MarkSaved() { modified_ = false; }
  /// The document differs from its file although nothing was edited here (work recovered from
  /// the journal).
  void MarkModified() { modified_ = true; }

  const Design& design() const { return doc_.design; }
  const OptimizerSettings& settings() const { return doc_.optimizer; }

  /// Sets variable `var` to `value` (SI). Returns an error sentence (and changes nothing) when the
  /// value is not finite, outside the bounds, or not usable by the model; std::nullopt on success.
  std::optional<std::string> SetValue(int var, double value);
  /// Moves variable `var` by `direction` (+1 / -1) steps, stopping at a bound; an error sentence
  /// when it already is at that bound.
  std::optional<std::string> Nudge(int var, int direction);
  /// Replaces the whole design (e.g. an optimizer iteration); `what` names the edit for undo.
  std::optional<std::string> SetDesign(const Design& d, const std::string& what);
  double Step(int var) const;
  int StepExponent(int var) const { return step_exponent_[static_cast<std::size_t>(var)]; }
  /// Multiplies (+1) or divides (-1) the step of `var` by 10, within 10^-3 .. 10^3 of the default.
  void ScaleStep(int var, int direction);

  void SetGradientMethod(GradientMethod m);
  void SetAlgorithm(Algorithm a);

  /// Edits of the problem's constraint settings (undoable; the problem is rebuilt, so evaluations
  /// of the old one no longer apply). An error sentence, changing nothing, for an id the problem
  /// does not register or a margin outside 0 .. kMaxDesignMargin; std::nullopt on success.
  std::optional<std::string> SetConstraintClass(std::string_view id, ConstraintClass c);
  std::optional<std::string> SetConstraintOn(std::string_view id, bool on);
  /// `margin` is a fraction (0.1 for 10 %).
  std::optional<std::string> SetDesignMargin(double margin);
  /// The design and the design margin together, as one edit (the design-margin search's result).
  std::optional<std::string> AdoptDesignAndMargin(const Design& d, double margin,
                                                  const std::string& what);

  /// Undo / redo of design and settings edits; false when there is nothing to undo / redo.
  bool Undo();
  bool Redo();
  bool CanUndo() const { return !undo_.empty(); }
  bool CanRedo() const { return !redo_.empty(); }
  /// What the next undo / redo would revert / repeat, e.g. "k_beta = 55900".
  std::string UndoLabel() const { return undo_.empty() ? "" : undo_.back().what; }
  std::string RedoLabel() const { return redo_.empty() ? "" : redo_.back().what; }

  const std::vector<IterationRecord>& history() const { return doc_.history; }
  /// The session's studies (core/optimize/study.hpp).
  const std::vector<sessions::SessionStudy>& studies() const { return doc_.studies; }
  /// Adds `study`, or replaces the one of its name (a run's new summary); the document is then
  /// modified (not an undoable edit: the rows are in the study's CSV whatever happens).
  void SetStudy(sessions::SessionStudy study);
  const std::vector<ChartMarks>& marks() const { return marks_; }
  /// Records a completed evaluation of the current design as a history entry (kind "evaluation"),
  /// unless the last entry already is this design. Returns whether an entry was added.
  bool RecordEvaluation(const Evaluation& ev);
  /// Appends an optimizer record; `ev` (may be null) gives its chart points.
  void AppendRecord(IterationRecord record, const Evaluation* ev);
  /// Makes history entry `index` the current design (undoable).
  std::optional<std::string> RestoreHistory(int index);

  /// The view state stored in the document's view: the workbench's part (steps, trail) merged
  /// into `view` (the controller's part: selection, layout ...).
  /// `with_trail` false leaves out the chart trail (the journal's state lines do not need it).
  nlohmann::json UiState(nlohmann::json view, bool with_trail = true) const;

 private:
  struct Edit {
    Design design;
    OptimizerSettings settings;
    ProblemSettings problem_settings;
    std::shared_ptr<const Problem> problem;  ///< built from problem_settings
    std::string what;
  };
  void PushUndo(std::string what);
  /// Makes `settings` the document's problem settings (rebuilding the problem), pushing an undo
  /// entry named `what`; an error sentence (and nothing changed) when the problem cannot be made.
  std::optional<std::string> SetProblemSettings(const ProblemSettings& settings,
                                                const std::string& what);
  /// Undo (from undo_ to redo_) or redo (the other way): the newest edit of `from` is reverted and
  /// the state it replaces goes onto `to`.
  bool Revert(std::vector<Edit>& from, std::vector<Edit>& to);
  /// A history entry's marks with no point on any chart.
  ChartMarks NoMarks() const;
  void ApplyUiState(const nlohmann::json& ui);

  WorkbenchDocument doc_;
  std::shared_ptr<const Problem> problem_;
  std::vector<ProblemChart> charts_;
  std::string path_;
  bool modified_ = false;
  std::vector<Edit> undo_, redo_;
  std::array<int, kNumDesignVariables> step_exponent_{};
  std::vector<ChartMarks> marks_;  ///< parallel to doc_.history
};

}  // namespace rotorhq::ui
