// The ADS-33 chart panel: Level regions sampled from the chart itself (hq::Level at every cell
// centre, so the shading and the labels can never disagree with the constraint), boundaries and the
// trail in Braille dots, the point and the foot of its perpendicular as glyphs on top.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string_view>

#include "ui/panels/panels.hpp"
#include "ui/render/braille.hpp"
#include "ui/render/format.hpp"
#include "ui/render/theme.hpp"

namespace rotorhq::ui {
namespace {

// "Roll quickness, TA&T", "Roll quickness", "Roll Q".
std::vector<std::string> ChartTitles(const std::string& t) {
  std::vector<std::string> out = {t};
  const auto comma = t.find(',');
  std::string base = comma == std::string::npos ? t : t.substr(0, comma);
  if (base != t) out.push_back(base);
  for (const auto& [w, abbr] :
       {std::pair<std::string, std::string>{"quickness", "Q"}, {"bandwidth", "BW"}}) {
    const auto pos = base.find(w);
    if (pos != std::string::npos) base.replace(pos, w.size(), abbr);
  }
  if (base != out.back()) out.push_back(base);
  return out;
}

struct Range {
  double lo = 0, hi = 1;
};

// The drawn range of an axis (display units), widened to show the design's point, its foot and its
// trail, up to three spans beyond the drawn range; beyond that the point is pinned to the edge with
// an arrow.
Range AxisRange(const hq::ChartAxis& axis, const std::vector<double>& values) {
  const double k = axis.display_per_unit;
  Range r{axis.drawn_min * k, axis.drawn_max * k};
  const double span = r.hi - r.lo;
  const double lo_cap = r.lo - span, hi_cap = r.hi + 2 * span;
  bool widened = false;
  for (double v : values) {
    if (!std::isfinite(v)) continue;
    const double c = std::clamp(v, lo_cap, hi_cap);
    if (c < r.lo) {
      r.lo = c;
      widened = true;
    }
    if (c > r.hi) {
      r.hi = c;
      widened = true;
    }
  }
  if (widened) {
    const double step = NiceStep(r.lo, r.hi, 5);
    if (r.lo < axis.drawn_min * k) r.lo = std::floor(r.lo / step - 0.15) * step;
    if (r.hi > axis.drawn_max * k) r.hi = std::ceil(r.hi / step + 0.15) * step;
  }
  return r;
}

// The read-out forms of a chart's point, most detailed first; every form keeps "g " and the
// numbers whole.
std::vector<std::string> ReadoutForms(const ChartView& cv, bool unicode) {
  const hq::Chart& c = cv.chart;
  if (!cv.has_point) return {Disp(cv.note.empty() ? "not evaluated yet" : cv.note, unicode)};
  const double x = cv.point.x * c.x.display_per_unit, y = cv.point.y * c.y.display_per_unit;
  const bool q = c.kind == hq::ChartKind::kQuickness;
  const std::string xs = q ? FormatFixed(x, 1) : FormatFixed(x, 2);
  const std::string ys = q ? FormatFixed(y, 2) : FormatFixed(y, 3);
  const std::string lvl = cv.level ? fmt::format("Level {}", cv.level) : "Level ?";
  const std::string lshort = cv.level ? fmt::format("L{}", cv.level) : "L?";
  const std::string g = FormatFixed(cv.g, 3);
  const std::string xn = AxisSymbol(c.x.name), yn = AxisSymbol(c.y.name);
  std::vector<std::string> forms = {
      fmt::format("{} {} {}  {} {} {}  {}  g {}", xn, xs, c.x.display_unit, yn, ys,
                  c.y.display_unit, lvl, g),
      fmt::format("{} {}, {} {}  {}  g {}", xs, c.x.display_unit, ys, c.y.display_unit, lvl, g),
      fmt::format("{}, {}  {}  g {}", xs, ys, lvl, g),
      fmt::format("{},{} {} g {}", xs, ys, lshort, g),
      fmt::format("{},{} g {}", xs, ys, g),  // the level is the region the point is in
      fmt::format("{} g {}", lshort, g),
  };
  for (auto& f : forms) f = Disp(f, unicode);
  return forms;
}

// The first form from `min_form` on that fits `width` (the last one otherwise).
std::size_t ReadoutForm(const ChartView& cv, int width, bool unicode, std::size_t min_form) {
  const std::vector<std::string> forms = ReadoutForms(cv, unicode);
  for (std::size_t i = std::min(min_form, forms.size() - 1); i < forms.size(); ++i)
    if (TextWidth(forms[i]) <= width) return i;
  return forms.size() - 1;
}

// The inner width of a chart panel's read-out line.
int ReadoutWidth(int view_w, Frame frame) {
  const int inner = view_w - (frame == Frame::kBox ? 2 : 0);
  // Without side borders (compact grid) a column stays free, so neighbouring read-outs do not run
  // together.
  return frame == Frame::kRule ? inner - 1 : inner;
}

struct TitlePlan {
  std::size_t form = 0;
  std::vector<std::pair<std::string, Style>> tags;
};

// The forms of a paged chart's tag, most detailed first: its number and the keys that page.
std::vector<std::string> PositionTags(ChartPosition position) {
  if (position.total == 0) return {};
  const std::string n = fmt::format("{}/{}", position.number, position.total);
  return {fmt::format("chart {} ← →", n), fmt::format("{} ← →", n), n};
}

// The title form (ChartTitles) and the tags that fit a chart panel `view_w` wide: a readable title
// (its first two forms) with as many tags as fit, then the shortest title; the page position (in
// its most detailed form that fits) and the provisional mark always stay. No form before
// `min_form`.
TitlePlan PlanTitleWith(const Snapshot& s, const ChartView& cv, int view_w, Frame frame,
                        std::size_t min_form, ChartPosition position, bool with_grade) {
  const bool uni = s.display.unicode;
  const Theme& th = ThemeFor(s.display.color);
  const hq::Chart& chart = cv.chart;
  const std::vector<std::string> position_tags = PositionTags(position);
  // The page position first: the rightmost tag.
  std::vector<std::pair<std::string, Style>> tags;
  if (!position_tags.empty()) tags.push_back({"", th.label});
  if (chart.provisional()) tags.push_back({"PROVISIONAL", th.provisional});
  const std::size_t mandatory = tags.size();
  if (s.history.browsing) tags.push_back({"HISTORY", th.history});
  if (s.status.out_of_date) tags.push_back({"out of date", th.out_of_date});
  // The data's provenance grade (grade C is PROVISIONAL, always shown).
  if (with_grade && !chart.provisional())
    tags.push_back({fmt::format("grade {}", hq::ToString(chart.provenance())), th.label});
  const std::vector<std::string> titles = ChartTitles(cv.short_title);
  auto room_for = [&](const std::vector<std::pair<std::string, Style>>& t, std::size_t ntags) {
    int tag_w = 0;
    for (std::size_t i = 0; i < ntags; ++i) tag_w += TextWidth(Disp(t[i].first, uni)) + 3;
    return view_w - (frame == Frame::kBox ? 2 : 1) - tag_w - 4;
  };
  // The position's forms in turn (one form, an empty one, when there is no position).
  const std::vector<std::string> position_forms =
      position_tags.empty() ? std::vector<std::string>{""} : position_tags;
  TitlePlan plan;
  const std::size_t first = std::min(min_form, titles.size() - 1);
  for (std::size_t ntags = tags.size(); ntags + 1 > mandatory; --ntags) {
    for (const std::string& position_form : position_forms) {
      if (!position_tags.empty()) tags[0].first = position_form;
      for (std::size_t k = first; k < std::min<std::size_t>(2, titles.size()); ++k) {
        if (TextWidth(Disp(titles[k], uni)) <= room_for(tags, ntags)) {
          plan.form = k;
          plan.tags.assign(tags.begin(), tags.begin() + static_cast<std::ptrdiff_t>(ntags));
          return plan;
        }
      }
    }
    if (ntags == 0) break;
  }
  // A narrow grid cell: the shortest title, the shortest position, "PROV".
  plan.form = titles.size() - 1;
  if (!position_tags.empty()) tags[0].first = position_tags.back();
  plan.tags.assign(tags.begin(), tags.begin() + static_cast<std::ptrdiff_t>(mandatory));
  if (chart.provisional() && TextWidth(Disp(titles.back(), uni)) > room_for(plan.tags, mandatory)) {
    plan.tags[mandatory - 1].first = "PROV";
  }
  return plan;
}

// PlanTitleWith, with the chart's grade as a last tag where it fits beside everything the plan
// without it shows, in the same forms.
TitlePlan PlanTitle(const Snapshot& s, const ChartView& cv, int view_w, Frame frame,
                    std::size_t min_form, ChartPosition position) {
  const TitlePlan plain = PlanTitleWith(s, cv, view_w, frame, min_form, position, false);
  TitlePlan graded = PlanTitleWith(s, cv, view_w, frame, min_form, position, true);
  const bool adds_only_the_grade =
      graded.form == plain.form && graded.tags.size() == plain.tags.size() + 1 &&
      std::equal(plain.tags.begin(), plain.tags.end(), graded.tags.begin(),
                 [](const auto& a, const auto& b) { return a.first == b.first; });
  return adds_only_the_grade ? graded : plain;
}

struct Placed {
  int col = -1, row = -1;
};

}  // namespace

void DrawChartPanel(const Snapshot& s, const ChartView& cv, CellView view, Frame frame,
                    bool focused, ChartPanelForms forms, ChartPosition position) {
  const bool uni = s.display.unicode;
  const Theme& th = ThemeFor(s.display.color);
  const Glyphs& gl = GlyphsFor(uni);
  const hq::Chart& chart = cv.chart;
  const TitlePlan plan = PlanTitle(s, cv, view.width(), frame, forms.title, position);
  const std::string title = ChartTitles(cv.short_title)[plan.form];
  const Rect in = DrawFrame(view, frame, Disp(title, uni), th, gl, focused);
  int tag_edge = view.width() - (frame == Frame::kBox ? 2 : 1);
  for (const auto& [tag, style] : plan.tags) FrameTag(view, Disp(tag, uni), style, tag_edge);
  if (in.empty()) return;
  CellView v = view.Sub(in);
  const int W = v.width(), H = v.height();
  const bool stale = s.status.out_of_date;

  // Rows: [y name] plot... [x ticks] [x name] readout.
  const bool has_readout = H >= 1;
  const bool has_xticks = H >= 5;
  const bool has_xname = H >= 11;
  const bool has_yname = H >= 8;
  const int plot_top = has_yname ? 1 : 0;
  const int plot_rows = H - plot_top - has_readout - has_xticks - has_xname;
  const Style readout_style =
      stale ? th.dim : (cv.has_point ? th.level[std::clamp(cv.level, 0, 3)] : th.dim);
  const int readout_w = ReadoutWidth(view.width(), frame);
  if (has_readout) {
    const std::vector<std::string> readouts = ReadoutForms(cv, uni);
    const std::string& r = readouts[ReadoutForm(cv, readout_w, uni, forms.readout)];
    v.Text(0, H - 1, FitWords(r, readout_w), readout_style, readout_w);
  }
  if (plot_rows < 2 || W < 14) return;

  // Ranges in display units.
  const double kx = chart.x.display_per_unit, ky = chart.y.display_per_unit;
  std::vector<double> xs, ys;
  if (cv.has_point) {
    xs.push_back(cv.point.x * kx);
    ys.push_back(cv.point.y * ky);
    if (cv.has_foot) {
      xs.push_back(cv.foot.x * kx);
      ys.push_back(cv.foot.y * ky);
    }
  }
  for (const auto& p : cv.trail) {
    xs.push_back(p.x * kx);
    ys.push_back(p.y * ky);
  }
  const Range xr = AxisRange(chart.x, xs), yr = AxisRange(chart.y, ys);

  // Y ticks decide the gutter width.
  const std::vector<double> yt = NiceTicks(yr.lo, yr.hi, std::clamp(plot_rows / 2 + 1, 2, 6));
  const double ystep = yt.size() >= 2 ? yt[1] - yt[0] : 1.0;
  const int ydec = TickDecimals(ystep);
  int gutter = 1;
  for (double t : yt) gutter = std::max(gutter, TextWidth(FormatFixed(t, ydec)) + 1);
  const int plot_cols = W - gutter;
  if (plot_cols < 8) return;
  const Rect plot{gutter, plot_top, plot_cols, plot_rows};

  PlotMapping m{xr.lo, xr.hi, yr.lo, yr.hi, plot_cols * 2, plot_rows * 4};

  // Level regions, sampled at cell centres. Outside the domain of every boundary (left of the
  // caps and beyond the last points of a quickness chart, above the largest τ_p of a bandwidth
  // chart) the chart says nothing: code 4, drawn as "off chart" behind a dotted limit instead of
  // as a level.
  const bool quick = chart.kind == hq::ChartKind::kQuickness;
  auto far_end = [&](const hq::Boundary& b) {
    return b.points.empty() ? 0.0 : (quick ? b.points.back().x : b.points.back().y);
  };
  auto near_end = [&](const hq::Boundary& b) {
    return b.points.empty() || !quick ? -1e300 : b.points.front().x;
  };
  double domain_end = far_end(chart.level1), domain_start = near_end(chart.level1);
  if (chart.level2) {
    domain_end = std::max(domain_end, far_end(*chart.level2));
    domain_start = std::min(domain_start, near_end(*chart.level2));
  }
  constexpr int kOffChart = 4;
  std::vector<int> lv(static_cast<std::size_t>(plot_cols * plot_rows), 0);
  for (int r = 0; r < plot_rows; ++r)
    for (int c = 0; c < plot_cols; ++c) {
      const hq::ChartPoint p{m.CellX(c) / kx, m.CellY(r) / ky};
      const bool beyond = (quick ? p.x : p.y) > domain_end || (quick && p.x < domain_start);
      const int L = beyond ? kOffChart : hq::Level(chart, p).level;
      lv[static_cast<std::size_t>(r * plot_cols + c)] = L;
      const Color bg = beyond ? Color::kDefault : th.region_bg[std::clamp(L, 0, 3)];
      v.Set(plot.x + c, plot.y + r, U' ', Style{Color::kDefault, bg, kNone});
    }

  BrailleCanvas canvas(plot_cols, plot_rows);
  auto draw_boundary = [&](const hq::Boundary& b, Color color, int layer) {
    const auto& pts = b.points;
    for (std::size_t i = 1; i < pts.size(); ++i) {
      canvas.Line(m.Px(pts[i - 1].x * kx), m.Py(pts[i - 1].y * ky), m.Px(pts[i].x * kx),
                  m.Py(pts[i].y * ky), color, layer);
    }
    if (chart.kind == hq::ChartKind::kQuickness && !pts.empty()) {
      // The vertical cap above the first point.
      canvas.Line(m.Px(pts[0].x * kx), m.Py(pts[0].y * ky), m.Px(pts[0].x * kx), m.Py(yr.hi), color,
                  layer);
    }
  };
  if (chart.level2) draw_boundary(*chart.level2, th.boundary2, 1);
  // The Level 1 boundary the design margin moved, dashed under the real one (which wins a shared
  // cell's colour).
  if (!cv.shifted_level1.empty()) {
    std::vector<std::pair<double, double>> dots;
    for (const hq::ChartPoint& p : cv.shifted_level1)
      dots.emplace_back(m.Px(p.x * kx), m.Py(p.y * ky));
    canvas.Polyline(dots, th.boundary1_shifted, 1, 2);
  }
  draw_boundary(chart.level1, th.boundary1, 2);
  // The domain limit, dotted.
  if (quick && domain_start * kx > xr.lo) {
    canvas.Line(m.Px(domain_start * kx), m.Py(yr.lo), m.Px(domain_start * kx), m.Py(yr.hi),
                th.axis_color, 1, 2);
  }
  if (quick && domain_end * kx < xr.hi) {
    canvas.Line(m.Px(domain_end * kx), m.Py(yr.lo), m.Px(domain_end * kx), m.Py(yr.hi),
                th.axis_color, 1, 2);
  } else if (!quick && domain_end * ky < yr.hi) {
    canvas.Line(m.Px(xr.lo), m.Py(domain_end * ky), m.Px(xr.hi), m.Py(domain_end * ky),
                th.axis_color, 1, 2);
  }

  auto clampx = [&](double px) { return std::clamp(px, 0.0, m.dot_w - 1.0); };
  auto clampy = [&](double py) { return std::clamp(py, 0.0, m.dot_h - 1.0); };
  // Trail of past iterations: a thin line through them, each point a 2x2 dot blob.
  if (!cv.trail.empty()) {
    for (std::size_t i = 0; i < cv.trail.size(); ++i) {
      const double px = clampx(m.Px(cv.trail[i].x * kx)), py = clampy(m.Py(cv.trail[i].y * ky));
      if (i > 0) {
        canvas.Line(clampx(m.Px(cv.trail[i - 1].x * kx)), clampy(m.Py(cv.trail[i - 1].y * ky)), px,
                    py, th.trail, 3, 1);
      }
      const int ix = static_cast<int>(std::lround(px)), iy = static_cast<int>(std::lround(py));
      for (int dy = 0; dy < 2; ++dy)
        for (int dx = 0; dx < 2; ++dx) canvas.Set(ix + dx, iy + dy, th.trail, 3);
    }
    if (cv.has_point) {
      canvas.Line(clampx(m.Px(cv.trail.back().x * kx)), clampy(m.Py(cv.trail.back().y * ky)),
                  clampx(m.Px(cv.point.x * kx)), clampy(m.Py(cv.point.y * ky)), th.trail, 3, 1);
    }
  }
  // Perpendicular from the point to the foot on the Level 1 boundary.
  if (cv.has_point && cv.has_foot) {
    canvas.Line(clampx(m.Px(cv.point.x * kx)), clampy(m.Py(cv.point.y * ky)),
                clampx(m.Px(cv.foot.x * kx)), clampy(m.Py(cv.foot.y * ky)), th.perpendicular, 4, 1);
  }
  canvas.Draw(v, plot.x, plot.y);

  // Cells reserved for the point and foot glyphs.
  auto cell_of = [&](hq::ChartPoint p, bool& clipped) {
    const double px = m.Px(p.x * kx), py = m.Py(p.y * ky);
    clipped = px < 0 || py < 0 || px > m.dot_w - 1 || py > m.dot_h - 1;
    return Placed{static_cast<int>(std::lround(clampx(px))) / 2,
                  static_cast<int>(std::lround(clampy(py))) / 4};
  };
  bool point_clipped = false, foot_clipped = false;
  Placed pc, fc;
  if (cv.has_point) pc = cell_of(cv.point, point_clipped);
  if (cv.has_point && cv.has_foot) fc = cell_of(cv.foot, foot_clipped);

  // Region labels where the whole label fits inside its region on empty cells, as central as
  // possible.
  for (int L = 1; L <= kOffChart; ++L) {
    const std::string long_label = L == kOffChart ? "off chart" : fmt::format("Level {}", L);
    const std::string short_label = L == kOffChart ? "off" : fmt::format("L{}", L);
    for (const std::string* label : {&long_label, &short_label}) {
      const int len = TextWidth(*label);
      int best_score = -1;
      Placed best;
      for (int r = 0; r < plot_rows; ++r)
        for (int c = 0; c + len <= plot_cols; ++c) {
          bool ok = true;
          for (int k = 0; k < len && ok; ++k) {
            ok = lv[static_cast<std::size_t>(r * plot_cols + c + k)] == L &&
                 !canvas.Any(c + k, r) && !(r == pc.row && c + k == pc.col) &&
                 !(r == fc.row && c + k == fc.col);
          }
          if (!ok) continue;
          auto same = [&](int rr, int cc) {
            return rr >= 0 && rr < plot_rows && cc >= 0 && cc < plot_cols &&
                   lv[static_cast<std::size_t>(rr * plot_cols + cc)] == L;
          };
          int up = 0, down = 0, left = 0, right = 0;
          while (up < 4 && same(r - up - 1, c) && same(r - up - 1, c + len - 1)) ++up;
          while (down < 4 && same(r + down + 1, c) && same(r + down + 1, c + len - 1)) ++down;
          while (left < 8 && same(r, c - left - 1)) ++left;
          while (right < 8 && same(r, c + len + right)) ++right;
          const int score = std::min(up, down) * 20 + std::min(left, right) * 2 + up + down;
          if (score > best_score) {
            best_score = score;
            best = {c, r};
          }
        }
      if (best_score >= 0) {
        for (int k = 0; k < len; ++k) {
          const Cell* under = v.Get(plot.x + best.col + k, plot.y + best.row);
          const Color bg = under ? under->style.bg : Color::kDefault;
          const Style ls = L == kOffChart ? th.dim : th.level[L];
          v.Set(plot.x + best.col + k, plot.y + best.row,
                static_cast<char32_t>((*label)[static_cast<std::size_t>(k)]), ls.OnBg(bg));
        }
        break;
      }
    }
  }

  // The shifted boundary's label ("L1-10%") on blank cells just beside it, nearest to its
  // right-hand end (away from the caps, where the labels of the regions go less often).
  if (!cv.shifted_level1.empty()) {
    const std::string label = fmt::format("L1-{}%", FormatShort(100 * cv.design_margin, 3));
    const int len = TextWidth(label);
    auto blank = [&](int c, int r) {
      if (c < 0 || r < 0 || c >= plot_cols || r >= plot_rows || canvas.Any(c, r)) return false;
      if ((r == pc.row && c == pc.col) || (r == fc.row && c == fc.col)) return false;
      const Cell* under = v.Get(plot.x + c, plot.y + r);
      return under && under->ch == U' ';
    };
    bool placed = false;
    for (auto it = cv.shifted_level1.rbegin(); it != cv.shifted_level1.rend() && !placed; ++it) {
      const int c0 = static_cast<int>(std::lround(clampx(m.Px(it->x * kx)))) / 2;
      const int r0 = static_cast<int>(std::lround(clampy(m.Py(it->y * ky)))) / 4;
      for (const auto& [dc, dr] : {std::pair{-len, 1}, std::pair{-len, -1}, std::pair{1, 1},
                                   std::pair{1, -1}, std::pair{-len - 1, 0}}) {
        bool ok = true;
        for (int k = 0; k < len && ok; ++k) ok = blank(c0 + dc + k, r0 + dr);
        if (!ok) continue;
        for (int k = 0; k < len; ++k) {
          const Cell* under = v.Get(plot.x + c0 + dc + k, plot.y + r0 + dr);
          const Color bg = under ? under->style.bg : Color::kDefault;
          v.Set(plot.x + c0 + dc + k, plot.y + r0 + dr,
                static_cast<char32_t>(label[static_cast<std::size_t>(k)]),
                Style{th.boundary1_shifted, bg, kNone});
        }
        placed = true;
        break;
      }
    }
  }

  // Axes: the y axis in the gutter's last column, the x axis on the tick row.
  const Style axis{th.axis_color, Color::kDefault, kNone};
  for (int r = 0; r < plot_rows; ++r) v.Set(gutter - 1, plot.y + r, gl.v, axis);
  for (double t : yt) {
    const int row = static_cast<int>(std::lround(m.Py(t))) / 4;
    if (row < 0 || row >= plot_rows) continue;
    v.Set(gutter - 1, plot.y + row, gl.tick_left, axis);
    v.TextRight(gutter - 1, plot.y + row, FormatFixed(t, ydec), th.tick);
  }
  if (has_xticks) {
    const int ty = plot.y + plot_rows;
    v.Set(gutter - 1, ty, gl.bl, axis);
    for (int c = 0; c < plot_cols; ++c) v.Set(gutter + c, ty, gl.h, axis);
    const std::vector<double> xt = NiceTicks(xr.lo, xr.hi, std::clamp(plot_cols / 9 + 1, 2, 9));
    const double xstep = xt.size() >= 2 ? xt[1] - xt[0] : 1.0;
    const int xdec = TickDecimals(xstep);
    int last_end = -1;
    for (double t : xt) {
      const int col = static_cast<int>(std::lround(m.Px(t))) / 2;
      if (col < 0 || col >= plot_cols) continue;
      const std::string label = FormatFixed(t, xdec);
      const int lw = TextWidth(label);
      int lx = gutter + col - lw / 2;
      lx = std::clamp(lx, gutter, W - lw);
      if (lx <= last_end) continue;
      // The labels sit on the axis rule, centred on their ticks.
      v.Text(lx, ty, label, th.tick);
      last_end = lx + lw;
    }
  }
  // Axis names whole: with their units where they fit, never run together (y left, x right on
  // one row when there is no row for the x name).
  const std::string xsym = Disp(AxisSymbol(chart.x.name), uni);
  const std::string ysym = Disp(AxisSymbol(chart.y.name), uni);
  const std::string xname = Disp(fmt::format("{} [{}]", xsym, chart.x.display_unit), uni);
  const std::string yname = Disp(fmt::format("{} [{}]", ysym, chart.y.display_unit), uni);
  if (has_xname && TextWidth(xname) <= plot_cols) {
    v.TextCentered(gutter, plot_cols, plot.y + plot_rows + 1, xname, th.axis_name);
  } else if (has_xname && TextWidth(xsym) <= plot_cols) {
    v.TextCentered(gutter, plot_cols, plot.y + plot_rows + 1, xsym, th.axis_name);
  }
  if (has_yname) {
    std::string y_label, x_label;
    for (const auto& [yl, xl] :
         {std::pair{yname, xname}, std::pair{yname, xsym}, std::pair{ysym, xsym},
          std::pair{yname, std::string()}, std::pair{ysym, std::string()}}) {
      if (has_xname && !xl.empty()) continue;  // the x name has its own row
      const int need = TextWidth(yl) + (xl.empty() ? 0 : 2 + TextWidth(xl));
      if (need <= W) {
        y_label = yl;
        x_label = xl;
        break;
      }
    }
    if (!y_label.empty()) v.Text(0, 0, y_label, th.axis_name, W);
    if (!x_label.empty()) v.TextRight(W, 0, x_label, th.axis_name);
  }

  // The foot and the point on top of everything.
  if (cv.has_point && cv.has_foot && !(fc.col == pc.col && fc.row == pc.row)) {
    const Cell* under = v.Get(plot.x + fc.col, plot.y + fc.row);
    v.Set(plot.x + fc.col, plot.y + fc.row, gl.foot,
          th.foot.OnBg(under ? under->style.bg : Color::kDefault));
  }
  if (cv.has_point) {
    const Cell* under = v.Get(plot.x + pc.col, plot.y + pc.row);
    char32_t glyph = gl.point;
    if (point_clipped) {
      const double px = m.Px(cv.point.x * kx), py = m.Py(cv.point.y * ky);
      glyph = px > m.dot_w - 1 ? gl.right : px < 0 ? gl.left : py < 0 ? gl.up : gl.down;
    }
    Style ps = th.level[std::clamp(cv.level, 0, 3)];
    if (stale) ps = th.dim.With(kBold);
    v.Set(plot.x + pc.col, plot.y + pc.row, glyph,
          ps.OnBg(under ? under->style.bg : Color::kDefault));
  }
}

Size ChartGridShape(int n_charts) {
  int cols = 1;
  while (cols * cols < n_charts) ++cols;
  const int rows = std::max(1, (n_charts + cols - 1) / cols);
  return {cols, rows};
}

bool ChartGridFits(Size area, Frame frame, int n_charts) {
  const Size grid = ChartGridShape(n_charts);
  const int cell_w = area.w / grid.w, cell_h = area.h / grid.h;
  const int inner_w = cell_w - (frame == Frame::kBox ? 2 : 1);
  const int inner_h = cell_h - (frame == Frame::kBox ? 2 : 1);
  // Rows: the y axis name, six of plot, the tick row and the read-out; columns for the shortest
  // read-out ("19.7,2.93 L1 g -0.238") and a plot beside the tick labels.
  return inner_h >= 9 && inner_w >= 22;
}

ChartPage ChartPageOf(const Snapshot& s, Size area, Frame frame) {
  ChartPage page;
  page.total = static_cast<int>(s.charts.size());
  if (page.total == 0) return page;
  // The largest grid that fits, of at most every chart; one chart in the single layout.
  page.per_page = 1;
  if (s.chart_layout == ChartLayout::kGrid) {
    for (int k = page.total; k > 1; --k) {
      if (ChartGridFits(area, frame, k)) {
        page.per_page = k;
        break;
      }
    }
  }
  page.grid = ChartGridShape(page.per_page);
  const int focused = std::clamp(s.focused_chart, 0, page.total - 1);
  page.first = focused / page.per_page * page.per_page;
  page.count = std::min(page.per_page, page.total - page.first);
  return page;
}

void DrawChartArea(const Snapshot& s, CellView view, Frame frame) {
  const ChartPage page = ChartPageOf(s, {view.width(), view.height()}, frame);
  if (page.total == 0) return;
  const int focused = std::clamp(s.focused_chart, 0, page.total - 1);
  auto position_of = [&](int i) {
    return page.paged() ? ChartPosition{i + 1, page.total} : ChartPosition{};
  };
  if (page.per_page == 1) {
    DrawChartPanel(s, s.charts[static_cast<std::size_t>(focused)], view, frame, true, {},
                   position_of(focused));
    return;
  }
  const Rect all = view.local();
  auto cell_of = [&](int i) {
    const int k = i - page.first;
    return GridCell(all, page.grid.w, page.grid.h, k % page.grid.w, k / page.grid.w);
  };
  // The charts read alike: the same title form and read-out form (the most abbreviated one any of
  // them needs).
  ChartPanelForms forms;
  for (int i = page.first; i < page.first + page.count; ++i) {
    const Rect cell = cell_of(i);
    const ChartView& cv = s.charts[static_cast<std::size_t>(i)];
    forms.title = std::max(forms.title, PlanTitle(s, cv, cell.w, frame, 0, position_of(i)).form);
    if (cv.has_point) {
      forms.readout = std::max(forms.readout,
                               ReadoutForm(cv, ReadoutWidth(cell.w, frame), s.display.unicode, 0));
    }
  }
  for (int i = page.first; i < page.first + page.count; ++i) {
    DrawChartPanel(s, s.charts[static_cast<std::size_t>(i)], view.Sub(cell_of(i)), frame,
                   i == focused, forms, position_of(i));
  }
}

}  // namespace rotorhq::ui
