// A study's CSV as runs write, resume and finish it, and the studies a session keeps.
#include "sessions/study_file.hpp"

#include <gtest/gtest.h>

#include "sessions/safe_file.hpp"
#include "sessions/session.hpp"
#include "tests/sessions/test_files.hpp"

namespace rotorhq::sessions {
namespace {

using testing::TempDir;
using testing::WriteFile;

StudySpec Lhs() {
  StudySpec s;
  s.name = "lhs";
  s.kind = StudyKind::kLhs;
  s.csv = "lhs.csv";
  s.points = 6;
  s.variables = {{"k_beta", 50000, 110000, 0}};
  return s;
}

// A row of point i of `plan` (what RunStudyPoint would give, without the model).
std::string Row(const StudyPlan& plan, long long i) {
  StudyRow r;
  r.index = i;
  r.inputs = plan.Inputs(i);
  r.status = "ok";
  r.evaluated = true;
  r.feasible = i % 2 == 0;
  r.level = 1 + static_cast<int>(i % 2);
  r.objective = 10.0 + static_cast<double>(i);
  r.g = {-0.5 + 0.2 * static_cast<double>(i)};
  r.levels = {r.level};
  return StudyCsvLine(r);
}

const char* kHeader = "index,k_beta,status,feasible,level,objective,control_effort_deg2_s,violation,"
                      "g:c,level:c,message";

TEST(StudyCsv, ResumeKeepsTheRowsDropsATornLineAndFinishSortsByIndex) {
  TempDir dir;
  const std::string path = dir / "lhs.csv";
  const StudyPlan plan(Lhs(), DesignBounds::Default());
  {
    StudyCsvWriter w(path, kHeader, plan, StudyCsvMode::kNew, "b1");
    w.Append(3, Row(plan, 3));
    w.Append(1, Row(plan, 1));
  }
  // A kill in the middle of writing point 4's row.
  {
    std::string text = ReadWholeFile(path, "csv");
    text += Row(plan, 4).substr(0, 12);
    WriteFile(path, text);
  }
  EXPECT_THROW(StudyCsvWriter(path, kHeader, plan, StudyCsvMode::kNew, "b1"), FileError);
  // Rows computed for another design, aircraft or problem are not resumed.
  try {
    StudyCsvWriter other(path, kHeader, plan, StudyCsvMode::kResume, "b2");
    ADD_FAILURE() << "rows of another basis were resumed";
  } catch (const FileError& e) {
    EXPECT_NE(std::string(e.what()).find("computed for another design"), std::string::npos) << e.what();
  }
  StudyCsvWriter w(path, kHeader, plan, StudyCsvMode::kResume, "b1");
  EXPECT_EQ(w.done(), (std::set<long long>{1, 3}));
  EXPECT_EQ(w.resumed_rows(), 2u);
  EXPECT_TRUE(w.dropped_torn_line());
  for (long long i : {5, 0, 4, 2}) w.Append(i, Row(plan, i));
  const StudyCsvRows rows = w.Finish();
  std::string expected = std::string(kHeader) + "\n";
  for (long long i = 0; i < 6; ++i) expected += Row(plan, i) + "\n";
  EXPECT_EQ(ReadWholeFile(path, "csv"), expected);
  EXPECT_EQ(rows.lines.size(), 6u);

  const nlohmann::json s = StudySummary(plan.spec(), 6, ReadStudyCsv(path), {});
  EXPECT_EQ(s["done"], 6);
  EXPECT_EQ(s["feasible"], 3);
  EXPECT_EQ(s["level1"], 3);
  EXPECT_EQ(s["best"]["index"], 0);  // the lowest objective of the feasible rows
  EXPECT_EQ(s["constraints"]["c"]["violated"], 3);  // g = 0.1, 0.3, 0.5
  EXPECT_DOUBLE_EQ(s["constraints"]["c"]["max_g"].get<double>(), 0.5);
  // g rises with the index and so with k_beta? Not necessarily (LHS order); the ranking has the one
  // input with a coefficient of magnitude at most 1.
  ASSERT_EQ(s["sensitivity"]["g:c"].size(), 1u);
  EXPECT_LE(std::abs(s["sensitivity"]["g:c"][0]["coefficient"].get<double>()), 1.0 + 1e-12);
}

TEST(StudyCsv, ResumeRefusesAnotherStudysRowsAndLeavesTheFile) {
  TempDir dir;
  const std::string path = dir / "x.csv";
  const StudyPlan plan(Lhs(), DesignBounds::Default());
  StudySpec other = Lhs();
  other.seed = 99;
  const StudyPlan moved(other, DesignBounds::Default());
  const std::string text = std::string(kHeader) + "\n" + Row(moved, 2) + "\n";
  WriteFile(path, text);
  WriteFile(path + ".basis", "rotorhq study basis b1\n");
  try {
    StudyCsvWriter w(path, kHeader, plan, StudyCsvMode::kResume, "b1");
    ADD_FAILURE() << "another seed's rows were resumed";
  } catch (const FileError& e) {
    EXPECT_NE(std::string(e.what()).find("line 2: point 2's inputs are not the ones"),
              std::string::npos)
        << e.what();
  }
  EXPECT_THROW(StudyCsvWriter(path, "index,other", plan, StudyCsvMode::kResume, "b1"), FileError);
  EXPECT_EQ(ReadWholeFile(path, "csv"), text);
  // A row short of fields, or with a word where a number goes, is not kept.
  for (const std::string& bad : {Row(plan, 2).substr(0, Row(plan, 2).rfind(',')),
                                 std::string(Row(plan, 2)).replace(Row(plan, 2).find(",ok,") + 4, 1, "x")}) {
    WriteFile(path, std::string(kHeader) + "\n" + bad + "\n");
    EXPECT_THROW(StudyCsvWriter(path, kHeader, plan, StudyCsvMode::kResume, "b1"), FileError) << bad;
  }
  // A file that is not a study CSV is not overwritten without --overwrite.
  WriteFile(path, "some notes\n");
  EXPECT_THROW(StudyCsvWriter(path, kHeader, plan, StudyCsvMode::kNew, "b1"), FileError);
  EXPECT_EQ(ReadWholeFile(path, "csv"), "some notes\n");
  // Two runs on one file at once: the second is refused.
  const std::string fresh = dir / "y.csv";
  StudyCsvWriter first(fresh, kHeader, plan, StudyCsvMode::kNew, "b1");
  EXPECT_THROW(StudyCsvWriter(fresh, kHeader, plan, StudyCsvMode::kOverwrite, "b1"), FileError);
}

TEST(StudyCsv, MonteCarloSummaryHasTheDistributionAndAnIntervalOnTheProbability) {
  const StudySpec mc{.name = "mc",
                     .kind = StudyKind::kMonteCarlo,
                     .variables = {},
                     .parameters = {{"ixx", Distribution::kNormal, 1433, 143}},
                     .points = 20,
                     .csv = "mc.csv"};
  const StudyPlan plan(mc, DesignBounds::Default());
  StudyCsvRows rows;
  rows.header = "index,ixx,status,feasible,level,objective,control_effort_deg2_s,violation,g:c,level:c,message";
  for (long long i = 0; i < 20; ++i) {
    StudyRow r;
    r.index = i;
    r.inputs = plan.Inputs(i);
    r.status = "ok";
    r.evaluated = true;
    r.feasible = true;
    r.level = 1;
    r.objective = 10.0 + static_cast<double>(i);
    r.g = {-1.0 + 0.05 * static_cast<double>(i)};  // -1 ... -0.05: never violated
    r.levels = {1};
    rows.lines.push_back(StudyCsvLine(r));
  }
  const nlohmann::json s = StudySummary(mc, 20, rows, {});
  const nlohmann::json& c = s["constraints"]["c"];
  EXPECT_NEAR(c["mean"].get<double>(), -0.525, 1e-12);
  EXPECT_NEAR(c["p50"].get<double>(), -0.525, 1e-12);
  EXPECT_NEAR(c["p05"].get<double>(), -1.0 + 0.05 * 0.95, 1e-12);  // 5 % of 19 steps
  // No violation in 20 draws: Wilson's 95 % upper end is z^2 / (n + z^2) = 0.1611, not 0.
  EXPECT_EQ(c["violated_ci95"][0].get<double>(), 0.0);
  EXPECT_NEAR(c["violated_ci95"][1].get<double>(), 3.8414588 / (20 + 3.8414588), 1e-6);
  EXPECT_EQ(s["probability_of_leaving_level1"].get<double>(), 0.0);
  EXPECT_NEAR(s["probability_of_leaving_level1_ci95"][1].get<double>(), 0.1611, 1e-4);
  EXPECT_NEAR(s["objective_distribution"]["mean"].get<double>(), 19.5, 1e-12);
}

TEST(StudySession, StudiesRoundTripThroughTheSessionFile) {
  Session s = MakePreset("bo105-hover");
  SessionStudy grid;
  grid.spec = Lhs();
  grid.spec.kind = StudyKind::kGrid;
  grid.spec.name = "map";
  grid.spec.variables = {{"k_beta", 50000, 110000, 5}, {"k_zeta", 100000, 200000, 3}};
  grid.spec.points = 0;
  grid.summary = {{"done", 15}, {"csv", "map.csv"}};
  SessionStudy mc;
  mc.spec.name = "robust";
  mc.spec.kind = StudyKind::kMonteCarlo;
  mc.spec.csv = "robust.csv";
  mc.spec.points = 100;
  mc.spec.seed = 12345;
  mc.spec.parameters = {{"ixx", Distribution::kNormal, 1433, 143.3},
                        {"hinge_offset", Distribution::kUniform, 0.005, 0.02}};
  SessionStudy ms;
  ms.spec = Lhs();
  ms.spec.name = "starts";
  ms.spec.kind = StudyKind::kMultistart;
  ms.spec.max_iterations = 7;
  s.studies = {grid, mc, ms};
  const std::string text = SerializeSession(s);
  EXPECT_NE(text.find("\"sd\": 143.3"), std::string::npos);
  EXPECT_NE(text.find("\"count\": 5"), std::string::npos);
  const ParsedSession back = ParseSession(text, "s.json");
  EXPECT_TRUE(back.warnings.empty());
  ASSERT_EQ(back.session.studies.size(), 3u);
  EXPECT_EQ(back.session.studies[1].spec, mc.spec);
  EXPECT_EQ(back.session.studies[2].spec, ms.spec);
  EXPECT_TRUE(back.session == s);
  // A session without studies is written as before (no "studies" key).
  EXPECT_EQ(SerializeSession(MakePreset("bo105-hover")).find("studies"), std::string::npos);
}

TEST(StudySession, ABadStudyIsOneSentenceWithItsPlace) {
  Session s = MakePreset("bo105-hover");
  SessionStudy grid;
  grid.spec = Lhs();
  s.studies = {grid};
  std::string text = SerializeSession(s);
  auto error = [](const std::string& t) {
    try {
      ParseSession(t, "s.json");
    } catch (const FileError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  auto with = [&text](const char* pointer, const nlohmann::json& value) {
    nlohmann::ordered_json j = nlohmann::ordered_json::parse(text);
    j[nlohmann::ordered_json::json_pointer(pointer)] = value;
    return j.dump(2);
  };
  std::string bad = with("/studies/0/kind", "sweep");
  EXPECT_NE(error(bad).find("studies[0].kind"), std::string::npos) << error(bad);
  EXPECT_NE(error(bad).find("unknown kind \"sweep\""), std::string::npos);
  bad = with("/studies/0/variables/0/upper", 2e9);
  EXPECT_NE(error(bad).find("studies[0].variables[0]"), std::string::npos) << error(bad);
  EXPECT_NE(error(bad).find("absurd"), std::string::npos) << error(bad);
  // A range outside the bounds is the run's to refuse: the session still opens (its bounds may
  // have been narrowed since the study was made).
  EXPECT_EQ(error(with("/studies/0/variables/0/upper", 1e6)), "");
  bad = with("/studies/0/points", -6);
  EXPECT_NE(error(bad).find("studies[0].points"), std::string::npos) << error(bad);
  bad = with("/studies/0/variables", nlohmann::json::array());
  EXPECT_NE(error(bad).find("studies[0].variables (line"), std::string::npos)
      << error(bad);
}

}  // namespace
}  // namespace rotorhq::sessions
