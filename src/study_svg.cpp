#include "src/study_svg.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "src/cli_common.hpp"
#include "src/svg.hpp"

namespace rotorhq::cli {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// Categories of a point: 0 no value, 1-3 its constraint's ADS-33 Level, 4 and 5 met and violated
// where the constraint has no Level there (stability margins, or a point off the chart).
constexpr int kCategories = 6;
const char* const kLevelFill[kCategories] = {"#bdbdbd", "#66bb6a", "#ffca28",
                                             "#ef5350", "#a5d6a7", "#b39ddb"};
const char* const kLevelName[kCategories] = {"no value", "Level 1",           "Level 2",
                                             "Level 3",  "g <= 0 (no Level)", "g > 0 (no Level)"};

std::string AxisLabel(const std::string& name) {
  if (const auto i = FindDesignVariable(name)) {
    return fmt::format("{} ({})", name, DesignTable()[*i].unit);
  }
  return name;
}

// The category a point is drawn with (kLevelName).
int LevelOf(double g, int level) {
  if (!std::isfinite(g)) return 0;
  if (level > 0) return std::min(level, 3);
  return g <= 0 ? 4 : 5;
}

}  // namespace

std::string StudySvg(const sessions::SessionStudy& study, const ui::StudyTable& t,
                     const std::string& constraint, const Design& current,
                     const std::string& id_prefix) {
  if (!t.error.empty())
    throw UsageError(fmt::format("No picture of study \"{}\": {}.", study.spec.name, t.error));
  std::size_t c = 0;
  if (!constraint.empty()) {
    const auto it = std::find(t.constraints.begin(), t.constraints.end(), constraint);
    if (it == t.constraints.end()) {
      std::string names;
      for (const std::string& n : t.constraints) names += (names.empty() ? "" : ", ") + n;
      throw UsageError(
          fmt::format("--svg-constraint \"{}\" is not a constraint of the study's CSV "
                      "(it has: {}).",
                      constraint, names));
    }
    c = static_cast<std::size_t>(it - t.constraints.begin());
  }
  if (t.constraints.empty()) throw UsageError("The study's CSV has no constraint columns.");
  const std::string& id = t.constraints[c];
  const StudySpec& spec = study.spec;
  svg::Figure fig;
  fig.id_prefix = id_prefix;
  fig.panel_width = 620;
  fig.panel_height = 460;
  svg::Plot plot;
  std::size_t evaluated = 0, violated = 0, beyond = 0;
  for (std::size_t r = 0; r < t.x.size(); ++r) {
    const double g = t.g[r][c];
    if (!std::isfinite(g)) continue;
    ++evaluated;
    violated += g > 0;
    beyond += t.level[r][c] > 1;
  }
  fig.title = fmt::format("Study \"{}\" ({}): {}", spec.name, ToString(spec.kind), id);
  fig.caption =
      fmt::format("{} of {} points evaluated; g > 0 (violated) at {}, beyond Level 1 at {}",
                  evaluated, t.x.size(), violated, beyond);
  if (spec.kind == StudyKind::kMonteCarlo) {
    std::vector<double> v;
    for (std::size_t r = 0; r < t.x.size(); ++r) {
      if (std::isfinite(t.g[r][c])) v.push_back(t.g[r][c]);
    }
    if (v.empty())
      throw UsageError(fmt::format("No point of study \"{}\" has a value of {}.", spec.name, id));
    double lo = std::min(0.0, *std::min_element(v.begin(), v.end()));
    double hi = std::max(0.0, *std::max_element(v.begin(), v.end()));
    if (!(hi > lo)) hi = lo + 1;
    const int bins = 30;
    std::vector<int> count(bins, 0);
    for (double x : v)
      ++count[static_cast<std::size_t>(
          std::clamp(static_cast<int>((x - lo) / (hi - lo) * bins), 0, bins - 1))];
    bool shown[2] = {false, false};
    for (int b = 0; b < bins; ++b) {
      if (!count[static_cast<std::size_t>(b)]) continue;
      const double x0 = lo + (hi - lo) * b / bins, x1 = lo + (hi - lo) * (b + 1) / bins;
      const bool bad = 0.5 * (x0 + x1) > 0;
      svg::Region bar;
      bar.x = {x0, x1, x1, x0};
      bar.y = {0, 0, static_cast<double>(count[static_cast<std::size_t>(b)]),
               static_cast<double>(count[static_cast<std::size_t>(b)])};
      bar.fill = bad ? kLevelFill[3] : kLevelFill[1];
      bar.opacity = 0.8;
      if (!shown[bad]) bar.label = bad ? "g > 0: violated" : "g <= 0: met";
      shown[bad] = true;
      plot.regions.push_back(bar);
    }
    const int top = *std::max_element(count.begin(), count.end());
    plot.series.push_back(
        {.label = "g = 0", .x = {0, 0}, .y = {0, 1.05 * top}, .color = "#000000", .dashed = true});
    plot.x = {fmt::format("g of {}", id), false, lo - 0.02 * (hi - lo), hi + 0.02 * (hi - lo)};
    plot.y = {"points", false, 0.0, 1.1 * top};
    plot.title = fmt::format("{} draws: P(violated) = {:.3f}", v.size(),
                             static_cast<double>(violated) / t.x.size());
    fig.panels.push_back(plot);
    return svg::Render(fig);
  }
  if (spec.variables.size() < 2) {
    throw UsageError(fmt::format("Study \"{}\" varies one variable: a map needs two.", spec.name));
  }
  const StudyVariable& vx = spec.variables[0];
  const StudyVariable& vy = spec.variables[1];
  plot.x = {AxisLabel(vx.name), false, vx.lower, vx.upper};
  plot.y = {AxisLabel(vy.name), false, vy.lower, vy.upper};
  plot.title =
      spec.variables.size() > 2
          ? fmt::format("{} over {} and {} (the other inputs projected)", id, vx.name, vy.name)
          : fmt::format("{} over {} and {}", id, vx.name, vy.name);
  bool shown[kCategories] = {};
  const bool grid = spec.kind == StudyKind::kGrid && spec.variables.size() == 2 &&
                    t.x.size() == static_cast<std::size_t>(StudyPointCount(spec));
  if (grid) {
    const int nx = vx.count, ny = vy.count;
    const double dx = (vx.upper - vx.lower) / (nx - 1), dy = (vy.upper - vy.lower) / (ny - 1);
    auto g_at = [&](int i, int j) { return t.g[static_cast<std::size_t>(i * ny + j)][c]; };
    for (int i = 0; i < nx; ++i) {
      for (int j = 0; j < ny; ++j) {
        const std::size_t r = static_cast<std::size_t>(i * ny + j);
        const int level = LevelOf(t.g[r][c], t.level[r][c]);
        const double x = t.x[r][0], y = t.x[r][1];
        svg::Region cell;
        cell.x = {x - dx / 2, x + dx / 2, x + dx / 2, x - dx / 2};
        cell.y = {y - dy / 2, y - dy / 2, y + dy / 2, y + dy / 2};
        cell.fill = kLevelFill[level];
        cell.opacity = 0.75;
        if (!shown[level]) cell.label = kLevelName[level];
        shown[level] = true;
        plot.regions.push_back(cell);
      }
    }
    // g = 0 by marching squares over the grid's cells: segments, broken by NaN.
    svg::Series contour;
    contour.label = "g = 0";
    contour.color = "#1b5e20";
    contour.line_width = 2.5;
    for (int i = 0; i + 1 < nx; ++i) {
      for (int j = 0; j + 1 < ny; ++j) {
        const double x0 = vx.lower + i * dx, y0 = vy.lower + j * dy;
        const double g[4] = {g_at(i, j), g_at(i + 1, j), g_at(i + 1, j + 1), g_at(i, j + 1)};
        const double px[4] = {x0, x0 + dx, x0 + dx, x0}, py[4] = {y0, y0, y0 + dy, y0 + dy};
        std::vector<std::pair<double, double>> cuts;
        for (int e = 0; e < 4; ++e) {
          const double a = g[e], b = g[(e + 1) % 4];
          if (!std::isfinite(a) || !std::isfinite(b) || (a > 0) == (b > 0)) continue;
          const double s = a / (a - b);
          cuts.emplace_back(px[e] + s * (px[(e + 1) % 4] - px[e]),
                            py[e] + s * (py[(e + 1) % 4] - py[e]));
        }
        for (std::size_t k = 0; k + 1 < cuts.size(); k += 2) {
          contour.x.insert(contour.x.end(), {cuts[k].first, cuts[k + 1].first, kNaN});
          contour.y.insert(contour.y.end(), {cuts[k].second, cuts[k + 1].second, kNaN});
        }
      }
    }
    if (!contour.x.empty()) plot.series.push_back(contour);
  } else {
    for (int level = 0; level < kCategories; ++level) {
      svg::Series pts;
      pts.label = kLevelName[level];
      pts.color = kLevelFill[level];
      pts.line = false;
      pts.marker = svg::Marker::kCircle;
      for (std::size_t r = 0; r < t.x.size(); ++r) {
        if (LevelOf(t.g[r][c], t.level[r][c]) != level) continue;
        pts.x.push_back(t.x[r][0]);
        pts.y.push_back(t.x[r][1]);
      }
      if (!pts.x.empty()) plot.series.push_back(pts);
    }
  }
  const auto ix = FindDesignVariable(vx.name), iy = FindDesignVariable(vy.name);
  if (ix && iy) {
    svg::Series design;
    design.label = "current design";
    design.x = {current[*ix]};
    design.y = {current[*iy]};
    design.color = "#000000";
    design.line = false;
    design.marker = svg::Marker::kDiamond;
    design.marker_size = 6;
    plot.series.push_back(design);
  }
  fig.panels.push_back(plot);
  return svg::Render(fig);
}

}  // namespace rotorhq::cli
