// rotorhq report: the session as a self-contained HTML page for design reviews (html_report.hpp).
#include <fmt/format.h>
#include <sys/stat.h>

#include <atomic>
#include <chrono>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <memory>
#include <thread>
#include <tuple>

#include "sessions/safe_file.hpp"
#include "src/case.hpp"
#include "src/cli_common.hpp"
#include "src/html_report.hpp"
#include "src/study_svg.hpp"
#include "src/svg.hpp"
#include "ui/app/app.hpp"
#include "ui/app/response_overlay.hpp"
#include "ui/model/snapshot_builder.hpp"
#include "ui/model/study_table.hpp"

namespace rotorhq::cli {
namespace {

std::string UtcNow() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

// The chart points of every accepted history entry (the optimization's path; the last
// kMaxTrail), from the session's trail where it has them, else by evaluating the entry's design (a
// history written by `rotorhq optimize`), two at a time. Indexed by chart, oldest first.
constexpr std::size_t kMaxTrail = 200;
std::vector<std::vector<hq::ChartPoint>> FullTrail(const ui::Workbench& wb, const Design& current,
                                                   bool progress) {
  const auto& history = wb.history();
  std::vector<std::size_t> entries, todo;
  for (std::size_t k = 0; k < history.size(); ++k) {
    if (history[k].accepted && history[k].design != current && !history[k].constraints.empty())
      entries.push_back(k);
  }
  if (entries.size() > kMaxTrail) entries.erase(entries.begin(), entries.end() - kMaxTrail);
  std::vector<ui::ChartMarks> marks = wb.marks();
  for (std::size_t k : entries) {
    if (marks[k].empty()) todo.push_back(k);
  }
  if (!todo.empty()) {
    if (progress)
      fmt::print(stderr, "rotorhq: evaluating {} history entries for the charts' trail...\n",
                 todo.size());
    std::atomic<std::size_t> next{0};
    auto work = [&] {
      for (std::size_t i = next++; i < todo.size(); i = next++) {
        try {
          const Evaluation ev = Evaluate(*wb.problem(), history[todo[i]].design);
          if (ev.ok()) marks[todo[i]] = ui::MarksOf(wb.charts(), ev);
        } catch (const std::invalid_argument&) {
          // A design the problem no longer takes (bounds changed): no trail point.
        }
      }
    };
    std::thread helper(work);
    work();
    helper.join();
  }
  std::vector<std::vector<hq::ChartPoint>> trail(wb.charts().size());
  for (std::size_t k : entries) {
    for (std::size_t c = 0; c < trail.size() && c < marks[k].points.size(); ++c) {
      if (marks[k].points[c]) trail[c].push_back(*marks[k].points[c]);
    }
  }
  return trail;
}

std::string GradientMethods(const OptimizerSettings& s) {
  return fmt::format("roll {}, pitch {} ({})", ToString(s.roll_quickness_gradient),
                     ToString(s.pitch_quickness_gradient), ToString(s.algorithm));
}

std::vector<ReportStudy> Studies(const Case& c) {
  std::vector<ReportStudy> out;
  const int count = static_cast<int>(c.session.studies.size());
  for (int i = 0; i < count; ++i) {
    const sessions::SessionStudy& st = c.session.studies[static_cast<std::size_t>(i)];
    ReportStudy r;
    r.name = st.spec.name;
    r.kind = std::string(ToString(st.spec.kind));
    r.csv = st.spec.csv;
    const ui::StudyTable table = ui::LoadStudyTable(ui::StudyCsvPath(st, c.session_path), &st.spec);
    r.facts = ui::MakeStudyView(table, st, i, count, 0, c.design()).lines;
    try {
      r.svg = StudySvg(st, table, "", c.design(), fmt::format("study{}-", i));
      if (r.svg.rfind("<?xml", 0) == 0) r.svg.erase(0, r.svg.find('\n') + 1);
      r.svg.replace(0, 5,
                    fmt::format("<svg role=\"img\" aria-label=\"Study {}\" ", svg::Escape(r.name)));
    } catch (const UsageError& e) {
      r.note = e.what();
    }
    out.push_back(std::move(r));
  }
  return out;
}

}  // namespace

ReportInput GatherReport(const Case& c, const std::string& generated, bool progress) {
  ReportInput in;
  in.version = ROTORHQ_VERSION;
  in.generated = generated;
  in.case_label = c.label;
  in.title = c.session.name.empty() ? c.label : c.session.name;
  in.spec_file = c.session.spec_file.value_or("");

  const ui::WorkbenchDocument doc(c.session);
  std::unique_ptr<ui::Workbench> wb;
  try {
    wb = std::make_unique<ui::Workbench>(doc, c.charts, c.session_path);
  } catch (const std::invalid_argument& e) {
    throw UsageError(fmt::format("{}: {}", c.label, e.what()));
  }
  if (progress) fmt::print(stderr, "rotorhq: evaluating the design...\n");
  Evaluation ev;
  try {
    ev = Evaluate(*wb->problem(), c.design());
  } catch (const std::invalid_argument& e) {
    throw UsageError(fmt::format("{}: the design cannot be evaluated: {}", c.label, e.what()));
  }
  const Problem& problem = *wb->problem();

  std::optional<ui::ModelResponses> overlay;
  if (ev.ok()) overlay = ui::MakeLowOrderOverlay()->Compute(problem, ev, wb->settings());
  if (ev.ok() && !overlay) {
    in.overlay_note =
        "The chosen low-order model could not be formed for this design: only the "
        "full model's responses are shown.";
  }
  ui::ViewState view;
  ui::SnapshotSources src;
  src.workbench = wb.get();
  src.view = &view;
  src.shown_design = c.design();
  src.evaluation = &ev;
  src.overlay = overlay ? &*overlay : nullptr;
  if (!ev.ok()) src.evaluation_error = ev.message;
  in.snapshot = ui::BuildSnapshot(src);
  // The whole optimization's path, not the workbench's last 24 entries.
  const auto trail = FullTrail(*wb, c.design(), progress);
  for (std::size_t i = 0; i < in.snapshot.charts.size() && i < trail.size(); ++i)
    in.snapshot.charts[i].trail = trail[i];
  in.snapshot.summary.failure = ev.ok() ? "" : ev.message;
  in.gradient_methods = GradientMethods(wb->settings());
  if (ev.ok()) {
    in.roll = ui::TimeHistory(problem, ev, 0, src.overlay);
    in.pitch = ui::TimeHistory(problem, ev, 1, src.overlay);
    in.modes = ev.closed_loop_modes;
  }
  in.history = c.session.history;
  in.studies = Studies(c);
  for (const ui::ChartView& v : in.snapshot.charts) {
    std::string source = v.chart.source;
    auto add = [&source](const std::string& what, const hq::Boundary& b) {
      if (!b.source.empty()) source += (source.empty() ? "" : " ") + what + b.source;
    };
    add("Level 1/2: ", v.chart.level1);
    if (v.chart.level2) add("Level 2/3: ", *v.chart.level2);
    in.spec.push_back({v.chart.id, v.chart.title, std::string(hq::ToString(v.chart.provenance())),
                       v.chart.provisional(), source});
  }
  in.evaluation = EvaluationToJson(problem, ev);
  in.evaluation["case"] = c.label;
  in.trim_summary = ev.trim.Summary();
  return in;
}

bool IsRotorhqReport(const std::string& path) {
  std::ifstream f(path);
  std::string head(2048, '\0');
  f.read(head.data(), static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<std::size_t>(f.gcount()));
  return head.find("<meta name=\"generator\" content=\"rotorhq") != std::string::npos;
}

void WriteReport(const Case& c, const std::string& out, bool force, bool progress) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!c.session_path.empty() && fs::equivalent(out, c.session_path, ec))
    throw UsageError(fmt::format("The report '{}' would replace the session file itself.", out));
  const bool exists = fs::exists(out, ec);
  if (exists && fs::is_directory(out, ec))
    throw UsageError(fmt::format("'{}' is a folder; give the report's file name with -o.", out));
  if (exists && !force && !IsRotorhqReport(out)) {
    throw UsageError(fmt::format(
        "'{}' exists and is not a rotorhq report; give another -o or --force to replace it.", out));
  }
  const std::string html = RenderReportHtml(GatherReport(c, UtcNow(), progress));
  sessions::WriteFileAtomically(out, html, "report", {.overwrite = true, .keep_backup = false});
}

int RunFullWorkbench(const std::string& session_path) {
  ui::WorkbenchServices services;
  services.report = [](const sessions::Session& session, const hq::ChartSet& charts,
                       const std::string& path, const std::string& out) {
    Case c;
    c.label = path.empty() ? std::string("a new session (not saved)") : path;
    c.session_path = path;
    c.session = session;
    c.charts = charts;
    WriteReport(c, out, /*force=*/false, /*progress=*/false);
  };
  return ui::RunWorkbench(session_path, std::move(services));
}

void RegisterReportCommand(CLI::App& app, Runner& selected) {
  struct Options {
    std::string session, output;
    bool force = false;
  };
  auto o = std::make_shared<Options>();
  auto* cmd = app.add_subcommand(
      "report",
      "Write the session as a self-contained HTML page for design reviews (design, ADS-33 charts, "
      "constraints, history, manoeuvres, modes, studies); opens offline, prints to PDF");
  const std::tuple<const char*, std::string*, const char*> options[] = {
      {"--session", &o->session, "session file to report (default: the built-in bo105-hover case)"},
      {"-o,--output", &o->output,
       "HTML file to write (default: the session's name with .html, or rotorhq-report.html)"}};
  for (const auto& [name, target, help] : options) cmd->add_option(name, *target, help);
  cmd->add_flag("--force", o->force, "replace an existing file that is not a rotorhq report");
  cmd->callback([&selected, o] {
    selected = [o] {
      struct stat st {};
      if (!o->session.empty() && ::stat(o->session.c_str(), &st) != 0)
        throw UsageError(fmt::format("Session file '{}' does not exist.", o->session));
      const Case c = LoadCaseForCommand(o->session);
      const std::string out = o->output.empty() ? ui::ReportPathFor(o->session) : o->output;
      WriteReport(c, out, o->force, true);
      fmt::print("Wrote the report of {} to {}\n", c.label, out);
      return kExitOk;
    };
  });
}

}  // namespace rotorhq::cli
