#pragma once
/// \file
/// A Braille dot canvas: every character cell holds 2 x 4 dots (U+2800 + dot bits), so a plot of
/// w x h cells has 2w x 4h dots. A cell takes the colour of the highest layer drawn into it. In an
/// ASCII buffer the cells fall back to ' . : (CellBuffer transliterates them), which keeps plots
/// readable.

#include <climits>
#include <cstdint>
#include <utility>
#include <vector>

#include "ui/render/cell_buffer.hpp"

namespace rotorhq::ui {

class BrailleCanvas {
 public:
  BrailleCanvas(int cols, int rows);

  int cols() const { return cols_; }
  int rows() const { return rows_; }
  int dot_width() const { return cols_ * 2; }
  int dot_height() const { return rows_ * 4; }

  /// Sets the dot (px, py), py = 0 at the top; ignored outside. The cell's colour becomes `color`
  /// when `layer` is at least the cell's current layer.
  void Set(int px, int py, Color color, int layer = 0);
  /// A straight line between two dot positions (rounded to dots). `dash` > 0 draws `dash` dots on,
  /// `dash` off; 0 is solid.
  void Line(double x0, double y0, double x1, double y1, Color color, int layer = 0, int dash = 0);
  /// Lines through `points` (dot positions, x then y), the dash pattern running on across the
  /// vertices (so that a dense curve is dashed, not restarted solid at each of its points).
  void Polyline(const std::vector<std::pair<double, double>>& points, Color color, int layer,
                int dash);
  /// Whether any dot of cell (col, row) is set.
  bool Any(int col, int row) const;
  /// The dot bits of cell (col, row) (bit layout of U+2800).
  std::uint8_t Bits(int col, int row) const;
  /// Writes every non-empty cell into `view` at (x + col, y + row) with `attrs`, keeping the
  /// background already there. Empty cells are left untouched.
  void Draw(CellView& view, int x, int y, std::uint8_t attrs = kNone) const;

 private:
  // Where a dashed line is: the dots drawn or skipped so far and the last one (a vertex shared by
  // two segments counts once).
  struct DashState {
    int count = 0;
    int last_x = INT32_MIN, last_y = INT32_MIN;
  };
  // Line's body, the dash state carried from one segment to the next.
  void Segment(double x0, double y0, double x1, double y1, Color color, int layer, int dash,
               DashState& state);
  struct DotCell {
    std::uint8_t bits = 0;
    Color color = Color::kDefault;
    int layer = -1;
  };
  int cols_, rows_;
  std::vector<DotCell> cells_;
};

/// A linear map from data coordinates to the dots of a canvas: x0..x1 across, y0..y1 upwards.
struct PlotMapping {
  double x0 = 0, x1 = 1, y0 = 0, y1 = 1;
  int dot_w = 2, dot_h = 4;
  double Px(double x) const { return (x - x0) / (x1 - x0) * (dot_w - 1); }
  double Py(double y) const { return (y1 - y) / (y1 - y0) * (dot_h - 1); }
  /// Cell column / row containing the data point (may be outside the plot).
  int Col(double x) const;
  int Row(double y) const;
  /// Data coordinates of the centre of cell (col, row).
  double CellX(int col) const { return x0 + (col * 2 + 0.5) / (dot_w - 1) * (x1 - x0); }
  double CellY(int row) const { return y1 - (row * 4 + 1.5) / (dot_h - 1) * (y1 - y0); }
};

/// About `max_ticks` round tick values (1, 2, 5 x 10^k steps) covering [lo, hi].
std::vector<double> NiceTicks(double lo, double hi, int max_ticks);
/// The tick step NiceTicks uses.
double NiceStep(double lo, double hi, int max_ticks);

}  // namespace rotorhq::ui
