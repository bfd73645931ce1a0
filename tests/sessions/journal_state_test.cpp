// The journal's state lines (the design, optimizer settings and view on screen): written, read,
// applied after the records on load, overtaken by records journaled after them, kept current when
// a save cannot fold the journal, and ignored (with a warning) by a reader of record lines only.
#include <gtest/gtest.h>

#include "sessions/journal.hpp"
#include "sessions/session_file.hpp"
#include "tests/sessions/session_random.hpp"
#include "tests/sessions/test_files.hpp"

namespace rotorhq::sessions {
namespace {

using testing::TempDir;

class JournalStateTest : public ::testing::Test {
 protected:
  void SetUp() override { SaveSession(MakePreset("bo105-hover"), path_); }
  SessionState Edited() const {
    SessionState st = StateOf(MakePreset("bo105-hover"));
    st.design[kGainRoll] = -0.2;
    st.optimizer.algorithm = Algorithm::kCcsa;
    st.optimizer.roll_quickness_gradient = GradientMethod::kTf21;
    st.view = {{"selected", "k_theta"}, {"chart_layout", "grid"}};
    return st;
  }
  IterationRecord Evaluated(const Design& d, int k) const {
    testing::Rng rng(static_cast<std::uint64_t>(k) + 11);
    IterationRecord r = testing::RandomRecord(rng, k);
    r.kind = "evaluation";
    r.accepted = true;
    r.design = d;
    if (r.constraints.empty()) r.constraints = testing::NamedConstraints({-0.1});
    return r;
  }
  TempDir dir_;
  std::string path_ = dir_ / "s.json";
};

TEST_F(JournalStateTest, TheStateOnScreenComesBackAfterACrash) {
  {
    Journal j(path_);
    j.AppendState(0, Edited());
  }
  const LoadedSession back = LoadSession(path_);
  EXPECT_TRUE(back.state_recovered);
  EXPECT_TRUE(back.unsaved_work_recovered);
  EXPECT_DOUBLE_EQ(back.session.design[kGainRoll], -0.2);
  EXPECT_EQ(back.session.optimizer.algorithm, Algorithm::kCcsa);
  EXPECT_EQ(back.session.optimizer.roll_quickness_gradient, GradientMethod::kTf21);
  EXPECT_EQ(back.session.view["selected"], "k_theta");
  ASSERT_FALSE(back.notices.empty());
  EXPECT_NE(back.notices.back().find("Recovered the unsaved state"), std::string::npos);
}

TEST_F(JournalStateTest, AStateAfterTheRecordsDecidesTheDesign) {
  // + then - : the evaluated + design is a record, the way back to the start only a state line.
  Session s = LoadSession(path_).session;
  const Design start = s.design;
  Design plus = start;
  plus[kGainRoll] += 0.005;
  {
    Journal j(path_);
    AppendToHistory(s, j, Evaluated(start, 0));
    AppendToHistory(s, j, Evaluated(plus, 0));
    SessionState st = StateOf(s);
    st.design = plus;
    j.AppendState(2, st);
    st.design = start;
    j.AppendState(2, st);
  }
  const LoadedSession back = LoadSession(path_);
  EXPECT_EQ(back.replayed_records, 2u);
  EXPECT_EQ(back.session.design, start);  // not the last evaluated record's
}

TEST_F(JournalStateTest, RecordsAfterTheStateOvertakeItsDesign) {
  // optimize --session after the workbench: its accepted iterations come after the state line.
  Session s = LoadSession(path_).session;
  Design later = s.design;
  later[kRollPole] = 7.5;
  {
    Journal j(path_);
    j.AppendState(0, Edited());
    IterationRecord r = Evaluated(later, 1);
    r.kind = "iteration";
    AppendToHistory(s, j, r);
  }
  const LoadedSession back = LoadSession(path_);
  EXPECT_EQ(back.session.design, later);
  EXPECT_EQ(back.session.optimizer.algorithm, Algorithm::kCcsa);  // its settings still apply
}

TEST_F(JournalStateTest, AStateOutsideTheBoundsKeepsTheDesignAndSaysWhy) {
  Session narrow = MakePreset("bo105-hover");
  narrow.bounds.lower[kGainRoll] = -0.15;
  SaveSession(narrow, path_);
  {
    Journal j(path_);
    j.AppendState(0, Edited());  // k_p = -0.2, below the bound
  }
  const LoadedSession back = LoadSession(path_);
  EXPECT_EQ(back.session.design, narrow.design);
  bool said = false;
  for (const auto& w : back.warnings)
    said = said || w.find("outside the session's bounds") != std::string::npos;
  EXPECT_TRUE(said);
}

TEST_F(JournalStateTest, SavingFoldsStateLinesOrKeepsTheLastOneCurrent) {
  {
    Journal j(path_);
    j.AppendState(0, Edited());
  }
  Session s = LoadSession(path_).session;
  SaveSession(s, path_);
  EXPECT_TRUE(ReadJournal(JournalPath(path_)).states.empty());  // folded
  // A journal holding a record newer than the save is kept; its older state line must not win
  // over the saved state at the next load.
  {
    Journal j(path_);
    j.AppendState(0, Edited());
    j.Append(5, Evaluated(s.design, 5));
  }
  Session saved = s;
  saved.design[kGainRoll] = -0.05;
  saved.optimizer.algorithm = Algorithm::kCobyla;
  const SaveResult r = SaveSession(saved, path_);
  EXPECT_FALSE(r.journal_folded);
  const LoadedSession back = LoadSession(path_);
  EXPECT_DOUBLE_EQ(back.session.design[kGainRoll], -0.05);
  EXPECT_EQ(back.session.optimizer.algorithm, Algorithm::kCobyla);
}

// The problem's settings (classes, switched-off constraints, the design margin) are part of the
// state: a crash before saving loses none of them, and they alone count as unsaved work.
TEST_F(JournalStateTest, TheProblemSettingsComeBackAfterACrash) {
  SessionState st = StateOf(MakePreset("bo105-hover"));
  ASSERT_TRUE(st.problem.has_value());
  st.problem->constraints.classes["yaw bandwidth"] = ConstraintClass::kSoft;
  st.problem->constraints.off.insert("heave response");
  st.problem->constraints.design_margin = 0.1;
  {
    Journal j(path_);
    j.AppendState(0, st);
  }
  const LoadedSession back = LoadSession(path_);
  EXPECT_TRUE(back.state_recovered);
  EXPECT_TRUE(back.unsaved_work_recovered);  // the design and optimizer are as saved
  const ConstraintSettings& cs = back.session.problem.constraints;
  ASSERT_EQ(cs.classes.count("yaw bandwidth"), 1u);
  EXPECT_EQ(cs.classes.at("yaw bandwidth"), ConstraintClass::kSoft);
  EXPECT_EQ(cs.off.count("heave response"), 1u);
  EXPECT_DOUBLE_EQ(cs.design_margin, 0.1);
}

// A state line of an earlier release has no "problem": it is read, and the session's problem
// settings stay as saved.
TEST_F(JournalStateTest, AStateLineWithoutTheProblemKeepsTheSavedOne) {
  Session saved = MakePreset("bo105-hover");
  saved.problem.constraints.design_margin = 0.2;
  saved.problem.constraints.off.insert("heave response");
  SaveSession(saved, path_);
  SessionState old = Edited();
  old.problem.reset();
  const auto state_json = StateToJson(old);
  ASSERT_FALSE(state_json.contains("problem"));  // what the earlier writer wrote
  testing::WriteFile(JournalPath(path_), nlohmann::ordered_json{{"kind", "state"},
                                                                {"history_length", 0},
                                                                {"state", state_json}}
                                                .dump() +
                                             "\n");
  const LoadedSession back = LoadSession(path_);
  EXPECT_TRUE(back.warnings.empty()) << back.warnings.front();
  EXPECT_TRUE(back.state_recovered);
  EXPECT_DOUBLE_EQ(back.session.design[kGainRoll], -0.2);
  EXPECT_DOUBLE_EQ(back.session.problem.constraints.design_margin, 0.2);
  EXPECT_EQ(back.session.problem.constraints.off.count("heave response"), 1u);
}

TEST(JournalStateParse, StateLinesAndRecordLinesAreToldApart) {
  SessionState st = StateOf(MakePreset("bo105-hover"));
  st.view = {{"selected", "a1"}};
  const std::string state_line = nlohmann::ordered_json{
      {"kind", "state"},
      {"history_length", 3},
      {"state", StateToJson(st)}}.dump();
  const JournalContents c = ParseJournal(state_line + "\n{\"kind\": \"state\"}\n", "j");
  ASSERT_EQ(c.states.size(), 1u);
  EXPECT_EQ(c.states[0].history_length, 3u);
  EXPECT_EQ(c.states[0].line, 1);
  EXPECT_EQ(c.states[0].state.view["selected"], "a1");
  EXPECT_TRUE(c.entries.empty());
  ASSERT_EQ(c.warnings.size(), 1u);  // the state line without its fields, by line number
  EXPECT_NE(c.warnings[0].find("line 2"), std::string::npos) << c.warnings[0];
}

TEST(JournalStateParse, AStateThatWouldNotReadBackIsRefused) {
  SessionState st = StateOf(MakePreset("bo105-hover"));
  st.design[kGainRoll] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW((void)StateToJson(st), SessionError);
}

}  // namespace
}  // namespace rotorhq::sessions
