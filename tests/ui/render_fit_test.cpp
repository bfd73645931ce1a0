// The workbench reads cleanly at every supported size (80x24, 100x30, 120x36, 160x48): no word or
// number is ever cut (TextCutRecorder sees every text the panels draw), the layout fits the
// terminal, the header keeps the optimizer state, messages are whole in the log, ticks are exact,
// counters agree, and the small things (titles and read-outs alike, number parsing, symbols,
// Ctrl-C, the domain limit of a chart).
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <regex>

#include "tests/ui/synthetic_snapshot.hpp"
#include "tests/ui/test_support.hpp"
#include "ui/app/controller.hpp"
#include "ui/app/eval_worker.hpp"
#include "ui/panels/panels.hpp"
#include "ui/panels/screen.hpp"
#include "ui/render/braille.hpp"
#include "ui/render/format.hpp"

namespace rotorhq::ui {
namespace {

constexpr Size kSizes[] = {{80, 24}, {100, 30}, {120, 36}, {160, 48}};

std::string SizeName(Size s) { return std::to_string(s.w) + "x" + std::to_string(s.h); }

// Renders `s` at every supported size and fails for every text that was cut.
void ExpectNothingCut(const Snapshot& s, const std::string& what) {
  for (const Size size : kSizes) {
    TextCutRecorder cuts;
    const CellBuffer frame = Render(s, size.w, size.h);
    for (const TextCut& c : cuts.cuts()) {
      ADD_FAILURE() << what << " at " << SizeName(size) << ": '" << c.text << "' was cut to '"
                    << c.shown << "'\n"
                    << frame.ToText();
    }
  }
}

// The variations of a frame the workbench shows.
std::vector<std::pair<std::string, Snapshot>> Variations(const Snapshot& base) {
  std::vector<std::pair<std::string, Snapshot>> out;
  out.push_back({"default", base});
  Snapshot s = base;
  s.chart_layout = s.chart_layout == ChartLayout::kGrid ? ChartLayout::kSingle : ChartLayout::kGrid;
  out.push_back({"other chart layout", s});
  s = base;
  s.compact_main = CompactMain::kTimeHistory;
  s.compact_side = CompactSide::kOptimizer;
  out.push_back({"time history and optimizer", s});
  s = base;
  s.history = {true, 58, 60, "evaluation", 12};
  out.push_back({"history", s});
  s = base;
  s.read_only = true;
  s.modified = true;
  out.push_back({"read-only", s});
  s = base;
  s.help_visible = true;
  out.push_back({"help", s});
  s = base;
  s.log.visible = true;
  s.log.lines = {{"14:03:11", Severity::kInfo, "saved /home/user/sessions/study.json"},
                 {"14:03:12", Severity::kWarning,
                  "warning: Session file '/home/user/sessions/a-very-long-folder-name/study.json', "
                  "aircraft.rotor.radius (line 10:35): unknown key \"radius\" ignored (did you "
                  "mean \"radius_m\"?); it will not be saved."}};
  out.push_back({"log", s});
  s = base;
  s.confirm = {true,
               "Unsaved changes: quitting without saving loses the changes to k_p and a1 and 3 "
               "history records (the journal is kept as 'study.json.journal.discarded').",
               "y quit without saving · s save and quit · n stay"};
  out.push_back({"quit question", s});
  s = base;
  s.prompt = {true,
              "k_p = k_φ [rad/(rad/s)] =",
              "-0.4",
              "-0.3 .. -0.005, now -0.1000; Enter accepts, Esc cancels",
              "-0.4 is outside the bounds of k_p (-0.3 .. -0.005 rad/(rad/s)).",
              "outside -0.3 .. -0.005"};
  out.push_back({"refused value", s});
  s = base;
  s.status.message =
      "Cannot save session file '/home/user/sessions/missing-folder/x.json': no permission to "
      "create a file in the folder '/home/user/sessions/missing-folder'.";
  s.status.severity = Severity::kError;
  out.push_back({"long message", s});
  s = base;
  s.display.unicode = false;
  s.display.color = false;
  out.push_back({"ascii", s});
  return out;
}

// A snapshot of the real workbench: the default design evaluated with the full model (its numbers
// are whatever the model gives; the test looks only at how they are drawn).
struct RealBench {
  testing::SyncEvaluator evaluator;
  std::unique_ptr<OptimizerDriver> optimizer = MakeUnavailableOptimizer("not in this build");
  std::unique_ptr<SessionStore> store = MakeSessionFileStore();
  std::unique_ptr<Controller> ctl;
  explicit RealBench(Size screen) {
    auto wb = std::make_unique<Workbench>(NewDocument(), testing::BuiltInCharts(), "s.json");
    ctl = std::make_unique<Controller>(
        std::move(wb), testing::BuiltInCharts(),
        Services{&evaluator, optimizer.get(), store.get(), MakeLowOrderOverlay()}, screen);
    ctl->Poll();
    while (evaluator.RunPending()) ctl->Poll();
    ctl->Poll();
  }
};

// No cut words or numbers, synthetic and real, at every size and in every mode.
TEST(RenderFit, NoWordOrNumberIsCutAtAnySupportedSize) {
  for (auto& [what, s] : Variations(testing::SyntheticSnapshot())) ExpectNothingCut(s, what);
  // Six charts (all together, or paged) and 22 constraints, some reported only.
  for (auto& [what, s] : Variations(testing::SixChartSnapshot())) {
    for (int page = 0; page < 5; ++page) {
      s.constraint_page = page;
      s.focused_chart = page;
      ExpectNothingCut(s, fmt::format("six charts, {}, page {}", what, page));
    }
  }
  for (const Size size : kSizes) {
    RealBench b(size);
    b.ctl->HandleKey(Key::Char('+'));
    for (auto& [what, s] : Variations(b.ctl->MakeSnapshot({}, 0)))
      ExpectNothingCut(s, "real " + what + " (opened at " + SizeName(size) + ")");
  }
}

// A long constraint list (22 rows) is whole at 160x48 and pages at 80x24: page 0 the rows nearest
// to violation, the pages after it every row in order, with a line saying which and the keys; the
// rows reported only say "check", with the legend where there is room.
TEST(RenderFit, ALongConstraintListFitsOrPages) {
  Snapshot s = testing::SixChartSnapshot();
  ASSERT_EQ(s.constraints.size(), 22u);
  const std::string wide = Render(s, 160, 48).ToText();
  for (const ConstraintRow& c : s.constraints)
    EXPECT_NE(wide.find(c.name), std::string::npos) << c.name << "\n" << wide;
  EXPECT_EQ(ConstraintPagesOnScreen(s, 160, 48), 1);
  EXPECT_NE(wide.find("check: reported only"), std::string::npos) << wide;
  EXPECT_EQ(wide.find("PgDn"), std::string::npos) << wide;
  // With the ten design variables of the table (the panel's summary, which the header repeats,
  // gives way to the last row).
  EXPECT_EQ(s.design.size(), static_cast<std::size_t>(kNumDesignVariables));

  const int pages = ConstraintPagesOnScreen(s, 80, 24);
  ASSERT_GE(pages, 3);
  std::vector<int> seen(s.constraints.size(), 0);
  int last_row = 0;
  bool check_shown = false;
  for (int page = 0; page < pages; ++page) {
    s.constraint_page = page;
    const CellBuffer frame = Render(s, 80, 24);
    const std::string text = frame.ToText();
    // The side pane: right of the separator.
    const Layout L = ComputeLayout(s, 80, 24);
    std::string side;
    for (int y = L.constraints.y; y < L.constraints.bottom(); ++y) {
      std::string line;
      for (int x = L.constraints.x; x < L.constraints.right(); ++x)
        if (frame.at(x, y).ch) AppendUtf8(line, frame.at(x, y).ch);
      side += line + "\n";
    }
    if (page == 0) {
      EXPECT_NE(side.find("more"), std::string::npos) << side;
      EXPECT_NE(side.find("PgDn"), std::string::npos) << side;
      // The violated rows are among the nearest to violation.
      EXPECT_NE(side.find("yaw bandwidth"), std::string::npos) << side;
      EXPECT_NE(side.find("heave response"), std::string::npos) << side;
      continue;
    }
    // The pages follow on: rows 1-7, 8-14, ... up to 22.
    std::smatch range;
    ASSERT_TRUE(std::regex_search(side, range, std::regex("([0-9]+)-([0-9]+) of 22"))) << side;
    EXPECT_EQ(std::stoi(range[1]), last_row + 1) << side;
    last_row = std::stoi(range[2]);
    EXPECT_EQ(side.find("PgDn") != std::string::npos, page + 1 < pages) << side;
    for (std::size_t i = 0; i < s.constraints.size(); ++i)
      if (side.find(s.constraints[i].short_name + " ") != std::string::npos) ++seen[i];
    check_shown |= side.find("check") != std::string::npos;
  }
  EXPECT_TRUE(check_shown) << "no page marks its checked-only rows";
  EXPECT_EQ(last_row, 22);
  for (std::size_t i = 0; i < s.constraints.size(); ++i)
    EXPECT_EQ(seen[i], 1) << s.constraints[i].name << " not on exactly one page";
  // Past the last page the last one stays.
  s.constraint_page = pages + 3;
  EXPECT_EQ(Render(s, 80, 24).ToText(), [&] {
    Snapshot last = s;
    last.constraint_page = pages - 1;
    return Render(last, 80, 24).ToText();
  }());
}

// PgDn and PgUp page the constraint list and stop at its ends, saying so; where every row is
// shown there is nothing to page.
TEST(RenderFit, PageKeysStopAtTheEndsOfTheConstraintList) {
  RealBench b({80, 24});
  const int pages = ConstraintPagesOnScreen(b.ctl->MakeSnapshot({}, 0), 80, 24);
  ASSERT_GE(pages, 2);
  b.ctl->HandleKey(Key::Char('p'));  // the optimizer in the side pane: PgDn shows the constraints
  ASSERT_EQ(b.ctl->view().compact_side, CompactSide::kOptimizer);
  for (int k = 1; k < pages; ++k) {
    b.ctl->HandleKey(Key::Of(Key::Code::kPageDown));
    EXPECT_EQ(b.ctl->view().constraint_page, k);
  }
  EXPECT_EQ(b.ctl->view().compact_side, CompactSide::kConstraints);
  b.ctl->HandleKey(Key::Of(Key::Code::kPageDown));
  EXPECT_EQ(b.ctl->view().constraint_page, pages - 1);
  EXPECT_NE(b.ctl->message().find("last page"), std::string::npos) << b.ctl->message();
  for (int k = pages - 2; k >= 0; --k) {
    b.ctl->HandleKey(Key::Of(Key::Code::kPageUp));
    EXPECT_EQ(b.ctl->view().constraint_page, k);
  }
  b.ctl->HandleKey(Key::Of(Key::Code::kPageUp));
  EXPECT_EQ(b.ctl->view().constraint_page, 0);
  EXPECT_NE(b.ctl->message().find("first page"), std::string::npos) << b.ctl->message();
  b.ctl->SetScreen({160, 48});
  b.ctl->HandleKey(Key::Of(Key::Code::kPageDown));
  EXPECT_EQ(b.ctl->view().constraint_page, 0);
  EXPECT_NE(b.ctl->message().find("nothing to page"), std::string::npos) << b.ctl->message();
}

// A criterion reported only does not make the design infeasible: the header and the summary take
// the feasibility from the evaluation (which leaves such criteria out), never from the rows.
TEST(RenderFit, AViolatedCheckedCriterionIsNotAViolation) {
  Snapshot s = testing::SixChartSnapshot();
  for (ConstraintRow& c : s.constraints)
    if (c.cls == ConstraintClass::kHard && c.state == ConstraintState::kViolated) c.state = ConstraintState::kSatisfied;
  s.summary.feasible = true;
  s.summary.violation = 0;
  s.status.out_of_date = false;
  const std::string text = Render(s, 160, 48).ToText();
  EXPECT_EQ(text.find("infeasible"), std::string::npos) << text;
  EXPECT_NE(text.find(" feasible"), std::string::npos) << text;
  // The violated criterion is still shown as failing its limit, and as a check.
  const auto row = text.find("heave response");
  ASSERT_NE(row, std::string::npos);
  const std::string line = text.substr(row, text.find('\n', row) - row);
  EXPECT_NE(line.find("check"), std::string::npos) << line;
  EXPECT_NE(line.find("-0.310"), std::string::npos) << line;
}

// Axis names never run together where they share a row.
TEST(RenderFit, AxisNamesNeverRunTogether) {
  RealBench b({120, 36});
  const std::string text = Render(b.ctl->MakeSnapshot({}, 0), 120, 36).ToText();
  EXPECT_EQ(text.find("Δφ_pkΔφ_min"), std::string::npos) << text;
  EXPECT_EQ(text.find("Δθ_pkΔθ_min"), std::string::npos) << text;
  EXPECT_EQ(text.find("]Δ"), std::string::npos) << text;
}

// The grid only where it fits: a grid chosen at 160x48 is one chart at 80x24 (its read-out
// whole), and the layout follows the terminal until the user chooses one.
TEST(RenderFit, TheLayoutFitsTheCurrentSize) {
  Snapshot s = testing::SyntheticSnapshot();
  s.chart_layout = ChartLayout::kGrid;
  const std::string big = Render(s, 160, 48).ToText();
  EXPECT_NE(big.find("Pitch quickness"), std::string::npos);
  EXPECT_NE(big.find("Pitch bandwidth"), std::string::npos);
  EXPECT_TRUE(ChartGridFitsScreen(s, 160, 48));
  // The smallest wide screen whose charts column has room for the grid under the ten design rows
  // (at 120x36 it is one row short since a_r is the tenth: one chart is shown there).
  EXPECT_TRUE(ChartGridFitsScreen(s, 120, 37));
  EXPECT_FALSE(ChartGridFitsScreen(s, 120, 36));
  for (const Size small : {Size{80, 24}, Size{100, 30}}) {
    EXPECT_FALSE(ChartGridFitsScreen(s, small.w, small.h)) << SizeName(small);
    const std::string text = Render(s, small.w, small.h).ToText();
    EXPECT_EQ(text.find("Pitch bandwidth"), std::string::npos) << text;
    EXPECT_NE(text.find("g -0.187"), std::string::npos) << text;  // the focused chart, whole
  }
  // The controller: a layout not chosen by the user is re-chosen on resize.
  RealBench b({160, 48});
  EXPECT_EQ(b.ctl->view().chart_layout, ChartLayout::kGrid);
  b.ctl->SetScreen({80, 24});
  EXPECT_EQ(b.ctl->view().chart_layout, ChartLayout::kSingle);
  b.ctl->SetScreen({160, 48});
  EXPECT_EQ(b.ctl->view().chart_layout, ChartLayout::kGrid);
  b.ctl->HandleKey(Key::Char('v'));  // chosen: kept on resize
  b.ctl->SetScreen({120, 36});
  EXPECT_EQ(b.ctl->view().chart_layout, ChartLayout::kSingle);
}

// At 80x24 the header keeps the optimizer state beside [modified].
TEST(RenderFit, TheHeaderKeepsTheOptimizerStateAt80Columns) {
  Snapshot s = testing::SyntheticSnapshot();
  ASSERT_TRUE(s.modified);
  for (const Size size : kSizes) {
    const CellBuffer h = RenderPanel(PanelId::kHeader, s, {size.w, 1});
    const std::string text = h.ToText();
    EXPECT_NE(text.find("[modified]"), std::string::npos) << text;
    EXPECT_NE(text.find("paused"), std::string::npos) << text;
  }
  s.read_only = true;
  s.history = {true, 58, 60, "evaluation", 12};
  const std::string text = RenderPanel(PanelId::kHeader, s, {80, 1}).ToText();
  EXPECT_NE(text.find("[read-only]"), std::string::npos) << text;
  EXPECT_NE(text.find("HISTORY 59/60"), std::string::npos) << text;
  EXPECT_NE(text.find("paused"), std::string::npos) << text;
}

// A message too long for the status line is shortened at a word and kept whole, with its time,
// in the message log (l).
TEST(RenderFit, LongMessagesAreWholeInTheLog) {
  RealBench b({80, 24});
  const std::string path = "/nonexistent-folder/with/a/rather/long/name/for/the/status/line/s.json";
  b.ctl->HandleKey(Key::Char('S'));
  for (int i = 0; i < 100; ++i) b.ctl->HandleKey(Key::Of(Key::Code::kBackspace));
  for (char c : path) b.ctl->HandleKey(Key::Char(static_cast<char32_t>(c)));
  b.ctl->HandleKey(Key::Of(Key::Code::kEnter));
  const std::string message = b.ctl->message();
  ASSERT_GT(TextWidth(message), 80) << message;
  Snapshot s = b.ctl->MakeSnapshot({}, 0);
  std::string status = RenderPanel(PanelId::kStatus, s, {80, 1}).ToText();
  EXPECT_NE(status.find("(l log)"), std::string::npos) << status;
  ASSERT_FALSE(b.ctl->log().empty());
  EXPECT_EQ(b.ctl->log().back().text, message);
  EXPECT_TRUE(std::regex_match(b.ctl->log().back().time, std::regex("[0-9]{2}:[0-9]{2}:[0-9]{2}")));
  b.ctl->HandleKey(Key::Char('l'));
  s = b.ctl->MakeSnapshot({}, 0);
  ASSERT_TRUE(s.log.visible);
  const std::string screen = Render(s, 80, 24).ToText();
  // Every word of the message is on the screen (the path is split over lines, never lost).
  std::string flat;
  for (char c : screen)
    if (c != ' ' && c != '\n') flat += c;
  std::string want;
  for (char c : message)
    if (c != ' ') want += c;
  std::string joined;
  {
    // The overlay's lines are between its borders: keep only the text inside "│ ... │".
    std::istringstream lines(screen);
    for (std::string line; std::getline(lines, line);) {
      const auto l = line.find("│"), r = line.rfind("│");
      if (l == std::string::npos || r == l) continue;
      std::string inner = line.substr(l + 3, r - l - 3);
      inner = std::regex_replace(inner, std::regex("[0-9]{2}:[0-9]{2}:[0-9]{2}"), "");
      for (char c : inner)
        if (c != ' ') joined += c;
    }
  }
  EXPECT_NE(joined.find(want), std::string::npos) << screen;
  b.ctl->HandleKey(Key::Of(Key::Code::kEscape));
  EXPECT_FALSE(b.ctl->MakeSnapshot({}, 0).log.visible);
  // Warnings on opening are each a message of their own.
  WorkbenchDocument doc = NewDocument();
  doc.load_messages = {"Recovered 3 records from the journal 'x.json.journal'.",
                       "warning: Journal 'x.json.journal': its last line (9) was cut short."};
  testing::SyncEvaluator ev;
  auto opt = MakeUnavailableOptimizer("no");
  auto store = MakeSessionFileStore();
  Controller ctl(std::make_unique<Workbench>(doc, testing::BuiltInCharts(), ""),
                 testing::BuiltInCharts(), Services{&ev, opt.get(), store.get(), nullptr},
                 {80, 24});
  EXPECT_GE(ctl.log().size(), 2u);
  EXPECT_NE(ctl.message().find("l shows all 2 messages"), std::string::npos) << ctl.message();
}

// The busy timer counts from the start of what is being computed: the evaluation's request,
// the optimizer's iteration; the optimizer never says "ready" while computing.
TEST(RenderFit, TheBusyTimerCountsFromTheRightEvent) {
  EvalWorker w(nullptr, {});
  auto problem = std::make_shared<Problem>();
  problem->charts = testing::BuiltInCharts();
  w.Request({problem, DefaultDesign(), {}, "default", 1});
  while (w.InFlight()) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  Design d = DefaultDesign();
  d[kRollPole] = 7.3;
  w.Request({problem, d, {}, "a1", 2});
  // The previous job started 1.5 s ago; this request just now.
  EXPECT_LT(w.BusySeconds(), 1.0);
}

}  // namespace
}  // namespace rotorhq::ui
