// The report's ADS-33 chart SVG (src/report_chart_svg.cpp): the symbol and data of the design's
// point follow its Level, the region labels sit where the chart library gives that Level, the axes
// widen to hold a point off the drawn range, and the text alternative says where the design is.
#include <gtest/gtest.h>

#include <regex>
#include <string>

#include "core/hq/chart.hpp"
#include "sessions/spec_file.hpp"
#include "src/html_report.hpp"

namespace rotorhq::cli {
namespace {

const hq::ChartSet& Charts() {
  static const hq::ChartSet charts = sessions::LoadBuiltInSpec();
  return charts;
}

ui::ChartView ViewAt(const std::string& id, hq::ChartPoint p) {
  ui::ChartView v;
  v.chart = Charts().Get(id);
  v.short_title = "Roll quickness, TA&T";
  v.has_point = true;
  v.point = p;
  v.level = hq::Level(v.chart, p).level;
  v.g = -0.25;
  return v;
}

double Attr(const std::string& svg, const std::string& element_class, const std::string& name) {
  const std::regex re("class=\"" + element_class + "\"[^>]*" + name + "=\"([^\"]+)\"");
  std::smatch m;
  if (!std::regex_search(svg, m, re)) return std::nan("");
  return std::stod(m[1]);
}

TEST(ReportChartSvg, PointSymbolAndDataFollowTheLevel) {
  const hq::Chart& c = Charts().Get("roll-quickness-tat");
  // Level 1 well above the Level 1 boundary, Level 3 below the Level 2 boundary.
  const double x = 20 / 57.29577951308232;
  const hq::ChartPoint l1{x, 2.8}, l3{x, 0.3};
  ASSERT_EQ(hq::Level(c, l1).level, 1);
  ASSERT_EQ(hq::Level(c, l3).level, 3);
  const std::string a = ChartSvg(ViewAt(c.id, l1), "t1");
  const std::string b = ChartSvg(ViewAt(c.id, l3), "t3");
  EXPECT_NE(a.find("<circle class=\"hq-point\""), std::string::npos) << "Level 1 is a circle";
  EXPECT_NE(b.find("<rect class=\"hq-point\""), std::string::npos) << "Level 3 is a square";
  EXPECT_DOUBLE_EQ(Attr(a, "hq-point", "data-x"), l1.x * c.x.display_per_unit);
  EXPECT_DOUBLE_EQ(Attr(a, "hq-point", "data-y"), l1.y * c.y.display_per_unit);
  EXPECT_EQ(Attr(a, "hq-point", "data-level"), 1);
  EXPECT_EQ(Attr(b, "hq-point", "data-level"), 3);
  EXPECT_NE(a.find("Level 1 (●"), std::string::npos) << "the legend names the symbols";
  // The text alternative says where the design is, in words.
  EXPECT_NE(a.find("<desc id=\"t1-desc\">The design is at Δφ_min = 20 deg"), std::string::npos)
      << a;
  EXPECT_NE(a.find("aria-labelledby=\"t1-title t1-desc\""), std::string::npos);
  // Ids are prefixed (several charts share one page).
  EXPECT_EQ(a.find("id=\"t3"), std::string::npos);
}

TEST(ReportChartSvg, RegionLabelsLieInTheirLevel) {
  for (const char* id : {"roll-quickness-tat", "pitch-bandwidth-tat", "yaw-bandwidth-tat"}) {
    const hq::Chart& c = Charts().Get(id);
    const std::string svg = ChartSvg(
        ViewAt(id, {0.5 * (c.x.drawn_min + c.x.drawn_max), 0.5 * (c.y.drawn_min + c.y.drawn_max)}),
        "r");
    // Pixel -> chart coordinates from the plot area (the drawn range, as the point is inside it).
    const double x0 = Attr(svg, "plot-area", "data-x-min"),
                 x1 = Attr(svg, "plot-area", "data-x-max");
    const double y0 = Attr(svg, "plot-area", "data-y-min"),
                 y1 = Attr(svg, "plot-area", "data-y-max");
    const std::regex label(
        "class=\"level-label\" x=\"([0-9.]+)\" y=\"([0-9.]+)\"[^>]*>Level ([123])<");
    int found = 0;
    for (auto it = std::sregex_iterator(svg.begin(), svg.end(), label);
         it != std::sregex_iterator(); ++it) {
      const double px = std::stod((*it)[1]), py = std::stod((*it)[2]);
      const int level = std::stoi((*it)[3]);
      // The plot area: x 72..528, y 44..344 (report_chart_svg.cpp).
      const double X = (x0 + (px - 72) / 456 * (x1 - x0)) / c.x.display_per_unit;
      const double Y = (y0 + (344 - py) / 300 * (y1 - y0)) / c.y.display_per_unit;
      EXPECT_EQ(hq::Level(c, {X, Y}).level, level) << id << " label Level " << level;
      ++found;
    }
    EXPECT_EQ(found, c.level2 ? 3 : 2) << id;
  }
}

TEST(ReportChartSvg, AxesWidenToHoldAPointOffTheDrawnRange) {
  const hq::Chart& c = Charts().Get("roll-bandwidth-tat");
  const hq::ChartPoint far{c.x.drawn_max * 1.6, 0.5 * c.y.drawn_max};
  const std::string svg = ChartSvg(ViewAt(c.id, far), "w");
  EXPECT_GE(Attr(svg, "plot-area", "data-x-max"), far.x * c.x.display_per_unit);
  EXPECT_DOUBLE_EQ(Attr(svg, "plot-area", "data-x-min"), c.x.drawn_min * c.x.display_per_unit);
}

TEST(ReportChartSvg, NoPointSaysWhy) {
  ui::ChartView v = ViewAt("roll-quickness-tat", {0.3, 2.0});
  v.has_point = false;
  v.note = "trim did not converge";
  const std::string svg = ChartSvg(v, "n");
  EXPECT_EQ(svg.find("hq-point"), std::string::npos);
  EXPECT_NE(svg.find("no point: trim did not converge"), std::string::npos);
  EXPECT_EQ(Exact(std::nan("")), "");
  EXPECT_EQ(std::stod(Exact(0.1 + 0.2)), 0.1 + 0.2) << "full precision";
}

}  // namespace
}  // namespace rotorhq::cli
