#pragma once
/// \file
/// The design-review report: one self-contained HTML page (inline CSS and SVG, no script, nothing
/// fetched) that shows what the workbench shows for a session — the design, every ADS-33 chart with
/// its Level regions, trail and perpendicular, the constraints, the optimization history, the roll
/// and pitch manoeuvres (full model and the chosen low-order model), the modes and the session's
/// studies — printable to PDF with a page break before each section.
///
/// Every number a script may want to check is carried at full precision (shortest round-trip
/// decimal) in data- attributes named as in `eval --json`; the text shows it rounded.

#include <string>
#include <vector>

#include "core/analysis/modes.hpp"
#include "core/optimize/settings.hpp"
#include "src/report.hpp"
#include "ui/render/snapshot.hpp"

namespace rotorhq::cli {

/// Where a chart's boundary data come from (one row of the provenance table).
struct ReportSpecSource {
  std::string chart_id;
  std::string title;
  std::string grade;  ///< "A", "B", "C" (the worst of its boundaries)
  bool provisional = false;
  std::string source;  ///< the chart's and its boundaries' source notes
};

/// One study of the session: its picture, or why there is none.
struct ReportStudy {
  std::string name;
  std::string kind;                ///< "grid", "lhs", "montecarlo", "multistart"
  std::string csv;                 ///< the CSV's path as the session names it
  std::vector<std::string> facts;  ///< the study view's lines (points, failures, probabilities)
  std::string svg;                 ///< inline SVG (no XML declaration); empty when `note` says why
  std::string note;
};

struct ReportInput {
  std::string title;             ///< the session's name (or the case)
  std::string case_label;        ///< "built-in bo105-hover" or the session file
  std::string version;           ///< rotorhq version
  std::string generated;         ///< ISO 8601 UTC time the report was made
  std::string spec_file;         ///< the session's custom spec file, "" for the built-in data
  ui::Snapshot snapshot;         ///< design rows, charts (with the trail), constraints, summary
  std::string gradient_methods;  ///< "roll tf3, pitch tf3 (slsqp)"
  ui::TimeHistoryView roll, pitch;
  std::string overlay_note;  ///< why the low-order curves are missing, "" when present
  ModeSet modes;
  std::vector<IterationRecord> history;
  std::vector<ReportStudy> studies;
  std::vector<ReportSpecSource> spec;
  Json evaluation;           ///< EvaluationToJson of the design (embedded as a JSON data block)
  std::string trim_summary;  ///< one line: the trim's status and controls
  /// The constraint of each chart of the snapshot (ProblemChart::constraint), in its order.
  std::vector<std::string> chart_constraints;
};

/// The whole HTML document.
std::string RenderReportHtml(const ReportInput& in);

/// The page's fixed beginning (up to "rotorhq" in its generator tag): every report starts with
/// these bytes.
std::string_view ReportHead();

/// The SVG of one ADS-33 chart (report_chart_svg.cpp): Level 1, 2 and 3 regions (colour and a
/// label in each), the boundaries, the Level 1 boundary the design margin moved, the trail, the
/// design's point (a symbol per Level) and the perpendicular to its foot on the Level 1 boundary.
/// The axes cover the chart's drawn range widened to hold every point shown. `id` prefixes the
/// element ids. The plot area is the element of class "plot-area"; the point is of class
/// "hq-point" and carries data-x / data-y (display units), data-level and data-g.
std::string ChartSvg(const ui::ChartView& chart, const std::string& id);

struct Case;

/// Everything the report shows of case `c` (its design evaluated, the chart trail completed by
/// evaluating the history entries the session has no chart points for), made at `generated`.
/// `progress` prints what takes time on stderr. Throws UsageError for a design or problem the model
/// cannot take.
ReportInput GatherReport(const Case& c, const std::string& generated, bool progress);

/// Writes the report of `c` to `out` atomically. Refuses (UsageError, one sentence) to replace the
/// session file, a folder or anything not a regular file, or an existing file that is not a rotorhq
/// report (unless `force`). Returns why the design could not be evaluated ("" when it was: the
/// report is written either way and says so).
std::string WriteReport(const Case& c, const std::string& out, bool force, bool progress);

/// An SVG document (svg::Render, StudySvg) for inlining in the page: without its XML declaration,
/// `attributes` added to the <svg> element.
std::string InlineSvg(std::string svg_document, const std::string& attributes);

/// A double at full precision (the shortest decimal that reads back to it), "" for NaN / inf
/// (so an attribute says "no value" rather than a wrong number).
std::string Exact(double value);

}  // namespace rotorhq::cli
