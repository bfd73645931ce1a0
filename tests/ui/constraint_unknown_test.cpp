// A constraint that cannot be evaluated (a rotor mode that is not identified) is shown as unknown
// in the constraints panel: the unknown symbol, no margin, "unknown" as its value, kept among the
// rows shown when the panel is too short for all of them, and never counted as satisfied.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <sstream>

#include "tests/ui/synthetic_snapshot.hpp"
#include "tests/ui/test_support.hpp"
#include "ui/model/snapshot_builder.hpp"
#include "ui/render/render.hpp"

namespace rotorhq::ui {
namespace {

TEST(ConstraintUnknown, RowsFromAnEvaluationWithAnUnknownConstraint) {
  Evaluation ev = *testing::DefaultEvaluation();
  ConstraintValue& c = ev.constraints[kFlapRegressiveStability];
  c.known = false;
  c.feasible = false;
  c.value = -7.9;  // the best guess, which must not be shown
  c.detail = "unknown: the flap regressive mode is not identified: no mode of its own carries 20 %";
  Problem p;
  p.charts = testing::BuiltInCharts();
  const auto rows = ConstraintRows(p, ev, OptimizerSettings{});
  const ConstraintRow& r = rows[kFlapRegressiveStability];
  EXPECT_EQ(r.state, ConstraintState::kUnknown);
  EXPECT_TRUE(std::isnan(r.g));
  EXPECT_EQ(r.value_text, "unknown");
  EXPECT_NE(r.detail.find("not identified"), std::string::npos);
  EXPECT_EQ(rows[kLagRegressiveStability].state, ConstraintState::kSatisfied);
}

TEST(ConstraintUnknown, PanelShowsItAsUnknownAndKeepsItInView) {
  Snapshot s = testing::SyntheticSnapshot();
  ConstraintRow& r = s.constraints[kFlapRegressiveStability];
  r.g = std::numeric_limits<double>::quiet_NaN();
  r.state = ConstraintState::kUnknown;
  r.value_text = "unknown";
  r.detail = "unknown: the flap regressive mode is not identified";
  // Short enough that most rows are hidden behind "N more".
  for (const Size size : {Size{60, 8}, Size{120, 20}}) {
    const std::string text = RenderPanel(PanelId::kConstraints, s, size, Frame::kBox).ToText();
    std::istringstream lines(text);
    std::string line, row;
    while (std::getline(lines, line)) {
      if (line.find("flap regr") != std::string::npos) row = line;
    }
    ASSERT_FALSE(row.empty()) << text;
    EXPECT_NE(row.find("?"), std::string::npos) << row;
    EXPECT_EQ(row.find("✓"), std::string::npos) << row;
    EXPECT_EQ(row.find("7.9"), std::string::npos) << row;
    if (size.h == 8) {
      EXPECT_EQ(text.find("all satisfied"), std::string::npos) << text;
    }
  }
}

}  // namespace
}  // namespace rotorhq::ui
