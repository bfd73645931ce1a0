#include "ui/render/braille.hpp"

#include <cmath>

namespace rotorhq::ui {
namespace {

// Dot (dx, dy) of a cell -> bit of U+2800: columns 0/1, rows 0..3.
constexpr std::uint8_t kDotBit[4][2] = {{0x01, 0x08}, {0x02, 0x10}, {0x04, 0x20}, {0x40, 0x80}};

}  // namespace

BrailleCanvas::BrailleCanvas(int cols, int rows)
    : cols_(std::max(0, cols)),
      rows_(std::max(0, rows)),
      cells_(static_cast<std::size_t>(cols_) * static_cast<std::size_t>(rows_)) {}

void BrailleCanvas::Set(int px, int py, Color color, int layer) {
  if (px < 0 || py < 0 || px >= dot_width() || py >= dot_height()) return;
  DotCell& c = cells_[static_cast<std::size_t>((py / 4) * cols_ + px / 2)];
  c.bits |= kDotBit[py % 4][px % 2];
  if (layer >= c.layer) {
    c.layer = layer;
    c.color = color;
  }
}

void BrailleCanvas::Line(double x0, double y0, double x1, double y1, Color color, int layer,
                         int dash) {
  DashState state;
  Segment(x0, y0, x1, y1, color, layer, dash, state);
}

void BrailleCanvas::Polyline(const std::vector<std::pair<double, double>>& points, Color color,
                             int layer, int dash) {
  DashState state;
  for (std::size_t i = 1; i < points.size(); ++i) {
    Segment(points[i - 1].first, points[i - 1].second, points[i].first, points[i].second, color,
            layer, dash, state);
  }
}

void BrailleCanvas::Segment(double x0, double y0, double x1, double y1, Color color, int layer,
                            int dash, DashState& state) {
  if (!std::isfinite(x0) || !std::isfinite(y0) || !std::isfinite(x1) || !std::isfinite(y1)) return;
  // Clip grossly outside coordinates so the step count stays bounded.
  const double lim = 4.0 * (dot_width() + dot_height()) + 16.0;
  auto clampd = [lim](double v) { return std::clamp(v, -lim, lim); };
  x0 = clampd(x0);
  y0 = clampd(y0);
  x1 = clampd(x1);
  y1 = clampd(y1);
  const double dx = x1 - x0, dy = y1 - y0;
  const int steps = std::max(1, static_cast<int>(std::ceil(std::max(std::abs(dx), std::abs(dy)))));
  int& last_x = state.last_x;
  int& last_y = state.last_y;
  int& count = state.count;
  for (int i = 0; i <= steps; ++i) {
    const double t = static_cast<double>(i) / steps;
    const int px = static_cast<int>(std::lround(x0 + t * dx));
    const int py = static_cast<int>(std::lround(y0 + t * dy));
    if (px == last_x && py == last_y) continue;
    last_x = px;
    last_y = py;
    const bool on = dash <= 0 || (count / dash) % 2 == 0;
    ++count;
    if (on) Set(px, py, color, layer);
  }
}

bool BrailleCanvas::Any(int col, int row) const { return Bits(col, row) != 0; }

std::uint8_t BrailleCanvas::Bits(int col, int row) const {
  if (col < 0 || row < 0 || col >= cols_ || row >= rows_) return 0;
  return cells_[static_cast<std::size_t>(row * cols_ + col)].bits;
}

void BrailleCanvas::Draw(CellView& view, int x, int y, std::uint8_t attrs) const {
  for (int r = 0; r < rows_; ++r)
    for (int c = 0; c < cols_; ++c) {
      const DotCell& d = cells_[static_cast<std::size_t>(r * cols_ + c)];
      if (!d.bits) continue;
      const Cell* under = view.Get(x + c, y + r);
      const Color bg = under ? under->style.bg : Color::kDefault;
      view.Set(x + c, y + r, static_cast<char32_t>(0x2800 + d.bits), Style{d.color, bg, attrs});
    }
}

int PlotMapping::Col(double x) const {
  return static_cast<int>(std::floor((std::lround(Px(x))) / 2.0));
}
int PlotMapping::Row(double y) const {
  return static_cast<int>(std::floor((std::lround(Py(y))) / 4.0));
}

double NiceStep(double lo, double hi, int max_ticks) {
  const double span = hi - lo;
  if (!(span > 0) || !std::isfinite(span) || max_ticks < 2) return span > 0 ? span : 1.0;
  const double raw = span / (max_ticks - 1);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 2.5, 5.0, 10.0}) {
    if (m * mag >= raw * (1 - 1e-9)) return m * mag;
  }
  return 10 * mag;
}

std::vector<double> NiceTicks(double lo, double hi, int max_ticks) {
  std::vector<double> ticks;
  if (!(hi > lo) || !std::isfinite(lo) || !std::isfinite(hi)) return ticks;
  const double step = NiceStep(lo, hi, max_ticks);
  const double first = std::ceil(lo / step - 1e-9) * step;
  for (double v = first; v <= hi + step * 1e-9 && ticks.size() < 64; v += step) {
    ticks.push_back(std::abs(v) < step * 1e-9 ? 0.0 : v);
  }
  return ticks;
}

}  // namespace rotorhq::ui
