// One ADS-33 chart of the report as SVG: Level regions, boundaries, trail, point, perpendicular.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/hq/chart.hpp"
#include "src/html_report.hpp"
#include "src/svg.hpp"
#include "ui/render/format.hpp"

namespace rotorhq::cli {

std::string Exact(double value) {
  if (!std::isfinite(value)) return "";
  return fmt::format("{}", value);
}

namespace {

// Plot geometry (pixels).
constexpr double kWidth = 560, kLeft = 72, kTop = 44, kPlotW = 456, kPlotH = 300;
constexpr double kLegendTop = kTop + kPlotH + 50;

const char* const kLevelFill[4] = {"#eeeeee", "#d5efd5", "#fbefc4", "#f6d2d2"};
const char* const kLevelInk[4] = {"#555555", "#1b6e1b", "#8a6100", "#a11d1d"};

struct Frame {
  double x0, x1, y0, y1;  // SI range
  double px(double x) const { return kLeft + (x - x0) / (x1 - x0) * kPlotW; }
  double py(double y) const { return kTop + kPlotH - (y - y0) / (y1 - y0) * kPlotH; }
};

// Where the chart says something, as the workbench draws it: a quickness chart from the leftmost
// cap to the farthest last point in x, a bandwidth chart up to the largest last phase delay. Beyond
// that the specification says nothing ("outside the chart", never a Level).
struct Domain {
  double start = -1e300, end = 1e300;  // in x (quickness) or y (bandwidth), SI
  bool Outside(const hq::Chart& c, hq::ChartPoint p) const {
    const double t = c.kind == hq::ChartKind::kQuickness ? p.x : p.y;
    return t < start || t > end;
  }
};
Domain DomainOf(const hq::Chart& c) {
  const bool quick = c.kind == hq::ChartKind::kQuickness;
  Domain d;
  d.end = -1e300;
  for (const hq::Boundary* b : {&c.level1, c.level2 ? &*c.level2 : nullptr}) {
    if (!b || b->points.empty()) continue;
    d.end = std::max(d.end, quick ? b->points.back().x : b->points.back().y);
    if (quick)
      d.start = d.start == -1e300 ? b->points.front().x : std::min(d.start, b->points.front().x);
  }
  return d;
}

// The chart's drawn range widened (with a 5 % margin) to hold every point shown.
Frame FrameOf(const ui::ChartView& v) {
  const hq::Chart& c = v.chart;
  double x0 = c.x.drawn_min, x1 = c.x.drawn_max, y0 = c.y.drawn_min, y1 = c.y.drawn_max;
  std::vector<hq::ChartPoint> shown = v.trail;
  if (v.has_point) shown.push_back(v.point);
  if (v.has_foot) shown.push_back(v.foot);
  const double wx = x1 - x0, wy = y1 - y0;
  for (const hq::ChartPoint& p : shown) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y)) continue;
    if (p.x < x0) x0 = p.x - 0.05 * wx;
    if (p.x > x1) x1 = p.x + 0.05 * wx;
    if (p.y < y0) y0 = p.y - 0.05 * wy;
    if (p.y > y1) y1 = p.y + 0.05 * wy;
  }
  return {x0, x1, y0, y1};
}

// The region better than `b` as a polygon reaching beyond the frame (the clip path trims it):
// quickness above the curve and right of its cap, bandwidth right of the curve (continued
// vertically below its first point). Beyond the boundary's last point nothing is better.
std::string BetterRegion(const hq::Chart& c, const hq::Boundary& b, const Frame& f) {
  const double far_x = f.x1 + 10 * (f.x1 - f.x0), far_y = f.y1 + 10 * (f.y1 - f.y0);
  const double low_y = f.y0 - 10 * (f.y1 - f.y0);
  std::vector<hq::ChartPoint> poly;
  if (c.kind == hq::ChartKind::kQuickness) {
    poly.push_back({b.points.front().x, far_y});
    poly.insert(poly.end(), b.points.begin(), b.points.end());
    poly.push_back({b.points.back().x, far_y});
  } else {
    poly.push_back({far_x, low_y});
    poly.push_back({b.points.front().x, low_y});
    poly.insert(poly.end(), b.points.begin(), b.points.end());
    poly.push_back({far_x, b.points.back().y});
  }
  std::string pts;
  for (const hq::ChartPoint& p : poly) {
    // Far points are clamped to a few plot sizes away: the clip path trims them.
    const double X = std::clamp(f.px(p.x), -4 * kWidth, 5 * kWidth);
    const double Y = std::clamp(f.py(p.y), -4 * kPlotH, 5 * kPlotH);
    pts += fmt::format("{:.2f},{:.2f} ", X, Y);
  }
  return pts;
}

std::string Polyline(const std::vector<hq::ChartPoint>& pts, const Frame& f) {
  std::string s;
  for (const hq::ChartPoint& p : pts) s += fmt::format("{:.2f},{:.2f} ", f.px(p.x), f.py(p.y));
  return s;
}

// A place inside the frame where the chart's Level is `level`, away from the other Levels: the
// sampled point of that Level with the most samples of the same Level around it.
std::optional<hq::ChartPoint> LabelPlace(const hq::Chart& c, const Frame& f, int level) {
  constexpr int kN = 24;
  const Domain domain = DomainOf(c);
  std::vector<int> grid(kN * kN, 0);
  for (int i = 0; i < kN; ++i) {
    for (int j = 0; j < kN; ++j) {
      const hq::ChartPoint p{f.x0 + (i + 0.5) / kN * (f.x1 - f.x0),
                             f.y0 + (j + 0.5) / kN * (f.y1 - f.y0)};
      grid[i * kN + j] = domain.Outside(c, p) ? -1 : hq::Level(c, p).level;
    }
  }
  int best = -1;
  std::optional<hq::ChartPoint> place;
  for (int i = 2; i < kN - 2; ++i) {
    for (int j = 2; j < kN - 2; ++j) {
      if (grid[i * kN + j] != level) continue;
      int same = 0;
      for (int di = -2; di <= 2; ++di)
        for (int dj = -2; dj <= 2; ++dj) same += grid[(i + di) * kN + j + dj] == level;
      if (same > best) {
        best = same;
        place = hq::ChartPoint{f.x0 + (i + 0.5) / kN * (f.x1 - f.x0),
                               f.y0 + (j + 0.5) / kN * (f.y1 - f.y0)};
      }
    }
  }
  return place;
}

std::string PointSymbol(int level, double x, double y, const std::string& attrs,
                        const char* cls = "hq-point") {
  switch (level) {
    case 1:
      return fmt::format(
          "<circle class=\"{}\" cx=\"{:.2f}\" cy=\"{:.2f}\" r=\"6.5\" fill=\"{}\" "
          "stroke=\"white\" stroke-width=\"1.5\" {}/>\n",
          cls, x, y, kLevelInk[1], attrs);
    case 2:
      return fmt::format(
          "<path class=\"{}\" d=\"M{:.2f},{:.2f} l7.5,13 h-15 z\" fill=\"{}\" "
          "stroke=\"white\" stroke-width=\"1.5\" {}/>\n",
          cls, x, y - 8.5, kLevelInk[2], attrs);
    case 3:
      return fmt::format(
          "<rect class=\"{}\" x=\"{:.2f}\" y=\"{:.2f}\" width=\"12\" height=\"12\" "
          "fill=\"{}\" stroke=\"white\" stroke-width=\"1.5\" {}/>\n",
          cls, x - 6, y - 6, kLevelInk[3], attrs);
    default:
      return fmt::format(
          "<path class=\"{}\" d=\"M{:.2f},{:.2f} l7,7 l-7,7 l-7,-7 z\" fill=\"white\" "
          "stroke=\"#333333\" stroke-width=\"2\" {}/>\n",
          cls, x, y - 7, attrs);
  }
}

// "Level 2"; on a chart without a Level 2/3 boundary a Level 2 means only "not Level 1".
std::string LevelName(int level, bool has_l2 = true) {
  if (level == 0) return "no Level";
  if (level >= 2 && !has_l2) return "not Level 1";
  return fmt::format("Level {}", level);
}

}  // namespace

std::string ChartSvg(const ui::ChartView& v, const std::string& id) {
  const hq::Chart& c = v.chart;
  const Frame f = FrameOf(v);
  const double xs = c.x.display_per_unit, ys = c.y.display_per_unit;
  const std::string xname = ui::AxisSymbol(c.x.name), yname = ui::AxisSymbol(c.y.name);
  const bool has_l2 = c.level2.has_value();
  const int legend_rows = 2 + (has_l2 ? 1 : 0) + (v.shifted_level1.empty() ? 0 : 1) +
                          (v.has_point && v.has_foot ? 1 : 0) + (v.trail.empty() ? 0 : 1);
  const double height = kLegendTop + legend_rows * 18 - 4;

  // Title and the text alternative.
  std::string desc;
  if (v.has_point) {
    desc = fmt::format(
        "The design is at {} = {:.4g} {}, {} = {:.4g} {}: {}{}. g = {:+.4f} (signed distance to "
        "the Level 1 boundary in the chart's scaled axes, g <= 0 inside Level 1)",
        xname, v.point.x * xs, c.x.display_unit, yname, v.point.y * ys, c.y.display_unit,
        LevelName(v.level, c.level2.has_value()),
        v.outside_domain ? " (outside a boundary's domain)" : "", v.g);
    if (v.has_foot) {
      desc += fmt::format("; the perpendicular meets the Level 1 boundary at ({:.4g}, {:.4g})",
                          v.foot.x * xs, v.foot.y * ys);
    }
    desc += ".";
  } else {
    desc = "No point for this design: " + (v.note.empty() ? std::string("not evaluated") : v.note);
    if (desc.back() != '.') desc += '.';
  }
  if (!v.trail.empty()) {
    desc += fmt::format(
        " The trail joins the {} accepted history entries before it (the optimization's path).",
        v.trail.size());
  }
  desc += fmt::format(" Boundary data grade {}{}.", hq::ToString(c.provenance()),
                      c.provisional() ? " (provisional)" : "");

  std::string out;
  out += fmt::format(
      "<svg xmlns=\"http://www.w3.org/2000/svg\" class=\"hq-chart\" id=\"{0}\" width=\"{1:.0f}\" "
      "height=\"{2:.0f}\" viewBox=\"0 0 {1:.0f} {2:.0f}\" role=\"img\" "
      "aria-labelledby=\"{0}-title {0}-desc\" data-chart-id=\"{3}\" data-provisional=\"{4}\">\n",
      id, kWidth, height, svg::Escape(c.id), c.provisional() ? "true" : "false");
  out += fmt::format("<title id=\"{}-title\">{}</title>\n", id, svg::Escape(c.title));
  out += fmt::format("<desc id=\"{}-desc\">{}</desc>\n", id, svg::Escape(desc));
  out += fmt::format(
      "<defs><clipPath id=\"{0}-clip\"><rect x=\"{1}\" y=\"{2}\" width=\"{3}\" "
      "height=\"{4}\"/></clipPath>"
      "<pattern id=\"{0}-hatch\" width=\"8\" height=\"8\" patternUnits=\"userSpaceOnUse\" "
      "patternTransform=\"rotate(45)\"><rect width=\"8\" height=\"8\" fill=\"{5}\"/>"
      "<line x1=\"0\" y1=\"0\" x2=\"0\" y2=\"8\" stroke=\"#e3a9a9\" stroke-width=\"2\"/>"
      "</pattern></defs>\n",
      id, kLeft, kTop, kPlotW, kPlotH, kLevelFill[3]);
  out += fmt::format(
      "<text x=\"{:.1f}\" y=\"18\" text-anchor=\"middle\" font-size=\"15\" "
      "font-weight=\"bold\">{}</text>\n",
      kLeft + kPlotW / 2, svg::Escape(v.short_title.empty() ? c.title : v.short_title));
  out += fmt::format(
      "<text x=\"{:.1f}\" y=\"35\" text-anchor=\"middle\" font-size=\"11\" fill=\"{}\">"
      "data grade {}{}</text>\n",
      kLeft + kPlotW / 2, c.provisional() ? "#a11d1d" : "#444444", hq::ToString(c.provenance()),
      c.provisional() ? " — PROVISIONAL: boundaries not from the ADS-33E-PRF figures" : "");

  // The plot area (the Level 3 region is its background), then the better regions.
  out += fmt::format(
      "<rect class=\"plot-area\" x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" "
      "fill=\"url(#{}-hatch)\" "
      "stroke=\"#333333\" data-x-min=\"{}\" data-x-max=\"{}\" data-y-min=\"{}\" "
      "data-y-max=\"{}\"/>\n",
      kLeft, kTop, kPlotW, kPlotH, id, Exact(f.x0 * xs), Exact(f.x1 * xs), Exact(f.y0 * ys),
      Exact(f.y1 * ys));
  out += fmt::format("<g clip-path=\"url(#{}-clip)\">\n", id);
  if (has_l2) {
    out += fmt::format(
        "<polygon class=\"level-region\" data-level=\"2\" points=\"{}\" fill=\"{}\"/>\n",
        BetterRegion(c, *c.level2, f), kLevelFill[2]);
  }
  out +=
      fmt::format("<polygon class=\"level-region\" data-level=\"1\" points=\"{}\" fill=\"{}\"/>\n",
                  BetterRegion(c, c.level1, f), kLevelFill[1]);
  // Outside the chart: grey, named (the workbench's "off chart").
  const Domain domain = DomainOf(c);
  auto outside = [&](double X0, double Y0, double X1, double Y1) {
    const double x = std::max(kLeft, std::min(X0, X1)), y = std::max(kTop, std::min(Y0, Y1));
    const double w = std::min(kLeft + kPlotW, std::max(X0, X1)) - x;
    const double h = std::min(kTop + kPlotH, std::max(Y0, Y1)) - y;
    if (w < 1 || h < 1) return;
    out += fmt::format(
        "<rect class=\"outside-chart\" x=\"{:.2f}\" y=\"{:.2f}\" width=\"{:.2f}\" "
        "height=\"{:.2f}\" fill=\"#e4e4e4\"/>\n",
        x, y, w, h);
    if (w > 40 && h > 40) {
      out += fmt::format(
          "<text class=\"outside-label\" transform=\"translate({:.2f} {:.2f}) rotate({})\" "
          "text-anchor=\"middle\" font-size=\"11\" fill=\"#555555\">outside the chart</text>\n",
          x + w / 2, y + h / 2, h > w ? -90 : 0);
    }
  };
  if (c.kind == hq::ChartKind::kQuickness) {
    outside(f.px(f.x0), kTop, f.px(domain.start), kTop + kPlotH);
    outside(f.px(domain.end), kTop, f.px(f.x1), kTop + kPlotH);
  } else {
    outside(kLeft, f.py(f.y1), kLeft + kPlotW, f.py(domain.end));
  }
  // Grid lines and ticks.
  const std::vector<double> xt = svg::Ticks(f.x0 * xs, f.x1 * xs, false, 7);
  const std::vector<double> yt = svg::Ticks(f.y0 * ys, f.y1 * ys, false, 6);
  for (double t : xt) {
    out += fmt::format(
        "<line x1=\"{0:.2f}\" y1=\"{1}\" x2=\"{0:.2f}\" y2=\"{2}\" stroke=\"#000000\" "
        "stroke-opacity=\"0.08\"/>\n",
        f.px(t / xs), kTop, kTop + kPlotH);
  }
  for (double t : yt) {
    out += fmt::format(
        "<line x1=\"{1}\" y1=\"{0:.2f}\" x2=\"{2}\" y2=\"{0:.2f}\" stroke=\"#000000\" "
        "stroke-opacity=\"0.08\"/>\n",
        f.py(t / ys), kLeft, kLeft + kPlotW);
  }
  // Region labels: the Level in words, so colour is not the only carrier.
  for (int level = 1; level <= (has_l2 ? 3 : 2); ++level) {
    if (const auto at = LabelPlace(c, f, level)) {
      out += fmt::format(
          "<text class=\"level-label\" x=\"{:.2f}\" y=\"{:.2f}\" text-anchor=\"middle\" "
          "font-size=\"13\" font-weight=\"bold\" fill=\"{}\" fill-opacity=\"0.75\">{}</text>\n",
          f.px(at->x), f.py(at->y), kLevelInk[level],
          has_l2 || level == 1 ? LevelName(level) : std::string("Level 2 or 3"));
    }
  }
  // Boundaries: grade C dashed.
  auto boundary = [&](const hq::Boundary& b, const char* cls, const char* color, double width) {
    out += fmt::format(
        "<polyline class=\"{}\" points=\"{}\" fill=\"none\" stroke=\"{}\" "
        "stroke-width=\"{}\"{}/>\n",
        cls, Polyline(b.points, f), color, width,
        b.Provisional() ? " stroke-dasharray=\"7 4\"" : "");
  };
  if (has_l2) boundary(*c.level2, "boundary level2", kLevelInk[2], 1.8);
  boundary(c.level1, "boundary level1", kLevelInk[1], 2.4);
  if (!v.shifted_level1.empty()) {
    out += fmt::format(
        "<polyline class=\"boundary shifted\" points=\"{}\" fill=\"none\" stroke=\"{}\" "
        "stroke-width=\"1.6\" stroke-dasharray=\"2 3\"/>\n",
        Polyline(v.shifted_level1, f), kLevelInk[1]);
  }
  // Trail, perpendicular, foot, point.
  if (!v.trail.empty()) {
    std::vector<hq::ChartPoint> path = v.trail;
    if (v.has_point) path.push_back(v.point);
    out += fmt::format(
        "<polyline class=\"trail\" points=\"{}\" fill=\"none\" stroke=\"#555555\" "
        "stroke-width=\"1.2\"/>\n",
        Polyline(path, f));
    for (std::size_t k = 0; k < v.trail.size(); ++k) {
      out += fmt::format(
          "<circle class=\"trail-point\" cx=\"{:.2f}\" cy=\"{:.2f}\" r=\"2.6\" fill=\"#555555\" "
          "data-x=\"{}\" data-y=\"{}\"/>\n",
          f.px(v.trail[k].x), f.py(v.trail[k].y), Exact(v.trail[k].x * xs),
          Exact(v.trail[k].y * ys));
    }
  }
  out += "</g>\n";
  if (v.has_point && v.has_foot) {
    out += fmt::format(
        "<line class=\"perpendicular\" x1=\"{:.2f}\" y1=\"{:.2f}\" x2=\"{:.2f}\" y2=\"{:.2f}\" "
        "stroke=\"#222222\" stroke-width=\"1.3\" stroke-dasharray=\"4 2\"/>\n",
        f.px(v.point.x), f.py(v.point.y), f.px(v.foot.x), f.py(v.foot.y));
    out += fmt::format(
        "<path class=\"foot\" d=\"M{0:.2f},{1:.2f} l8,8 m0,-8 l-8,8\" stroke=\"#222222\" "
        "stroke-width=\"2\" data-x=\"{2}\" data-y=\"{3}\"/>\n",
        f.px(v.foot.x) - 4, f.py(v.foot.y) - 4, Exact(v.foot.x * xs), Exact(v.foot.y * ys));
  }
  if (v.has_point) {
    const std::string attrs =
        fmt::format("data-x=\"{}\" data-y=\"{}\" data-level=\"{}\" data-g=\"{}\"",
                    Exact(v.point.x * xs), Exact(v.point.y * ys), v.level, Exact(v.g));
    out += PointSymbol(v.level, f.px(v.point.x), f.py(v.point.y), attrs);
  } else {
    // The reason on a white box, in lines of whole words that fit the plot (the caption and the
    // text alternative have it whole).
    std::vector<std::string> lines{"no point:"};
    std::string word;
    for (std::size_t k = 0; k <= v.note.size(); ++k) {
      if (k < v.note.size() && v.note[k] != ' ') {
        word += v.note[k];
        continue;
      }
      if (word.empty()) continue;
      if (lines.back().size() + word.size() + 1 > 52) lines.emplace_back();
      lines.back() += (lines.back().empty() ? "" : " ") + word;
      word.clear();
    }
    if (lines.size() > 5) {
      lines.resize(5);
      lines.back() += " …";
    }
    const double top = kTop + kPlotH / 2 - 9.0 * static_cast<double>(lines.size());
    out += fmt::format(
        "<rect x=\"{:.1f}\" y=\"{:.1f}\" width=\"{:.1f}\" height=\"{:.1f}\" fill=\"white\" "
        "fill-opacity=\"0.9\" stroke=\"#a11d1d\"/>\n",
        kLeft + 12, top - 14, kPlotW - 24, 18.0 * static_cast<double>(lines.size()) + 10);
    for (std::size_t k = 0; k < lines.size(); ++k) {
      out += fmt::format(
          "<text x=\"{:.1f}\" y=\"{:.1f}\" text-anchor=\"middle\" font-size=\"12\" "
          "fill=\"#a11d1d\">{}</text>\n",
          kLeft + kPlotW / 2, top + 18.0 * static_cast<double>(k), svg::Escape(lines[k]));
    }
  }

  // Axes: ticks and labels.
  for (double t : xt) {
    const double step = xt.size() > 1 ? xt[1] - xt[0] : 1.0;
    out += fmt::format(
        "<text x=\"{:.2f}\" y=\"{:.1f}\" text-anchor=\"middle\" font-size=\"11\">{}</text>\n",
        f.px(t / xs), kTop + kPlotH + 15, svg::FormatTick(t, step));
  }
  for (double t : yt) {
    const double step = yt.size() > 1 ? yt[1] - yt[0] : 1.0;
    out += fmt::format(
        "<text x=\"{:.1f}\" y=\"{:.2f}\" text-anchor=\"end\" font-size=\"11\">{}</text>\n",
        kLeft - 5, f.py(t / ys) + 4, svg::FormatTick(t, step));
  }
  out += fmt::format(
      "<text x=\"{:.1f}\" y=\"{:.1f}\" text-anchor=\"middle\" font-size=\"12\">{} ({})</text>\n",
      kLeft + kPlotW / 2, kTop + kPlotH + 33, svg::Escape(xname), svg::Escape(c.x.display_unit));
  out += fmt::format(
      "<text transform=\"translate(16 {:.1f}) rotate(-90)\" text-anchor=\"middle\" "
      "font-size=\"12\">{} ({})</text>\n",
      kTop + kPlotH / 2, svg::Escape(yname), svg::Escape(c.y.display_unit));

  // Legend: symbols and line styles with words.
  int row = 0;
  auto legend = [&](const std::string& mark, const std::string& text) {
    const double y = kLegendTop + 18 * row++;
    out += fmt::format("<g transform=\"translate({} {:.1f})\">{}", kLeft, y, mark);
    out +=
        fmt::format("<text x=\"30\" y=\"4\" font-size=\"11\">{}</text></g>\n", svg::Escape(text));
  };
  legend(PointSymbol(v.has_point ? v.level : 0, 10, 0, "", "legend-symbol"),
         v.has_point ? fmt::format("design, {} (● Level 1, ▲ Level 2, ■ Level 3), g = {:+.4f}",
                                   LevelName(v.level, has_l2), v.g)
                     : "no point for this design");
  legend(fmt::format(
             "<line x1=\"0\" y1=\"0\" x2=\"22\" y2=\"0\" stroke=\"{}\" stroke-width=\"2.4\"{}/>",
             kLevelInk[1], c.level1.Provisional() ? " stroke-dasharray=\"7 4\"" : ""),
         fmt::format("Level 1/2 boundary, grade {}{}", hq::ToString(c.level1.provenance),
                     c.level1.Provisional() ? " (provisional, dashed)" : ""));
  if (has_l2) {
    legend(fmt::format(
               "<line x1=\"0\" y1=\"0\" x2=\"22\" y2=\"0\" stroke=\"{}\" stroke-width=\"1.8\"{}/>",
               kLevelInk[2], c.level2->Provisional() ? " stroke-dasharray=\"7 4\"" : ""),
           fmt::format("Level 2/3 boundary, grade {}{}", hq::ToString(c.level2->provenance),
                       c.level2->Provisional() ? " (provisional, dashed)" : ""));
  }
  if (!v.shifted_level1.empty()) {
    legend(
        fmt::format("<line x1=\"0\" y1=\"0\" x2=\"22\" y2=\"0\" stroke=\"{}\" "
                    "stroke-width=\"1.6\" stroke-dasharray=\"2 3\"/>",
                    kLevelInk[1]),
        fmt::format("Level 1 boundary moved by the design margin ({:g} %)", 100 * v.design_margin));
  }
  if (v.has_point && v.has_foot) {
    legend(
        "<line x1=\"0\" y1=\"0\" x2=\"16\" y2=\"0\" stroke=\"#222222\" stroke-dasharray=\"4 2\"/>"
        "<path d=\"M14,-4 l8,8 m0,-8 l-8,8\" stroke=\"#222222\" stroke-width=\"2\"/>",
        "perpendicular to the Level 1 boundary (×: its foot); its length is |g|");
  }
  if (!v.trail.empty()) {
    legend(
        "<line x1=\"0\" y1=\"0\" x2=\"22\" y2=\"0\" stroke=\"#555555\"/>"
        "<circle cx=\"11\" cy=\"0\" r=\"2.6\" fill=\"#555555\"/>",
        fmt::format("trail: the {} accepted history entries before it", v.trail.size()));
  }
  out += "</svg>\n";
  return out;
}

}  // namespace rotorhq::cli
