#pragma once
/// \file
/// A small dependency-free SVG writer for the paper reproductions: line and scatter plots with
/// axes, "nice" ticks (linear or log10), axis labels with units, a legend, shaded regions (e.g. the
/// +-20 % and
/// +-50 % sectors about the diagonal of the paper's Fig. 2) and several panels per figure.
///
/// Everything is in data coordinates; the writer maps them to the panel and clips series and
/// regions to the plot area. Non-finite points are skipped (a line is broken there). The output is
/// a complete, well-formed SVG 1.1 document (text is XML-escaped).

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace rotorhq::cli::svg {

/// One axis of a panel. The range is the series' extent with a margin unless fixed.
struct Axis {
  std::string label;          ///< quantity and unit, e.g. "Δφ_min (deg)"
  bool log = false;           ///< log10 axis (non-positive values are skipped)
  std::optional<double> min;  ///< fixed lower end
  std::optional<double> max;  ///< fixed upper end
  bool include_zero = false;  ///< widen the automatic range to contain 0
};

enum class Marker { kNone, kCircle, kSquare, kTriangle, kDiamond, kCross, kPlus };

/// A set of points drawn as a polyline, markers, or both.
struct Series {
  std::string label;  ///< legend entry (none when empty)
  std::vector<double> x, y;
  std::string color = "#1f77b4";
  bool line = true;
  bool dashed = false;
  double line_width = 1.5;
  Marker marker = Marker::kNone;
  double marker_size = 4.0;  ///< half-width in pixels
  bool filled = true;        ///< filled or hollow markers
};

/// A shaded polygon in data coordinates (clipped to the plot area).
struct Region {
  std::string label;  ///< legend entry (none when empty)
  std::vector<double> x, y;
  std::string fill = "#cccccc";
  double opacity = 0.35;
};

/// A text note placed at a data point.
struct Note {
  double x = 0, y = 0;
  std::string text;
};

/// One panel: axes, regions (drawn first), series, notes.
struct Plot {
  std::string title;
  Axis x, y;
  std::vector<Region> regions;
  std::vector<Series> series;
  std::vector<Note> notes;
  bool legend = true;
  bool equal_ranges = false;  ///< use one range for both axes (for diagonal comparisons)
  bool zero_lines = false;    ///< draw the lines x = 0 and y = 0 when they are in range
  /// Legend right of the plot area (default) or inside its top-left corner on a white box (for
  /// square diagonal comparisons, whose top-left corner is empty).
  bool legend_inside = false;
};

/// A figure: panels laid out in `columns` columns under an overall title and caption.
struct Figure {
  std::string title;
  std::string caption;  ///< one line under the title (e.g. what was computed and how)
  std::vector<Plot> panels;
  int columns = 1;
  double panel_width = 480;
  double panel_height = 360;
  /// Prefix of the element ids (clip paths, panels): figures inlined in one HTML page need distinct
  /// ones.
  std::string id_prefix;
};

/// The SVG document of a figure.
std::string Render(const Figure& figure);

/// Escapes &, <, >, " and ' for XML text and attribute values.
std::string Escape(std::string_view text);

/// About `target` round tick values (1, 2, 2.5, 5 x 10^k steps) covering [lo, hi]; for a log axis
/// the decades (and 2, 5 within them when there are few decades). Precondition: lo < hi (lo > 0 for
/// log).
std::vector<double> Ticks(double lo, double hi, bool log, int target = 6);

/// A tick label without trailing zeros ("0.5", "20", "1e-05").
std::string FormatTick(double value, double step);

/// A palette colour for series i (cycles).
std::string Color(int i);
/// A marker for series i (cycles).
Marker MarkerFor(int i);

}  // namespace rotorhq::cli::svg
