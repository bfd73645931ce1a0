// The problem's edits in the workbench (a constraint's class, switched off, the design margin) are
// journaled like the design: a crash before saving loses none of them; and the quit / open
// question names them among what would be lost.
#include <gtest/gtest.h>

#include <filesystem>

#include "sessions/journal.hpp"
#include "sessions/session_file.hpp"
#include "tests/ui/bench.hpp"
#include "ui/app/controller.hpp"

namespace rotorhq::ui {
namespace {

std::string Dir(const std::string& name) {
  const std::string dir = ::testing::TempDir() + "rotorhq_problem_journal_" + name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

bool Has(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

struct Bench : testing::Bench {
  explicit Bench(const std::string& path)
      : testing::Bench(NewDocument(), path, testing::BenchSetup().Load()) {}
  const ConstraintSettings& constraints() const {
    return ctl->workbench().document().problem.constraints;
  }
  /// J until the constraint `id` is selected (its name leads the status line).
  void Select(const std::string& id) {
    for (int i = 0; i < 40; ++i) {
      Keys("J");
      if (Message().rfind(id + ":", 0) == 0) return;
    }
    ADD_FAILURE() << "no constraint " << id;
  }
  /// Saved; yaw bandwidth's class cycled once, heave response off, a 10 % margin; evaluated.
  void EditTheProblem() {
    Settle();
    Keys("s");  // the evaluation's record is in the file
    Select("yaw bandwidth");
    Keys("c");
    Select("heave response");
    Keys("e");
    Keys("M");
    Type("10");
    Settle();
  }
};

// The edits, then a crash (the Bench goes away: nothing saved, the journal not folded): reopening
// gives them back, as unsaved work.
TEST(ProblemJournal, ClassOnOffAndMarginEditsSurviveACrash) {
  const std::string path = Dir("crash") + "/p.json";
  ConstraintClass yaw_bandwidth{};
  {
    Bench b(path);
    b.EditTheProblem();
    ASSERT_EQ(b.constraints().classes.count("yaw bandwidth"), 1u);  // not its default any more
    yaw_bandwidth = b.constraints().classes.at("yaw bandwidth");
    ASSERT_EQ(b.constraints().off.count("heave response"), 1u);
    ASSERT_DOUBLE_EQ(b.constraints().design_margin, 0.1);
  }
  // The file holds none of it; the journal all of it.
  EXPECT_DOUBLE_EQ(sessions::LoadSession(path, {.replay_journal = false})
                       .session.problem.constraints.design_margin,
                   0.0);
  const sessions::LoadedSession loaded = sessions::LoadSession(path);
  EXPECT_TRUE(loaded.unsaved_work_recovered);
  Bench b(path);
  EXPECT_TRUE(b.ctl->workbench().modified());
  ASSERT_EQ(b.constraints().classes.count("yaw bandwidth"), 1u);
  EXPECT_EQ(b.constraints().classes.at("yaw bandwidth"), yaw_bandwidth);
  EXPECT_EQ(b.constraints().off.count("heave response"), 1u);
  EXPECT_DOUBLE_EQ(b.constraints().design_margin, 0.1);
  // The problem evaluations use is the recovered one, not only the document's settings.
  EXPECT_DOUBLE_EQ(b.ctl->workbench().problem()->settings.constraints.design_margin, 0.1);
}

// q asks before losing the edits, and names each.
TEST(ProblemJournal, TheUnsavedQuestionNamesTheProblemEdits) {
  const std::string path = Dir("unsaved") + "/u.json";
  Bench b(path);
  b.EditTheProblem();
  b.Keys("q");
  ASSERT_TRUE(b.ctl->confirming());
  const std::string q = b.Snap().confirm.question;
  EXPECT_TRUE(Has(q, "the class of yaw bandwidth")) << q;
  EXPECT_TRUE(Has(q, "heave response switched off")) << q;
  EXPECT_TRUE(Has(q, "the design margin 10 %")) << q;
  EXPECT_FALSE(Has(q, "the changes to")) << q;  // the design is as saved
  b.Key(Key::Code::kEscape);
  // Undone, the edits are no longer named.
  b.Keys("uuu");
  b.Keys("q");
  ASSERT_TRUE(b.ctl->confirming());
  EXPECT_TRUE(Has(b.Snap().confirm.question, "changes that were undone"))
      << b.Snap().confirm.question;
}

}  // namespace
}  // namespace rotorhq::ui
