#pragma once
/// \file
/// Data collection for a frame: turns the workbench state and the evaluation of the design shown
/// into a Snapshot (ui/render/snapshot.hpp). This is the only place that reads Evaluation fields
/// for display, so the renderer stays independent of the physics.

#include <optional>

#include "ui/model/model_responses.hpp"
#include "ui/model/workbench.hpp"
#include "ui/render/snapshot.hpp"

namespace rotorhq::ui {

/// |g| within this band of the boundary (on the feasible side) is "active": g in (-0.02, 0] for the
/// scaled chart distances (2 % of a chart's distance scale) and for the stability margins (0.02
/// 1/s).
inline constexpr double kActiveBand = 0.02;
ConstraintState Classify(double g, bool feasible);

/// The controller's view state (what is selected, how the screen is laid out).
struct ViewState {
  int selected = 0;
  int focused_chart = 0;
  ChartLayout chart_layout = ChartLayout::kGrid;
  /// The user chose chart_layout (v); otherwise it follows the terminal's size.
  bool layout_chosen = false;
  CompactMain compact_main = CompactMain::kCharts;
  CompactSide compact_side = CompactSide::kConstraints;
  int maneuver = 0;  ///< time history: 0 roll, 1 pitch
  bool help = false;
  bool log = false;                   ///< the message log is open
  int log_scroll = 0;                 ///< wrapped lines scrolled back from its newest line
  int constraint_page = 0;            ///< Snapshot::constraint_page
  int selected_constraint = 0;        ///< Snapshot::selected_constraint
  std::optional<int> history_cursor;  ///< browsing: the history entry shown
  bool study = false;                 ///< the study view (T) is open
  int study_index = 0;                ///< the session's study it shows
  int study_constraint = 0;           ///< the constraint it maps (-1: the objective)
};

/// Everything the builder reads.
struct SnapshotSources {
  const Workbench* workbench = nullptr;
  const ViewState* view = nullptr;
  Design shown_design;  ///< the design displayed (current, or the history entry)
  const Evaluation* evaluation =
      nullptr;  ///< the latest evaluation available for the panels (may be null)
  const ModelResponses* overlay =
      nullptr;                   ///< second model's responses for the time history (may be null)
  bool out_of_date = false;      ///< `evaluation` is not of `shown_design`
  std::string evaluation_error;  ///< an evaluation that threw: its sentence
  OptimizerView optimizer;
  StatusView status;
  PromptView prompt;
  ConfirmView confirm;
  std::vector<LogLine> log;  ///< the message log, oldest first
  bool read_only = false;
  DisplayCaps display;
  int tick = 0;
};

Snapshot BuildSnapshot(const SnapshotSources& src);

/// The design rows of `shown` (values) against the document's initial design, bounds and steps.
std::vector<DesignRow> DesignRows(const Workbench& wb, const Design& shown, const Evaluation* ev);

/// The constraint rows of an evaluation. `record`, when given, is the history record of the design
/// shown: a quickness constraint whose gradient fell back from its low-order method to `full` in
/// the step that produced it (IterationRecord::fallbacks) shows "full*" (a quickness row) or "fd*"
/// (an exact row that was differenced) and the reason.
std::vector<ConstraintRow> ConstraintRows(const Problem& problem, const Evaluation& ev,
                                          const OptimizerSettings& settings,
                                          const IterationRecord* record = nullptr);

/// The time history of manoeuvre 0 (roll) or 1 (pitch), with the overlay when given.
TimeHistoryView TimeHistory(const Problem& problem, const Evaluation& ev, int maneuver,
                            const ModelResponses* overlay);

/// The soft constraints `ev` does not meet, by id, ", "-separated ("" if none).
std::string SoftUnmetNames(const Evaluation& ev);

/// "study.json" for "/path/to/study.json"; "" stays "".
std::string BaseName(const std::string& path);

}  // namespace rotorhq::ui
