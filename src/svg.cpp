#include "src/svg.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace rotorhq::cli::svg {

std::string Escape(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&apos;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string Color(int i) {
  static const std::array<const char*, 10> palette = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e",
                                                      "#9467bd", "#8c564b", "#e377c2", "#17becf",
                                                      "#7f7f7f", "#bcbd22"};
  return palette[static_cast<std::size_t>(i) % palette.size()];
}

Marker MarkerFor(int i) {
  static const std::array<Marker, 6> markers = {Marker::kCircle,   Marker::kSquare,
                                                Marker::kTriangle, Marker::kDiamond,
                                                Marker::kCross,    Marker::kPlus};
  return markers[static_cast<std::size_t>(i) % markers.size()];
}

std::vector<double> Ticks(double lo, double hi, bool log, int target) {
  std::vector<double> ticks;
  if (!(lo < hi) || !std::isfinite(lo) || !std::isfinite(hi)) return ticks;
  if (log) {
    if (lo <= 0) return ticks;
    const int d0 = static_cast<int>(std::floor(std::log10(lo) + 1e-9));
    const int d1 = static_cast<int>(std::ceil(std::log10(hi) - 1e-9));
    const bool minor = d1 - d0 <= 3;
    for (int d = d0; d <= d1; ++d) {
      for (double m : {1.0, 2.0, 5.0}) {
        if (m != 1.0 && !minor) continue;
        const double v = m * std::pow(10.0, d);
        if (v >= lo * (1 - 1e-9) && v <= hi * (1 + 1e-9)) ticks.push_back(v);
      }
    }
    return ticks;
  }
  const double raw = (hi - lo) / std::max(1, target);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  const double norm = raw / mag;
  const double step = (norm < 1.5    ? 1.0
                       : norm < 2.25 ? 2.0
                       : norm < 3.5  ? 2.5
                       : norm < 7.5  ? 5.0
                                     : 10.0) *
                      mag;
  const double first = std::ceil(lo / step - 1e-9) * step;
  for (double v = first; v <= hi + 1e-9 * step; v += step) {
    ticks.push_back(std::abs(v) < 1e-12 * step ? 0.0 : v);
    if (ticks.size() > 100) break;
  }
  return ticks;
}

std::string FormatTick(double value, double step) {
  if (value == 0.0) return "0";
  const double a = std::abs(value);
  if (a >= 1e5 || a < 1e-3) return fmt::format("{:.3g}", value);
  int decimals = 0;
  if (step > 0 && std::isfinite(step)) {
    decimals = std::max(0, static_cast<int>(std::ceil(-std::log10(step) - 1e-9)));
    // Steps like 0.25 or 2.5 need one more digit than their magnitude suggests.
    const double scaled = step * std::pow(10.0, decimals);
    if (std::abs(scaled - std::round(scaled)) > 1e-6) ++decimals;
  }
  std::string s = fmt::format("{:.{}f}", value, std::min(decimals, 8));
  if (s.find('.') != std::string::npos) {
    while (!s.empty() && s.back() == '0') s.pop_back();
    if (!s.empty() && s.back() == '.') s.pop_back();
  }
  return s;
}

namespace {

struct Range {
  double lo = 0, hi = 1;
};

bool Usable(double v, bool log) { return std::isfinite(v) && (!log || v > 0); }

// The automatic range of the data on one axis, widened by a margin.
Range AutoRange(const Plot& p, bool x_axis) {
  const Axis& a = x_axis ? p.x : p.y;
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const Series& s : p.series) {
    const auto& v = x_axis ? s.x : s.y;
    const auto& other = x_axis ? s.y : s.x;
    for (std::size_t i = 0; i < v.size() && i < other.size(); ++i) {
      if (!Usable(v[i], a.log) || !Usable(other[i], (x_axis ? p.y : p.x).log)) continue;
      lo = std::min(lo, v[i]);
      hi = std::max(hi, v[i]);
    }
  }
  if (!std::isfinite(lo)) {
    lo = a.log ? 0.1 : 0.0;
    hi = a.log ? 10.0 : 1.0;
  }
  if (a.include_zero && !a.log) {
    lo = std::min(lo, 0.0);
    hi = std::max(hi, 0.0);
  }
  if (a.log) {
    if (hi / lo < 1.0001) {
      lo /= 2;
      hi *= 2;
    }
    const double f = std::pow(hi / lo, 0.04);
    return {lo / f, hi * f};
  }
  if (hi - lo <= 1e-300 || (hi - lo) <= 1e-12 * std::max(std::abs(lo), std::abs(hi))) {
    const double w = lo == 0 ? 1.0 : 0.1 * std::abs(lo);
    lo -= w;
    hi += w;
  }
  const double m = 0.05 * (hi - lo);
  return {lo - m, hi + m};
}

Range FinalRange(const Axis& a, Range r) {
  if (a.min) r.lo = *a.min;
  if (a.max) r.hi = *a.max;
  if (!(r.lo < r.hi)) r.hi = r.lo + (a.log ? r.lo : 1.0);
  return r;
}

class Mapper {
 public:
  Mapper(Range r, bool log, double p0, double p1) : log_(log), p0_(p0), p1_(p1) {
    lo_ = log ? std::log10(r.lo) : r.lo;
    hi_ = log ? std::log10(r.hi) : r.hi;
  }
  double operator()(double v) const {
    const double t = log_ ? std::log10(v) : v;
    return p0_ + (t - lo_) / (hi_ - lo_) * (p1_ - p0_);
  }

 private:
  bool log_;
  double lo_, hi_, p0_, p1_;
};

std::string DashStyle(const Series& s) { return s.dashed ? " stroke-dasharray=\"6,4\"" : ""; }

void DrawMarker(std::string& out, Marker m, double x, double y, double r, const std::string& color,
                bool filled) {
  const std::string fill = filled ? color : "white";
  switch (m) {
    case Marker::kNone:
      return;
    case Marker::kCircle:
      out += fmt::format(
          "<circle cx=\"{:.2f}\" cy=\"{:.2f}\" r=\"{:.2f}\" fill=\"{}\" stroke=\"{}\"/>\n", x, y, r,
          fill, color);
      return;
    case Marker::kSquare:
      out += fmt::format(
          "<rect x=\"{:.2f}\" y=\"{:.2f}\" width=\"{:.2f}\" height=\"{:.2f}\" fill=\"{}\" "
          "stroke=\"{}\"/>\n",
          x - r, y - r, 2 * r, 2 * r, fill, color);
      return;
    case Marker::kTriangle:
      out += fmt::format(
          "<polygon points=\"{:.2f},{:.2f} {:.2f},{:.2f} {:.2f},{:.2f}\" fill=\"{}\" "
          "stroke=\"{}\"/>\n",
          x, y - 1.2 * r, x - 1.1 * r, y + 0.8 * r, x + 1.1 * r, y + 0.8 * r, fill, color);
      return;
    case Marker::kDiamond:
      out += fmt::format(
          "<polygon points=\"{:.2f},{:.2f} {:.2f},{:.2f} {:.2f},{:.2f} {:.2f},{:.2f}\" fill=\"{}\" "
          "stroke=\"{}\"/>\n",
          x, y - 1.3 * r, x + r, y, x, y + 1.3 * r, x - r, y, fill, color);
      return;
    case Marker::kCross:
      out += fmt::format(
          "<path d=\"M{:.2f},{:.2f}L{:.2f},{:.2f}M{:.2f},{:.2f}L{:.2f},{:.2f}\" stroke=\"{}\" "
          "stroke-width=\"1.6\"/>\n",
          x - r, y - r, x + r, y + r, x - r, y + r, x + r, y - r, color);
      return;
    case Marker::kPlus:
      out += fmt::format(
          "<path d=\"M{:.2f},{:.2f}L{:.2f},{:.2f}M{:.2f},{:.2f}L{:.2f},{:.2f}\" stroke=\"{}\" "
          "stroke-width=\"1.6\"/>\n",
          x - 1.2 * r, y, x + 1.2 * r, y, x, y - 1.2 * r, x, y + 1.2 * r, color);
      return;
  }
}

// The legend's entries (labelled series and regions) and its width in pixels.
struct LegendSize {
  int entries = 0;
  double width = 0;
};

LegendSize LegendSizeOf(const Plot& p) {
  LegendSize l;
  if (!p.legend) return l;
  std::size_t longest = 0;
  for (const auto& s : p.series) {
    if (!s.label.empty()) {
      ++l.entries;
      longest = std::max(longest, s.label.size());
    }
  }
  for (const auto& r : p.regions) {
    if (!r.label.empty()) {
      ++l.entries;
      longest = std::max(longest, r.label.size());
    }
  }
  l.width = l.entries ? std::min(220.0, 34.0 + 6.2 * static_cast<double>(longest)) : 0.0;
  return l;
}

// One panel's plot area in pixels, its axis ranges, mappings and ticks.
struct PanelFrame {
  double left, right, top, bottom;
  Range xr, yr;
  Mapper mx, my;
  std::vector<double> xt, yt;
};

PanelFrame FrameOf(const Plot& p, double ox, double oy, double w, double h, double legend_w) {
  const double left = ox + 78, right = ox + w - 16 - (p.legend_inside ? 0.0 : legend_w),
               top = oy + 34, bottom = oy + h - 50;
  Range xr = AutoRange(p, true), yr = AutoRange(p, false);
  if (p.equal_ranges) {
    const Range both{std::min(xr.lo, yr.lo), std::max(xr.hi, yr.hi)};
    xr = yr = both;
  }
  xr = FinalRange(p.x, xr);
  yr = FinalRange(p.y, yr);
  // About one tick label per 70 px across and 45 px up, so that labels never collide.
  const int x_target = std::max(2, static_cast<int>((right - left) / 70.0));
  const int y_target = std::max(2, static_cast<int>((bottom - top) / 45.0));
  return {left,
          right,
          top,
          bottom,
          xr,
          yr,
          Mapper(xr, p.x.log, left, right),
          Mapper(yr, p.y.log, bottom, top),
          Ticks(xr.lo, xr.hi, p.x.log, x_target),
          Ticks(yr.lo, yr.hi, p.y.log, y_target)};
}

void DrawGrid(std::string& out, const PanelFrame& f) {
  out += "<g class=\"grid\" stroke=\"#e6e6e6\" stroke-width=\"1\">\n";
  for (double v : f.xt)
    out += fmt::format("<line x1=\"{0:.2f}\" y1=\"{1:.2f}\" x2=\"{0:.2f}\" y2=\"{2:.2f}\"/>\n",
                       f.mx(v), f.top, f.bottom);
  for (double v : f.yt)
    out += fmt::format("<line x1=\"{1:.2f}\" y1=\"{0:.2f}\" x2=\"{2:.2f}\" y2=\"{0:.2f}\"/>\n",
                       f.my(v), f.left, f.right);
  out += "</g>\n";
}

void DrawRegions(std::string& out, const Plot& p, const PanelFrame& f) {
  for (const Region& r : p.regions) {
    std::string pts;
    for (std::size_t i = 0; i < r.x.size() && i < r.y.size(); ++i) {
      if (!Usable(r.x[i], p.x.log) || !Usable(r.y[i], p.y.log)) continue;
      pts += fmt::format("{:.2f},{:.2f} ", f.mx(r.x[i]), f.my(r.y[i]));
    }
    if (!pts.empty()) {
      pts.pop_back();
      out += fmt::format(
          "<polygon class=\"region\" points=\"{}\" fill=\"{}\" fill-opacity=\"{:.3f}\" "
          "stroke=\"none\"/>\n",
          pts, r.fill, r.opacity);
    }
  }
}

void DrawZeroLines(std::string& out, const Plot& p, const PanelFrame& f) {
  if (!p.zero_lines) return;
  if (!p.x.log && f.xr.lo < 0 && f.xr.hi > 0) {
    out += fmt::format(
        "<line x1=\"{0:.2f}\" y1=\"{1:.2f}\" x2=\"{0:.2f}\" y2=\"{2:.2f}\" stroke=\"#888888\" "
        "stroke-width=\"1\"/>\n",
        f.mx(0), f.top, f.bottom);
  }
  if (!p.y.log && f.yr.lo < 0 && f.yr.hi > 0) {
    out += fmt::format(
        "<line x1=\"{1:.2f}\" y1=\"{0:.2f}\" x2=\"{2:.2f}\" y2=\"{0:.2f}\" stroke=\"#888888\" "
        "stroke-width=\"1\"/>\n",
        f.my(0), f.left, f.right);
  }
}

// One series: its line (broken where a point cannot be drawn) and its markers.
void DrawSeries(std::string& out, const Plot& p, const PanelFrame& f, const Series& s) {
  out += "<g class=\"series\">\n";
  if (s.line) {
    std::string pts;
    auto flush = [&] {
      if (pts.find(' ') != std::string::npos) {
        pts.pop_back();
        out += fmt::format(
            "<polyline points=\"{}\" fill=\"none\" stroke=\"{}\" stroke-width=\"{:.2f}\"{}/>\n",
            pts, s.color, s.line_width, DashStyle(s));
      }
      pts.clear();
    };
    for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
      if (!Usable(s.x[i], p.x.log) || !Usable(s.y[i], p.y.log)) {
        flush();
        continue;
      }
      pts += fmt::format("{:.2f},{:.2f} ", f.mx(s.x[i]), f.my(s.y[i]));
    }
    flush();
  }
  for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
    if (!Usable(s.x[i], p.x.log) || !Usable(s.y[i], p.y.log)) continue;
    DrawMarker(out, s.marker, f.mx(s.x[i]), f.my(s.y[i]), s.marker_size, s.color, s.filled);
  }
  out += "</g>\n";
}

// Regions, zero lines, series and notes, clipped to the plot area.
void DrawData(std::string& out, const Plot& p, const PanelFrame& f, const std::string& id) {
  out += fmt::format("<g clip-path=\"url(#clip-{})\">\n", id);
  DrawRegions(out, p, f);
  DrawZeroLines(out, p, f);
  for (const Series& s : p.series) DrawSeries(out, p, f, s);
  for (const Note& n : p.notes) {
    if (!Usable(n.x, p.x.log) || !Usable(n.y, p.y.log)) continue;
    out += fmt::format(
        "<text class=\"note\" x=\"{:.2f}\" y=\"{:.2f}\" font-size=\"10\" "
        "fill=\"#333333\">{}</text>\n",
        f.mx(n.x) + 5, f.my(n.y) - 5, Escape(n.text));
  }
  out += "</g>\n";
}

// Frame, tick marks and labels, axis labels.
void DrawAxes(std::string& out, const Plot& p, const PanelFrame& f, double ox) {
  const double left = f.left, right = f.right, top = f.top, bottom = f.bottom;
  out += fmt::format(
      "<rect class=\"frame\" x=\"{:.2f}\" y=\"{:.2f}\" width=\"{:.2f}\" height=\"{:.2f}\" "
      "fill=\"none\" stroke=\"#333333\" stroke-width=\"1\"/>\n",
      left, top, right - left, bottom - top);
  out += "<g class=\"ticks\" stroke=\"#333333\" stroke-width=\"1\">\n";
  for (double v : f.xt)
    out += fmt::format("<line x1=\"{0:.2f}\" y1=\"{1:.2f}\" x2=\"{0:.2f}\" y2=\"{2:.2f}\"/>\n",
                       f.mx(v), bottom, bottom + 5);
  for (double v : f.yt)
    out += fmt::format("<line x1=\"{1:.2f}\" y1=\"{0:.2f}\" x2=\"{2:.2f}\" y2=\"{0:.2f}\"/>\n",
                       f.my(v), left - 5, left);
  out += "</g>\n<g class=\"tick-labels\" font-size=\"11\" fill=\"#333333\">\n";
  auto tick_step = [](const std::vector<double>& t) { return t.size() >= 2 ? t[1] - t[0] : 0.0; };
  const double xs = tick_step(f.xt), ys = tick_step(f.yt);
  for (double v : f.xt) {
    out += fmt::format("<text x=\"{:.2f}\" y=\"{:.2f}\" text-anchor=\"middle\">{}</text>\n",
                       f.mx(v), bottom + 18, Escape(FormatTick(v, p.x.log ? v : xs)));
  }
  for (double v : f.yt) {
    out += fmt::format("<text x=\"{:.2f}\" y=\"{:.2f}\" text-anchor=\"end\">{}</text>\n", left - 8,
                       f.my(v) + 4, Escape(FormatTick(v, p.y.log ? v : ys)));
  }
  out += "</g>\n";
  out += fmt::format(
      "<text class=\"x-label\" x=\"{:.2f}\" y=\"{:.2f}\" text-anchor=\"middle\" "
      "font-size=\"12\">{}</text>\n",
      0.5 * (left + right), bottom + 38, Escape(p.x.label));
  out += fmt::format(
      "<text class=\"y-label\" x=\"{0:.2f}\" y=\"{1:.2f}\" text-anchor=\"middle\" font-size=\"12\" "
      "transform=\"rotate(-90 {0:.2f} {1:.2f})\">{2}</text>\n",
      ox + 18, 0.5 * (top + bottom), Escape(p.y.label));
}

void DrawLegend(std::string& out, const Plot& p, const PanelFrame& f, const LegendSize& legend) {
  if (!legend.entries) return;
  double ly = f.top + 6;
  const double lx = p.legend_inside ? f.left + 8 : f.right + 12;
  out += "<g class=\"legend\" font-size=\"11\">\n";
  if (p.legend_inside) {
    out += fmt::format(
        "<rect x=\"{:.2f}\" y=\"{:.2f}\" width=\"{:.2f}\" height=\"{:.2f}\" fill=\"white\" "
        "fill-opacity=\"0.85\" stroke=\"#999999\"/>\n",
        lx - 4, ly - 3, legend.width - 6, 17.0 * legend.entries + 4);
  }
  for (const Region& r : p.regions) {
    if (r.label.empty()) continue;
    out += fmt::format(
        "<rect x=\"{:.2f}\" y=\"{:.2f}\" width=\"18\" height=\"10\" fill=\"{}\" "
        "fill-opacity=\"{:.3f}\"/>\n",
        lx, ly, r.fill, r.opacity);
    out += fmt::format("<text x=\"{:.2f}\" y=\"{:.2f}\">{}</text>\n", lx + 24, ly + 9,
                       Escape(r.label));
    ly += 17;
  }
  for (const Series& s : p.series) {
    if (s.label.empty()) continue;
    if (s.line) {
      out += fmt::format(
          "<line x1=\"{:.2f}\" y1=\"{:.2f}\" x2=\"{:.2f}\" y2=\"{:.2f}\" stroke=\"{}\" "
          "stroke-width=\"{:.2f}\"{}/>\n",
          lx, ly + 5, lx + 18, ly + 5, s.color, s.line_width, DashStyle(s));
    }
    DrawMarker(out, s.marker, lx + 9, ly + 5, std::min(4.0, s.marker_size), s.color, s.filled);
    out += fmt::format("<text x=\"{:.2f}\" y=\"{:.2f}\">{}</text>\n", lx + 24, ly + 9,
                       Escape(s.label));
    ly += 17;
  }
  out += "</g>\n";
}

void RenderPanel(std::string& out, const Plot& p, const std::string& id, double ox, double oy,
                 double w, double h) {
  const LegendSize legend = LegendSizeOf(p);
  const PanelFrame f = FrameOf(p, ox, oy, w, h, legend.width);
  out += fmt::format("<g class=\"panel\" id=\"panel-{}\">\n", id);
  out += fmt::format(
      "<clipPath id=\"clip-{}\"><rect x=\"{:.2f}\" y=\"{:.2f}\" width=\"{:.2f}\" "
      "height=\"{:.2f}\"/></clipPath>\n",
      id, f.left, f.top, f.right - f.left, f.bottom - f.top);
  if (!p.title.empty()) {
    out += fmt::format(
        "<text class=\"panel-title\" x=\"{:.2f}\" y=\"{:.2f}\" text-anchor=\"middle\" "
        "font-size=\"13\" font-weight=\"bold\">{}</text>\n",
        0.5 * (f.left + f.right), oy + 20, Escape(p.title));
  }
  out += fmt::format(
      "<rect x=\"{:.2f}\" y=\"{:.2f}\" width=\"{:.2f}\" height=\"{:.2f}\" fill=\"white\" "
      "stroke=\"none\"/>\n",
      f.left, f.top, f.right - f.left, f.bottom - f.top);
  DrawGrid(out, f);
  DrawData(out, p, f, id);
  DrawAxes(out, p, f, ox);
  DrawLegend(out, p, f, legend);
  out += "</g>\n";
}

}  // namespace

std::string Render(const Figure& f) {
  const int columns = std::max(1, f.columns);
  const int n = static_cast<int>(f.panels.size());
  const int rows = std::max(1, (n + columns - 1) / columns);
  const double head = (f.title.empty() ? 0.0 : 28.0) + (f.caption.empty() ? 0.0 : 18.0) + 6.0;
  const double width = columns * f.panel_width, height = head + rows * f.panel_height;
  std::string out;
  out += "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  out += fmt::format(
      "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" width=\"{0:.0f}\" "
      "height=\"{1:.0f}\" "
      "viewBox=\"0 0 {0:.0f} {1:.0f}\" font-family=\"DejaVu Sans, Helvetica, Arial, "
      "sans-serif\">\n",
      width, height);
  out += fmt::format("<title>{}</title>\n", Escape(f.title));
  out +=
      fmt::format("<rect x=\"0\" y=\"0\" width=\"{:.0f}\" height=\"{:.0f}\" fill=\"#fafafa\"/>\n",
                  width, height);
  double y = 0;
  if (!f.title.empty()) {
    out += fmt::format(
        "<text class=\"figure-title\" x=\"{:.2f}\" y=\"22\" text-anchor=\"middle\" "
        "font-size=\"15\" "
        "font-weight=\"bold\">{}</text>\n",
        0.5 * width, Escape(f.title));
    y = 28;
  }
  if (!f.caption.empty()) {
    out += fmt::format(
        "<text class=\"caption\" x=\"{:.2f}\" y=\"{:.2f}\" text-anchor=\"middle\" font-size=\"11\" "
        "fill=\"#444444\">{}</text>\n",
        0.5 * width, y + 14, Escape(f.caption));
  }
  for (int i = 0; i < n; ++i) {
    const int r = i / columns, c = i % columns;
    RenderPanel(out, f.panels[static_cast<std::size_t>(i)], f.id_prefix + std::to_string(i),
                c * f.panel_width, head + r * f.panel_height, f.panel_width, f.panel_height);
  }
  out += "</svg>\n";
  return out;
}

}  // namespace rotorhq::cli::svg
