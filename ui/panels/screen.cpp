#include "ui/panels/screen.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "ui/panels/panels.hpp"
#include "ui/render/format.hpp"

namespace rotorhq::ui {

Layout ComputeLayout(const Snapshot& s, int w, int h) {
  Layout L;
  L.header = {0, 0, w, std::min(h, 1)};
  L.status = {0, std::max(0, h - 1), w, h >= 2 ? 1 : 0};
  if (w < kMinWidth || h < kMinHeight) {
    L.too_small = true;
    return L;
  }
  const Rect body{0, 1, w, h - 2};
  const int n_design = static_cast<int>(s.design.size());
  const int n_constraints = static_cast<int>(s.constraints.size());
  L.compact = w < 120 || h < 36;
  if (L.compact) {
    L.frame = Frame::kRule;
    // Design: rule, column header, one row per variable; the lower panes get whatever is left, at
    // least 8.
    const int design_h = std::clamp(n_design + 2, 3, std::max(3, body.h - 8));
    Rect lower;
    SplitRows(body, design_h, L.design, lower);
    const int side_w = std::clamp(w * 9 / 20, 34, 46);
    Rect main, side;
    SplitColumns(lower, lower.w - side_w - 1, main, side);
    L.separator = {main.right(), lower.y, 1, lower.h};
    side = side.DropLeft(1);
    if (s.compact_main == CompactMain::kCharts)
      L.charts = main;
    else
      L.time_history = main;
    if (s.compact_side == CompactSide::kConstraints)
      L.constraints = side;
    else
      L.optimizer = side;
    return L;
  }
  L.frame = Frame::kBox;
  const int left_w = std::clamp(w / 2, 72, 96);
  Rect left, right;
  SplitColumns(body, left_w, left, right);
  const int design_h = n_design + 3;  // box, header, rows
  Rect rest_left, rest_right;
  SplitRows(left, design_h, L.design, rest_left);
  SplitRows(right, design_h, L.optimizer, rest_right);
  L.charts = rest_right;
  // The constraints get a row for each (a long list leaves the time history eight rows, where its
  // channels still have a strip each); the panel's summary line, which the header repeats, gives
  // way to its last row.
  const int th_h = std::max(8, rest_left.h - (n_constraints + 4));
  SplitRows(rest_left, rest_left.h - th_h, L.constraints, L.time_history);
  return L;
}

namespace {

// The layout of `s` on a w x h terminal with its compact panes switched to `main` and `side`.
Layout LayoutShowing(const Snapshot& s, int width, int height, CompactMain main, CompactSide side) {
  Snapshot shown = s;
  shown.compact_main = main;
  shown.compact_side = side;
  return ComputeLayout(shown, width, height);
}

}  // namespace

bool ChartGridFitsScreen(const Snapshot& s, int width, int height) {
  const Layout L = LayoutShowing(s, width, height, CompactMain::kCharts, s.compact_side);
  if (L.too_small || L.charts.empty()) return false;
  return ChartGridFits({L.charts.w, L.charts.h}, L.frame, static_cast<int>(s.charts.size()));
}

ChartPage ChartPageOnScreen(const Snapshot& s, int width, int height) {
  const Layout L = LayoutShowing(s, width, height, CompactMain::kCharts, s.compact_side);
  if (L.too_small || L.charts.empty()) return {};
  return ChartPageOf(s, {L.charts.w, L.charts.h}, L.frame);
}

int ConstraintPagesOnScreen(const Snapshot& s, int width, int height) {
  const Layout L = LayoutShowing(s, width, height, s.compact_main, CompactSide::kConstraints);
  if (L.too_small || L.constraints.empty()) return 1;
  return ConstraintPageCount(s, {L.constraints.w, L.constraints.h}, L.frame);
}

CellBuffer Render(const Snapshot& s, int width, int height) {
  CellBuffer frame(width, height, s.display.unicode);
  const Layout L = ComputeLayout(s, width, height);
  DrawHeader(s, CellView(frame, L.header));
  if (L.too_small) {
    const Theme& th = ThemeFor(s.display.color);
    CellView v(frame, {0, 1, width, std::max(0, height - 2)});
    v.TextCentered(0, width, v.height() / 2,
                   Disp(fmt::format("rotorhq needs at least {}×{} (this terminal is {}×{})",
                                    kMinWidth, kMinHeight, width, height),
                        s.display.unicode),
                   th.warning);
  } else {
    if (!L.design.empty()) DrawDesignPanel(s, CellView(frame, L.design), L.frame);
    if (!L.charts.empty()) DrawChartArea(s, CellView(frame, L.charts), L.frame);
    if (!L.time_history.empty()) DrawTimeHistoryPanel(s, CellView(frame, L.time_history), L.frame);
    if (!L.constraints.empty()) DrawConstraintsPanel(s, CellView(frame, L.constraints), L.frame);
    if (!L.optimizer.empty()) DrawOptimizerPanel(s, CellView(frame, L.optimizer), L.frame);
    if (!L.separator.empty()) {
      const Theme& th = ThemeFor(s.display.color);
      const Glyphs& gl = GlyphsFor(s.display.unicode);
      CellView sep(frame, L.separator);
      sep.Set(0, 0, gl.tee_down, th.border);
      for (int y = 1; y < sep.height(); ++y) sep.Set(0, y, gl.v, th.border);
    }
  }
  const bool charts_paged =
      !L.charts.empty() && ChartPageOf(s, {L.charts.w, L.charts.h}, L.frame).paged();
  DrawStatusLine(s, CellView(frame, L.status), charts_paged);
  const CellView above_status(frame, {0, 0, width, std::max(0, height - 1)});
  if (s.study.visible) DrawStudyOverlay(s, above_status);
  if (s.log.visible) DrawLogOverlay(s, above_status);
  if (s.confirm.active &&
      TextWidth(Disp(fmt::format(" {}  {}", s.confirm.question, s.confirm.choices),
                     s.display.unicode)) > width)
    DrawConfirmOverlay(s, above_status);
  if (s.help_visible) DrawHelpOverlay(s, CellView(frame, frame.bounds()));
  return frame;
}

std::string_view ToString(PanelId id) {
  switch (id) {
    case PanelId::kHeader:
      return "header";
    case PanelId::kDesign:
      return "design";
    case PanelId::kChartArea:
      return "chart-area";
    case PanelId::kChart:
      return "chart";
    case PanelId::kConstraints:
      return "constraints";
    case PanelId::kOptimizer:
      return "optimizer";
    case PanelId::kTimeHistory:
      return "time-history";
    case PanelId::kStatus:
      return "status";
    case PanelId::kHelp:
      return "help";
  }
  return "?";
}

CellBuffer RenderPanel(PanelId id, const Snapshot& s, Size size, Frame frame) {
  CellBuffer buf(size.w, size.h, s.display.unicode);
  CellView v(buf, buf.bounds());
  switch (id) {
    case PanelId::kHeader:
      DrawHeader(s, v);
      break;
    case PanelId::kDesign:
      DrawDesignPanel(s, v, frame);
      break;
    case PanelId::kChartArea:
      DrawChartArea(s, v, frame);
      break;
    case PanelId::kChart:
      if (s.focused_chart >= 0 && s.focused_chart < static_cast<int>(s.charts.size()))
        DrawChartPanel(s, s.charts[static_cast<std::size_t>(s.focused_chart)], v, frame, true);
      break;
    case PanelId::kConstraints:
      DrawConstraintsPanel(s, v, frame);
      break;
    case PanelId::kOptimizer:
      DrawOptimizerPanel(s, v, frame);
      break;
    case PanelId::kTimeHistory:
      DrawTimeHistoryPanel(s, v, frame);
      break;
    case PanelId::kStatus:
      DrawStatusLine(s, v);
      break;
    case PanelId::kHelp:
      DrawHelpOverlay(s, v);
      break;
  }
  return buf;
}

}  // namespace rotorhq::ui
