// The study view (T): what it says without a study, the map it draws from a study's CSV (the
// current design, the g = 0 contour, the Level colours), the Monte Carlo histogram, and a study run
// from the workbench on its worker thread, its summary taken into the document.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <thread>

#include "core/optimize/study.hpp"
#include "sessions/study_file.hpp"
#include "tests/ui/bench.hpp"
#include "ui/model/study_table.hpp"
#include "ui/panels/panels.hpp"
#include "ui/panels/screen.hpp"

namespace rotorhq::ui {
namespace {

std::string Folder(const std::string& name) {
  const std::string dir = ::testing::TempDir() + name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

// A 4 x 3 grid over k_beta x k_zeta whose g (of constraint "c") is k_beta - 80000 scaled: the left
// half meets it, the right half not; the Level follows the sign.
sessions::SessionStudy WriteGrid(const std::string& dir) {
  sessions::SessionStudy st;
  st.spec.name = "map";
  st.spec.kind = StudyKind::kGrid;
  st.spec.csv = "map.csv";
  st.spec.variables = {{"k_beta", 50000, 110000, 4}, {"k_zeta", 100000, 200000, 3}};
  const StudyPlan plan(st.spec, DesignBounds::Default());
  std::ofstream out(dir + "/map.csv");
  out << "index,k_beta,k_zeta,status,feasible,level,objective,control_effort_deg2_s,violation,g:c,"
         "level:c,message\n";
  for (long long i = 0; i < plan.size(); ++i) {
    StudyRow r;
    r.index = i;
    r.inputs = plan.Inputs(i);
    r.status = "ok";
    r.evaluated = true;
    const double g = (r.inputs[0] - 80000) / 60000;
    r.feasible = g <= 0;
    r.level = g <= 0 ? 1 : 2;
    r.objective = 10 + g;
    r.g = {g};
    r.levels = {r.level};
    out << StudyCsvLine(r) << "\n";
  }
  return st;
}

TEST(StudyView, WithoutAStudyItSaysHowToMakeOne) {
  testing::Bench b(NewDocument(), "", testing::BenchSetup());
  b.Keys("T");
  const Snapshot s = b.Snap();
  ASSERT_TRUE(s.study.visible);
  EXPECT_NE(s.study.empty_note.find("has no study"), std::string::npos) << s.study.empty_note;
  b.Keys("r");  // an unsaved session has no folder for the rows
  EXPECT_NE(b.Message().find("save the session first"), std::string::npos) << b.Message();
  b.Keys("T");
  EXPECT_FALSE(b.Snap().study.visible);
}

TEST(StudyView, AGridIsAMapWithTheDesignAndTheContour) {
  const std::string dir = Folder("rotorhq_study_view_map");
  WorkbenchDocument doc = NewDocument();
  doc.studies = {WriteGrid(dir)};
  doc.design[kFlapStiffness] = 60000;
  doc.design[kLagStiffness] = 150000;
  testing::Bench b(doc, dir + "/s.json", testing::BenchSetup().Screen({100, 30}));
  b.Keys("T");
  Snapshot s = b.Snap();
  ASSERT_TRUE(s.study.visible);
  EXPECT_TRUE(s.study.empty_note.empty()) << s.study.empty_note;
  ASSERT_TRUE(s.study.map);
  EXPECT_EQ(s.study.nx, 4);
  EXPECT_EQ(s.study.ny, 3);
  ASSERT_EQ(s.study.points.size(), 12u);
  ASSERT_TRUE(s.study.current);
  EXPECT_EQ(s.study.current->first, 60000);
  EXPECT_NE(s.study.quantity.find("g of c"), std::string::npos) << s.study.quantity;
  b.Keys("c");  // after the last constraint: the objective
  EXPECT_NE(b.Snap().study.quantity.find("objective"), std::string::npos);
  b.Keys("c");
  s = b.Snap();
  // Half the grid's points violate c.
  EXPECT_NE(std::find(s.study.lines.begin(), s.study.lines.end(), "violated at 6 (50.0 %)"),
            s.study.lines.end());
  const std::string text = Render(s, 100, 30).ToText();
  EXPECT_NE(text.find("\"map\""), std::string::npos) << text;
  EXPECT_NE(text.find("●"), std::string::npos) << text;  // the design
  EXPECT_NE(text.find("k_beta (N·m/rad)"), std::string::npos) << text;
  // The contour: Braille dots in the plot where g changes sign (k_beta = 80000, a third of the way).
  bool braille = false;
  for (std::size_t i = 0; i + 2 < text.size(); ++i) {
    braille = braille || (static_cast<unsigned char>(text[i]) == 0xE2 &&
                          (static_cast<unsigned char>(text[i + 1]) & 0xFC) == 0xA0);
  }
  EXPECT_TRUE(braille) << text;
}

TEST(StudyView, AStudyRunsFromTheWorkbenchAndItsSummaryEntersTheDocument) {
  const std::string dir = Folder("rotorhq_study_view_run");
  WorkbenchDocument doc = NewDocument();
  sessions::SessionStudy st;
  st.spec.name = "tiny";
  st.spec.kind = StudyKind::kGrid;
  st.spec.csv = "tiny.csv";
  st.spec.variables = {{"k_beta", 60000, 90000, 2}, {"k_zeta", 120000, 180000, 2}};
  doc.studies = {st};
  testing::Bench b(doc, dir + "/s.json", testing::BenchSetup());
  b.Keys("Tr");
  EXPECT_NE(b.Message().find("study \"tiny\" running"), std::string::npos) << b.Message();
  for (int i = 0; i < 1200 && !b.ctl->workbench().studies()[0].summary.contains("done"); ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    b.ctl->Poll();
  }
  const auto& summary = b.ctl->workbench().studies()[0].summary;
  ASSERT_TRUE(summary.contains("done")) << b.Message();
  EXPECT_EQ(summary["done"], 4);
  EXPECT_TRUE(b.ctl->workbench().modified());
  EXPECT_NE(b.Message().find("4 points computed"), std::string::npos) << b.Message();
  // The rows are those of the command line's run: the evaluation of each point.
  const StudyTable t = LoadStudyTable(dir + "/tiny.csv");
  ASSERT_TRUE(t.error.empty()) << t.error;
  ASSERT_EQ(t.x.size(), 4u);
  EXPECT_EQ(t.status[3], "ok");
  Design d = DefaultDesign();
  d[kFlapStiffness] = 90000;
  d[kLagStiffness] = 180000;
  const Evaluation ev = Evaluate(*b.ctl->workbench().problem(), d);
  ASSERT_TRUE(ev.ok());
  EXPECT_EQ(t.g[3][0], ev.constraints[0].value);
  EXPECT_TRUE(b.Snap().study.map);
}

}  // namespace
}  // namespace rotorhq::ui
