// The study view (T): a design-space map (a constraint's margin over two inputs, coloured by Level,
// the g = 0 contour in Braille dots, the current design), or a Monte Carlo histogram, and the inputs
// ranked by influence.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "ui/panels/panels.hpp"
#include "ui/render/braille.hpp"

namespace rotorhq::ui {

namespace {

// The value and level of the map at (u, v) in [0, 1]^2: a grid's cell, or the nearest scattered
// point (in the map's normalized coordinates).
const StudyMapPoint* NearestPoint(const StudyView& s, double u, double v) {
  const StudyMapPoint* best = nullptr;
  double best_d = std::numeric_limits<double>::infinity();
  const double sx = s.x1 - s.x0, sy = s.y1 - s.y0;
  for (const StudyMapPoint& p : s.points) {
    const double du = (p.x - s.x0) / sx - u, dv = (p.y - s.y0) / sy - v;
    const double d = du * du + dv * dv;
    if (d < best_d) {
      best_d = d;
      best = &p;
    }
  }
  return best;
}

// The map's value at (u, v): bilinear between a grid's nodes, the nearest point otherwise.
double ValueAt(const StudyView& s, double u, double v) {
  if (s.nx >= 2 && s.ny >= 2 && static_cast<int>(s.points.size()) == s.nx * s.ny) {
    const double fx = std::clamp(u, 0.0, 1.0) * (s.nx - 1), fy = std::clamp(v, 0.0, 1.0) * (s.ny - 1);
    const int i = std::min(static_cast<int>(fx), s.nx - 2), j = std::min(static_cast<int>(fy), s.ny - 2);
    const double a = fx - i, b = fy - j;
    // Points are row-major with y fastest (the grid's last variable).
    auto at = [&](int ii, int jj) { return s.points[static_cast<std::size_t>(ii * s.ny + jj)].value; };
    return (1 - a) * (1 - b) * at(i, j) + a * (1 - b) * at(i + 1, j) + (1 - a) * b * at(i, j + 1) +
           a * b * at(i + 1, j + 1);
  }
  const StudyMapPoint* p = NearestPoint(s, u, v);
  return p ? p->value : std::numeric_limits<double>::quiet_NaN();
}

void DrawMap(const StudyView& s, CellView v, const Theme& th, const Glyphs& gl, bool color) {
  // Axis labels: y at the top left, x below; plot inside.
  const int left = 9, bottom = 2;
  if (v.width() < left + 10 || v.height() < bottom + 4) return;
  const int w = v.width() - left, h = v.height() - bottom - 1;
  v.Text(0, 0, s.y_label, th.axis_name, v.width());
  CellView plot = v.Sub({left, 1, w, h});
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const StudyMapPoint& p : s.points) {
    if (!std::isfinite(p.value)) continue;
    lo = std::min(lo, p.value);
    hi = std::max(hi, p.value);
  }
  for (int r = 0; r < h; ++r) {
    for (int c = 0; c < w; ++c) {
      const double u = (c + 0.5) / w, vv = 1.0 - (r + 0.5) / h;
      const StudyMapPoint* p = nullptr;
      if (s.nx >= 2 && s.ny >= 2 && static_cast<int>(s.points.size()) == s.nx * s.ny) {
        const int i = std::clamp(static_cast<int>(std::lround(u * (s.nx - 1))), 0, s.nx - 1);
        const int j = std::clamp(static_cast<int>(std::lround(vv * (s.ny - 1))), 0, s.ny - 1);
        p = &s.points[static_cast<std::size_t>(i * s.ny + j)];
      } else {
        p = NearestPoint(s, u, vv);
      }
      if (!p) continue;
      if (s.objective) {
        // The objective has no Levels and no boundary: a shade from its lowest to its highest.
        if (!std::isfinite(p->value)) {
          plot.Set(c, r, U'?', th.unknown);
          continue;
        }
        static constexpr char32_t kShades[] = {U' ', U'░', U'▒', U'▓', U'█'};
        static constexpr char kAsciiShades[] = {' ', '.', ':', '*', '#'};
        const double f = hi > lo ? (p->value - lo) / (hi - lo) : 0.0;
        const int k = std::clamp(static_cast<int>(f * 5), 0, 4);
        plot.Set(c, r, plot.unicode() ? kShades[k] : static_cast<char32_t>(kAsciiShades[k]), th.normal);
        continue;
      }
      const int level = std::isfinite(p->value) ? (p->level ? p->level : (p->value <= 0 ? 1 : 3)) : 0;
      if (color) {
        plot.SetBackground(c, r, level ? th.region_bg[level] : Color::kDefault);
        if (!level) plot.Set(c, r, U'?', th.unknown);
      } else {
        plot.Set(c, r, level == 0 ? U'?' : level == 1 ? U' ' : level == 2 ? U'.' : U':', th.dim);
      }
    }
  }
  // The g = 0 contour: a dot where g changes sign towards a neighbouring dot (none for the
  // objective, which has no boundary).
  BrailleCanvas canvas(s.objective ? 0 : w, s.objective ? 0 : h);
  const int dw = canvas.dot_width(), dh = canvas.dot_height();
  std::vector<double> g(static_cast<std::size_t>(dw * dh));
  for (int py = 0; py < dh; ++py) {
    for (int px = 0; px < dw; ++px) {
      g[static_cast<std::size_t>(py * dw + px)] = ValueAt(s, (px + 0.5) / dw, 1.0 - (py + 0.5) / dh);
    }
  }
  for (int py = 0; py < dh; ++py) {
    for (int px = 0; px < dw; ++px) {
      const double a = g[static_cast<std::size_t>(py * dw + px)];
      if (!std::isfinite(a) || a > 0) continue;
      bool edge = false;
      for (auto [dx, dy] : {std::pair{1, 0}, {-1, 0}, {0, 1}, {0, -1}}) {
        const int qx = px + dx, qy = py + dy;
        if (qx < 0 || qy < 0 || qx >= dw || qy >= dh) continue;
        const double b = g[static_cast<std::size_t>(qy * dw + qx)];
        edge = edge || (std::isfinite(b) && b > 0);
      }
      if (edge) canvas.Set(px, py, th.boundary1, 1);
    }
  }
  canvas.Draw(plot, 0, 0, kBold);
  if (s.current) {
    const double u = (s.current->first - s.x0) / (s.x1 - s.x0);
    const double vv = (s.current->second - s.y0) / (s.y1 - s.y0);
    const int c = std::clamp(static_cast<int>(u * w), 0, w - 1);
    const int r = std::clamp(static_cast<int>((1.0 - vv) * h), 0, h - 1);
    plot.Set(c, r, gl.point, th.point.With(kBold));
  }
  // Ticks: the ends of each axis.
  v.Text(0, 1, FormatShort(s.y1, 4), th.tick, left - 1);
  v.Text(0, h, FormatShort(s.y0, 4), th.tick, left - 1);
  v.Text(left, h + 1, FormatShort(s.x0, 4), th.tick);
  v.TextRight(v.width(), h + 1, FormatShort(s.x1, 4), th.tick);
  v.TextCentered(left, w, h + 2 <= v.height() - 1 ? h + 2 : h + 1, s.x_label, th.axis_name);
}

void DrawHistogram(const StudyView& s, CellView v, const Theme& th, const Glyphs& gl) {
  if (s.values.empty() || v.width() < 20 || v.height() < 5) return;
  const auto [lo_it, hi_it] = std::minmax_element(s.values.begin(), s.values.end());
  double lo = std::min(*lo_it, 0.0), hi = std::max(*hi_it, 0.0);
  if (!(hi > lo)) hi = lo + 1;
  const int bins = std::max(5, v.width() - 2);
  std::vector<int> count(static_cast<std::size_t>(bins), 0);
  for (double x : s.values) {
    const int b = std::clamp(static_cast<int>((x - lo) / (hi - lo) * bins), 0, bins - 1);
    ++count[static_cast<std::size_t>(b)];
  }
  const int top = *std::max_element(count.begin(), count.end());
  const int h = v.height() - 2;
  const int zero = std::clamp(static_cast<int>((0.0 - lo) / (hi - lo) * bins), 0, bins - 1);
  for (int b = 0; b < bins; ++b) {
    const double frac = top ? static_cast<double>(count[static_cast<std::size_t>(b)]) / top : 0.0;
    const int eighths = static_cast<int>(std::lround(frac * h * 8));
    const Style st = b >= zero && lo + (b + 0.5) * (hi - lo) / bins > 0 ? th.violated : th.satisfied;
    for (int r = 0; r < h; ++r) {
      const int fill = std::clamp(eighths - r * 8, 0, 8);
      if (fill == 0) break;
      v.Set(1 + b, h - 1 - r, fill == 8 ? gl.spark[7] : gl.spark[fill - 1], st);
    }
  }
  for (int r = 0; r < h; ++r) {
    if (!v.Get(1 + zero, r) || v.Get(1 + zero, r)->ch == U' ') v.Set(1 + zero, r, gl.v, th.label);
  }
  const std::string lo_text = FormatShort(lo, 4), hi_text = FormatShort(hi, 4);
  v.Text(1, h, lo_text, th.tick);
  v.TextRight(v.width(), h, hi_text, th.tick);
  // "0" under the zero column, where it does not run into the ends' labels.
  const int zx = 1 + zero;
  if (zx > static_cast<int>(lo_text.size()) + 1 && zx < v.width() - static_cast<int>(hi_text.size()) - 1)
    v.Text(zx, h, "0", th.label);
  v.TextCentered(0, v.width(), h + 1,
                 fmt::format("{} points; g > 0 (right of the line at 0) violates it",
                             s.values.size()),
                 th.axis_name);
}

}  // namespace

void DrawStudyOverlay(const Snapshot& snap, CellView view) {
  const StudyView& s = snap.study;
  const Theme& th = ThemeFor(snap.display.color);
  const Glyphs& gl = GlyphsFor(snap.display.unicode);
  view.Fill(view.local(), U' ', th.normal);
  const int W = view.width(), H = view.height();
  if (W < 20 || H < 6) return;
  // Frame.
  for (int x = 1; x < W - 1; ++x) {
    view.Set(x, 0, gl.h, th.border);
    view.Set(x, H - 1, gl.h, th.border);
  }
  for (int y = 1; y < H - 1; ++y) {
    view.Set(0, y, gl.v, th.border);
    view.Set(W - 1, y, gl.v, th.border);
  }
  view.Set(0, 0, gl.tl, th.border);
  view.Set(W - 1, 0, gl.tr, th.border);
  view.Set(0, H - 1, gl.bl, th.border);
  view.Set(W - 1, H - 1, gl.br, th.border);
  view.Text(2, 0, Disp(" " + (s.title.empty() ? std::string("Studies") : s.title) + " ", snap.display.unicode),
            th.title, W - 4);
  const std::string keys = "Tab study  c/C constraint  r run/resume  x stop  T/Esc close";
  view.TextRight(W - 2, H - 1, Disp(" " + keys + " ", snap.display.unicode), th.key);
  CellView in = view.Sub({2, 1, W - 4, H - 2});
  int y = 0;
  if (!s.progress.empty()) view.Text(2, 1, Disp(s.progress, snap.display.unicode), th.busy, W - 4), ++y;
  if (!s.empty_note.empty()) {
    for (const std::string& part : WrapWords(Disp(s.empty_note, snap.display.unicode), in.width()))
      in.Text(0, ++y, part, th.info, in.width());
    return;
  }
  for (const std::string& part : WrapWords(Disp(s.quantity, snap.display.unicode), in.width()))
    in.Text(0, y++, part, th.label.With(kBold), in.width());
  // Right column: facts and the ranking; the plot on the left.
  const int side = std::min(40, std::max(24, in.width() / 3));
  const int plot_w = in.width() - side - 1;
  CellView facts = in.Sub({plot_w + 1, y, side, in.height() - y});
  int fy = 0;
  for (const std::string& line : s.lines) {
    for (const std::string& part : WrapWords(Disp(line, snap.display.unicode), side)) {
      if (fy >= facts.height()) break;
      facts.Text(0, fy++, part, th.normal, side);
    }
  }
  if (!s.ranking.empty() && fy + 2 < facts.height()) {
    facts.Text(0, ++fy, "influence (std. coefficient)", th.label);
    ++fy;
    for (const auto& [name, c] : s.ranking) {
      if (fy >= facts.height()) break;
      facts.Text(0, fy, Disp(name, snap.display.unicode), th.normal, 12);
      const int bar = static_cast<int>(std::lround(std::min(1.0, std::abs(c)) * (side - 21)));
      for (int k = 0; k < bar; ++k) facts.Set(13 + k, fy, gl.gauge_fill, c > 0 ? th.violated : th.satisfied);
      facts.TextRight(side, fy, fmt::format("{:+.2f}", c), th.normal);
      ++fy;
    }
  }
  if (s.map && s.objective && fy + 2 < facts.height()) {
    ++fy;
    facts.Text(0, fy++, Disp("shade: low ░▒▓█ high", snap.display.unicode), th.label, side);
  } else if (s.map && fy + 4 < facts.height()) {
    ++fy;
    int x = 0;
    for (int level = 1; level <= 3; ++level) {
      Style st = th.label;
      if (snap.display.color) st.fg = th.region_bg[level];
      const char32_t fill = !snap.display.color ? (level == 1 ? U' ' : level == 2 ? U'.' : U':')
                            : snap.display.unicode ? U'■'
                                                   : U'#';
      facts.Set(x, fy, fill, st);
      facts.Text(x + 2, fy, fmt::format("Level {}", level), th.label);
      x += 11;
    }
    ++fy;
    std::string legend;
    AppendUtf8(legend, snap.display.unicode ? U'⠿' : ':');
    legend += " g = 0   ";
    AppendUtf8(legend, gl.point);
    legend += " design";
    facts.Text(0, fy++, legend, th.label, side);
    if (fy < facts.height()) facts.Text(0, fy++, "no Level: L1 if met, L3 if not", th.dim, side);
  }
  CellView plot = in.Sub({0, y, plot_w, in.height() - y});
  if (s.map) DrawMap(s, plot, th, gl, snap.display.color);
  if (s.histogram) DrawHistogram(s, plot, th, gl);
}

}  // namespace rotorhq::ui
