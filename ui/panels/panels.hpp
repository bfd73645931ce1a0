#pragma once
/// \file
/// The panels of the workbench. Each draws one part of a Snapshot into a clipped view of the frame
/// (btop's draw(snapshot, rect)): pure functions of their arguments, no state, no terminal.

#include "ui/render/cell_buffer.hpp"
#include "ui/render/format.hpp"
#include "ui/render/snapshot.hpp"
#include "ui/render/theme.hpp"

namespace rotorhq::ui {

/// The top line: program, session, modified mark, objective, feasibility, phase, optimizer state.
void DrawHeader(const Snapshot& s, CellView view);
/// Design variables: value, unit, bounds (with a position gauge), link, change since start, step,
/// and the coupled flap / lag frequencies beside k_beta and k_zeta.
void DrawDesignPanel(const Snapshot& s, CellView view, Frame frame);
/// One ADS-33 chart: Level 1/2/3 regions, boundaries, current point, trail, perpendicular to the
/// Level 1 boundary, axes with units, provisional mark, and a numeric read-out of the point.
/// How abbreviated a chart's title and read-out must at least be (indices into their forms, most
/// detailed first): the grid draws its charts alike.
struct ChartPanelForms {
  std::size_t title = 0;
  std::size_t readout = 0;
};
/// Where a chart stands among the snapshot's charts when the chart area pages them: its 1-based
/// number and the count, shown as a "chart 3/6" tag; total 0 when every chart is shown.
struct ChartPosition {
  int number = 0;
  int total = 0;
};
void DrawChartPanel(const Snapshot& s, const ChartView& chart, CellView view, Frame frame,
                    bool focused, ChartPanelForms forms = {}, ChartPosition position = {});
/// The grid `n_charts` charts are laid out in (w columns by h rows): 1x1, 2x1, 2x2 for three or
/// four, 3x2 for five or six.
Size ChartGridShape(int n_charts);
/// Whether `n_charts` charts fit a chart area of `area` as their grid (ChartGridShape): each with a
/// plot of at least six rows, its axis names and its whole read-out.
bool ChartGridFits(Size area, Frame frame, int n_charts);
/// The charts the chart area shows: all of them as their grid where it fits (ChartGridFits);
/// otherwise a page of as many as fit (one in the single layout), the page holding the focused
/// chart. Pages hold `per_page` charts each (the last one may hold fewer) in the grid of a full
/// page, so the charts keep their size from page to page.
struct ChartPage {
  int first = 0;     ///< index of the page's first chart
  int count = 0;     ///< charts on this page
  int per_page = 0;  ///< charts on a full page
  int total = 0;     ///< charts of the snapshot
  Size grid{1, 1};   ///< the grid a page lays its charts out in
  bool paged() const { return per_page < total; }
};
ChartPage ChartPageOf(const Snapshot& s, Size area, Frame frame);
/// The focused chart large, or the snapshot's charts as a grid, per s.chart_layout; where not all
/// of them fit, the page ChartPageOf chooses, each chart tagged with its number.
void DrawChartArea(const Snapshot& s, CellView view, Frame frame);
/// The column titles of a table, drawn left to right on row `y` from column `x`, one cell apart
/// (`x` is then where the next title goes).
struct ColumnTitles {
  CellView& view;
  int x = 0, y = 0;
  Style style;
  void operator()(const std::string& title, int width, bool right_aligned) {
    view.Text(x, y, right_aligned ? PadLeft(title, width) : PadRight(title, width), style);
    x += width + 1;
  }
};
/// The frame of a panel that shows the evaluated design: its title and the HISTORY and out-of-date
/// tags of the frame; returns the inside (empty when nothing fits). `tag_edge`, when given, is
/// where a further FrameTag goes.
Rect DrawDesignStateFrame(const Snapshot& s, CellView& view, Frame frame, std::string_view title,
                          int* tag_edge = nullptr);
/// Constraints: state symbol, name, physical value, margin (-g), level, gradient method ("check"
/// for a criterion reported only, its row dim); objective, feasibility and phase below. Where the
/// rows do not all fit, page 0 keeps the rows nearest to violation and pages 1 on list them all in
/// order (s.constraint_page), a last line saying which and how to page.
void DrawConstraintsPanel(const Snapshot& s, CellView view, Frame frame);
/// How many pages the constraint list has in a constraints panel of `size` (1 when every row fits).
int ConstraintPageCount(const Snapshot& s, Size size, Frame frame);
/// Optimizer: algorithm, gradient method, iteration, counts, objective-history sparkline, status.
void DrawOptimizerPanel(const Snapshot& s, CellView view, Frame frame);
/// Time history of the current manoeuvre: attitude, rate, swashplate; a second model overlaid.
void DrawTimeHistoryPanel(const Snapshot& s, CellView view, Frame frame);
/// The bottom line: prompt, question, or activity / out-of-date mark / last message, and the
/// main keys where they fit (with the keys that page the charts when `charts_paged`).
void DrawStatusLine(const Snapshot& s, CellView view, bool charts_paged = false);
/// The message log: every message with its time, whole (wrapped), newest at the bottom,
/// scrolled back by s.log.scroll lines.
void DrawLogOverlay(const Snapshot& s, CellView view);
/// A question too long for the status line, whole, in a box above it.
void DrawConfirmOverlay(const Snapshot& s, CellView view);
/// The study view (T) over the whole of `view` (ui/panels/study_panel.cpp).
void DrawStudyOverlay(const Snapshot& s, CellView view);
/// The help overlay (every key), centred over `view`.
void DrawHelpOverlay(const Snapshot& s, CellView view);

/// One line of the help overlay.
struct KeyHelp {
  const char* keys;
  const char* what;
};
/// Every key of the workbench, in the order the help overlay lists them.
const std::vector<KeyHelp>& KeyHelpTable();

}  // namespace rotorhq::ui
