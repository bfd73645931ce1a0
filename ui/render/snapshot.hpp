#pragma once
/// \file
/// Snapshot: everything one frame of the workbench shows, as plain values. It is built from the
/// workbench state (ui/model/snapshot_builder.hpp) and consumed by the pure renderer
/// (ui/panels/screen.hpp), so the drawing code never reaches into the document, the worker thread
/// or the physics (btop's separation of data collection and drawing). Values are SI unless a field
/// says otherwise; the renderer converts to the display units each chart axis states.

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "core/design/constraints.hpp"
#include "core/hq/chart.hpp"

namespace rotorhq::ui {

/// One row of the design-variable panel.
struct DesignRow {
  std::string name;             ///< ASCII key, e.g. "k_beta"
  std::string symbol;           ///< display symbol, e.g. "kβ"
  std::string link;             ///< what the variable stands for, e.g. "k_p = k_φ"
  std::string unit;             ///< SI unit
  std::string description;      ///< one line, e.g. "flap root-spring stiffness"
  double value = 0;             ///< the design shown (current, or the history entry being browsed)
  double initial = 0;           ///< at the session's start
  double lower = 0, upper = 1;  ///< side constraints
  double step = 0;              ///< the nudge step of + / -
  /// Coupled rotating blade frequency shown beside k_beta (flap) and k_zeta (lag), /rev.
  std::optional<double> coupled_frequency_per_rev;
  std::string frequency_label;  ///< "flap" or "lag" when coupled_frequency_per_rev is set
  bool frozen = false;          ///< held by the optimizer
};

/// A design's place on one ADS-33 chart.
struct ChartView {
  hq::Chart chart;          ///< the chart definition (boundaries SI, axes with display units)
  std::string short_title;  ///< e.g. "Roll quickness, TA&T"
  bool has_point = false;   ///< false when not evaluated yet or the metric is undefined
  hq::ChartPoint point;     ///< the design's point (SI)
  int level = 0;            ///< 1, 2, 3; 0 when unknown
  bool outside_domain = false;
  bool has_foot = false;
  hq::ChartPoint foot;                ///< foot of the perpendicular on the Level 1 boundary (SI)
  double g = 0;                       ///< signed distance of Eq. (3): g <= 0 inside Level 1
  std::vector<hq::ChartPoint> trail;  ///< past iterations' points, oldest first (SI)
  /// The design margin in force (fraction, 0..0.5); when > 0 `shifted_level1` is the Level 1
  /// boundary it moves into the Level 1 region (hq::ShiftedLevel1Boundary), SI.
  double design_margin = 0;
  std::vector<hq::ChartPoint> shifted_level1;
  std::string note;                   ///< why there is no point, or a remark on it (one sentence)
};

/// Classification of a constraint value g (g <= 0 feasible).
enum class ConstraintState { kViolated, kActive, kSatisfied, kUnknown };

struct ConstraintRow {
  std::string name;        ///< "roll quickness"
  std::string short_name;  ///< "roll quickness" / "lag regr. stab." (compact layout)
  double g = 0;            ///< constraint value
  std::string unit;        ///< unit of g: "-" (scaled chart distance) or "1/s"
  std::string
      value_text;  ///< the physical value behind g: "2.93 1/s", "12.3 rad/s, 0.023 s", "-0.23 1/s"
  ConstraintState state = ConstraintState::kUnknown;
  /// The class in force (the problem's settings): hard, soft and objective ones are optimized;
  /// check-only ones are reported only (the feasibility does not count them).
  ConstraintClass cls = ConstraintClass::kHard;
  bool on = true;  ///< false: switched off (not evaluated, no value)
  /// With a design margin > 0: the margin (-g) to the real Level 1 boundary and to the one the
  /// margin moved, long and short ("L1 +23 % / shifted +13 %", "+23 / +13 %"; eigenvalue
  /// constraints in 1/s); empty when the margin is 0 or the value unknown.
  std::string margins;
  std::string margins_short;
  /// A chart constraint whose metric is undefined (no point on the chart): g = +1 is the penalty
  /// that counts it as violated, not a distance, so no margin is shown.
  bool undefined_point = false;
  std::optional<int> level;  ///< ADS-33 level of chart constraints
  std::string gradient;      ///< how its gradient is computed, e.g. "tf3", "fd"
  std::string detail;  ///< physical values: "(19.7 deg, 2.93 1/s)", the mode's eigenvalue, ...
  /// A quickness gradient that fell back to `full` in the step to this design: why (also at the end
  /// of `detail`); empty otherwise.
  std::string fallback;
};

/// Objective and feasibility of the design shown.
struct SummaryView {
  bool evaluated = false;
  double objective = 0;       ///< J when feasible, the sum of violations otherwise
  double control_effort = 0;  ///< J, deg^2 s
  double violation = 0;       ///< sum of max(g, 0)
  bool feasible = false;
  /// The optimizer phase of the design shown: "feasibility" (hard constraints violated), "soft"
  /// (soft ones unmet) or "objective" (ObjectivePhaseOf; "objective" also when the optimizer run
  /// that made it gave up on the soft constraints, then `soft_unmet` names them).
  std::string phase;
  std::string soft_unmet;     ///< the soft constraints not met, ", "-separated ("" if none)
  double design_margin = 0;   ///< the design margin in force (fraction, 0..0.5)
  double evaluation_seconds = 0;
  std::string failure;  ///< one sentence when the evaluation failed (trim, integrator)
};

struct OptimizerView {
  bool available = false;     ///< false until an optimizer is wired in
  std::string algorithm;      ///< "slsqp"
  std::string roll_gradient;  ///< gradient method of the roll quickness constraint, "tf3"
  std::string pitch_gradient;
  std::string gradient_description;  ///< e.g. "three poles and one zero, Eq. (5)"
  int iteration = 0;                 ///< the session's iteration count (k of the last iteration)
  int run_iteration = 0;  ///< iterations of the current run (each run may make max_iterations)
  bool in_run = false;    ///< a run is prepared (run_iteration counts its iterations)
  int max_iterations = 0;
  int function_evaluations = 0;
  int gradient_evaluations = 0;
  std::vector<double> objective_history;  ///< objective of each accepted iteration, oldest first
  std::string state;   ///< "idle", "running", "paused", "stopped", "converged", "unavailable"
  std::string status;  ///< one sentence: the last event or why it is unavailable
};

/// One sampled curve.
struct Series {
  std::string label;  ///< e.g. "full nonlinear", "linear 34-state"
  std::vector<double> t_s;
  std::vector<double> y;  ///< in the channel's display unit
};

/// One channel of the time history: the full model's response and, when available, a second
/// model's.
struct TimeChannel {
  std::string name;  ///< "φ", "p", "θ1c"
  std::string unit;  ///< display unit, "deg", "deg/s"
  Series primary;
  std::optional<Series> overlay;
};

struct TimeHistoryView {
  std::string maneuver;       ///< "roll" or "pitch"
  std::string input;          ///< e.g. "20 deg lateral attitude step"
  std::string primary_label;  ///< legend of the primary curves
  std::string overlay_label;  ///< legend of the overlay, empty without one
  std::vector<TimeChannel> channels;
};

enum class Severity { kInfo, kWarning, kError };

struct StatusView {
  bool busy = false;         ///< a computation is running
  std::string activity;      ///< what is being computed, e.g. "evaluating k_β = 5.49e4"
  double busy_seconds = 0;   ///< how long it has run
  bool out_of_date = false;  ///< the panels show results of another design than the one displayed
  std::string message;       ///< the last message (saved, rejected value, ...)
  Severity severity = Severity::kInfo;
};

/// Browsing the recorded history with < and >.
struct HistoryView {
  bool browsing = false;
  int index = 0;     ///< 0-based entry shown
  int count = 0;     ///< number of entries
  std::string kind;  ///< "iteration", "evaluation", ...
  int k = 0;         ///< iteration number of the entry
};

enum class ChartLayout { kSingle, kGrid };
/// What the big pane of the compact layout shows.
enum class CompactMain { kCharts, kTimeHistory };
/// What the side pane of the compact layout shows.
enum class CompactSide { kConstraints, kOptimizer };

/// A one-line text prompt (Enter on a value, S, o).
struct PromptView {
  bool active = false;
  std::string label;        ///< "k_β [N·m/rad] ="
  std::string text;         ///< typed so far
  std::string hint;         ///< "2.5e4 .. 1.2e5, Enter accepts, Esc cancels"
  std::string error;        ///< why the last input was rejected (shown instead of the hint)
  std::string error_short;  ///< the same in a few words, for a narrow status line
};

/// A yes/no question (quit with unsaved changes).
struct ConfirmView {
  bool active = false;
  std::string question;
  std::string choices;  ///< "y quit without saving · s save and quit · n stay"
};

/// One message of the message log.
struct LogLine {
  std::string time;  ///< "14:03:11"
  Severity severity = Severity::kInfo;
  std::string text;  ///< the whole message
};

/// The message log overlay (every status-line message, whole, with its time).
struct LogView {
  bool visible = false;
  std::vector<LogLine> lines;  ///< oldest first
  int scroll = 0;              ///< wrapped lines scrolled back from the newest
};

/// One point of a study's design-space map: its place (the two mapped inputs, display units), the
/// value shown (a constraint's g, or the objective; NaN when the point has none) and that
/// constraint's ADS-33 Level there (0 unknown or none).
struct StudyMapPoint {
  double x = 0, y = 0;
  double value = 0;
  int level = 0;
};

/// The study view (T): a session's study read from its CSV. A grid or hypercube is a map of one
/// constraint's margin over two inputs, coloured by Level (or by the sign of g), with the g = 0
/// contour and the current design; a Monte Carlo study is a histogram of the constraint's g with
/// the probability of violating it and of leaving Level 1. Either way the inputs ranked by their
/// influence (standardized regression coefficients).
struct StudyView {
  bool visible = false;
  std::string title;     ///< "study 1/2 "map": grid k_beta x k_zeta, 144 points"
  std::string quantity;  ///< "g of roll quickness" / "objective J (deg² s)"
  std::vector<std::string> lines;  ///< facts: points, failures, CSV path, probabilities
  bool map = false;
  std::string x_label, y_label;  ///< "k_beta (N·m/rad)"
  double x0 = 0, x1 = 1, y0 = 0, y1 = 1;
  int nx = 0, ny = 0;  ///< a grid's counts (the map is then cell-exact); 0 for scattered points
  std::vector<StudyMapPoint> points;
  std::optional<std::pair<double, double>> current;  ///< the design now, when inside the map
  bool objective = false;  ///< the map shows the objective: shaded by value, no Levels, no contour
  bool histogram = false;
  std::vector<double> values;  ///< the histogram's samples (finite ones)
  std::vector<std::pair<std::string, double>> ranking;  ///< input, coefficient
  std::string progress;  ///< "running: 40/144 points, 12 s" while the study runs here
  std::string empty_note;  ///< why nothing is drawn (no study, no CSV yet, ...)
};

/// Capabilities of the terminal the frame is for.
struct DisplayCaps {
  bool unicode = true;  ///< UTF-8 locale: Braille, box drawing, Greek; otherwise ASCII only
  bool color = true;    ///< colours (false with NO_COLOR or a monochrome terminal)
};

struct Snapshot {
  std::string session_name;  ///< file name shown in the header ("new session" when none)
  bool modified = false;     ///< unsaved changes
  bool read_only = false;    ///< another program holds the session: it cannot be saved here
  std::vector<DesignRow> design;
  int selected = 0;               ///< selected design row
  std::vector<ChartView> charts;  ///< one per chart constraint of the problem, in its order
  int focused_chart = 0;
  /// The layout the user chose; the renderer shows the grid only where it fits (GridFits).
  ChartLayout chart_layout = ChartLayout::kGrid;
  std::vector<ConstraintRow> constraints;
  /// The page of the constraint list (PgUp PgDn) where its rows do not all fit: 0 the rows nearest
  /// to violation, 1 on the whole list in order (the renderer clamps it to the last page).
  int constraint_page = 0;
  int selected_constraint = 0;  ///< the constraint row the class / on-off keys act on
  SummaryView summary;
  OptimizerView optimizer;
  TimeHistoryView time_history;
  StatusView status;
  HistoryView history;
  PromptView prompt;
  ConfirmView confirm;
  bool help_visible = false;
  LogView log;
  StudyView study;
  CompactMain compact_main = CompactMain::kCharts;
  CompactSide compact_side = CompactSide::kConstraints;
  DisplayCaps display;
  int tick = 0;  ///< animation phase of the busy indicator
};

}  // namespace rotorhq::ui
