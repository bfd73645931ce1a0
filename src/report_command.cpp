// rotorhq report: the session as a self-contained HTML page for design reviews (html_report.hpp).
#include <fmt/format.h>
#include <sys/stat.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <ctime>
#include <exception>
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
    std::exception_ptr failure[2];
    auto work = [&](int t) {
      try {
        for (std::size_t i = next++; i < todo.size(); i = next++) {
          try {
            const Evaluation ev = Evaluate(*wb.problem(), history[todo[i]].design);
            if (ev.ok()) marks[todo[i]] = ui::MarksOf(wb.charts(), ev);
          } catch (const std::invalid_argument&) {
            // A design the problem no longer takes (bounds changed): no trail point.
          }
        }
      } catch (...) {
        failure[t] = std::current_exception();  // rethrown once both threads are done
        next = todo.size();
      }
    };
    std::thread helper(work, 1);
    work(0);
    helper.join();
    for (const std::exception_ptr& e : failure)
      if (e) std::rethrow_exception(e);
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

// What a study varied and what its session summary says of all its points and constraints.
std::vector<std::string> StudyFacts(const sessions::SessionStudy& st) {
  std::vector<std::string> f;
  std::string inputs;
  for (const StudyVariable& v : st.spec.variables) {
    inputs += fmt::format("{}{} from {:g} to {:g}{}", inputs.empty() ? "" : "; ", v.name, v.lower,
                          v.upper, v.count > 0 ? fmt::format(" ({} values)", v.count) : "");
  }
  for (const StudyParameter& p : st.spec.parameters) {
    inputs += fmt::format("{}{} {}({:g}, {:g})", inputs.empty() ? "" : "; ", p.name,
                          ToString(p.distribution), p.a, p.b);
  }
  f.push_back(fmt::format("Inputs: {}{}.", inputs,
                          st.spec.kind == StudyKind::kGrid
                              ? std::string()
                              : fmt::format("; {} points, seed {}", st.spec.points, st.spec.seed)));
  const nlohmann::json& sm = st.summary;
  auto num = [&sm](const char* key) { return sm.contains(key) ? sm[key].get<double>() : -1.0; };
  if (!sm.contains("done")) {
    f.push_back("Not run yet (no summary in the session).");
    return f;
  }
  f.push_back(fmt::format(
      "All constraints: {:g} of {:g} points done, {:g} evaluated, {:g} feasible; Level 1 on every "
      "chart at {:g} of the {:g} points whose Level is determined.",
      num("done"), num("points"), num("evaluated"), num("feasible"), num("level1"),
      num("level_determined")));
  if (sm.contains("probability_of_leaving_level1")) {
    std::string ci;
    if (sm.contains("probability_of_leaving_level1_ci95"))
      ci = fmt::format(" (95 % interval {:.3f} to {:.3f})",
                       sm["probability_of_leaving_level1_ci95"][0].get<double>(),
                       sm["probability_of_leaving_level1_ci95"][1].get<double>());
    f.push_back(fmt::format("Probability of leaving Level 1 (any chart): {:.3f}{}.",
                            num("probability_of_leaving_level1"), ci));
  }
  if (sm.contains("best") && sm["best"].contains("index")) {
    f.push_back(fmt::format("Best feasible point: {} (objective {:.5g}).",
                            sm["best"]["index"].get<long long>(),
                            sm["best"].value("objective", std::nan(""))));
  } else {
    f.push_back("No feasible point.");
  }
  return f;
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
    r.facts = StudyFacts(st);
    if (!table.constraints.empty()) {
      r.facts.push_back(
          fmt::format("The picture and what follows: g of {}.", table.constraints[0]));
    }
    for (const std::string& line : ui::MakeStudyView(table, st, i, count, 0, c.design()).lines)
      r.facts.push_back(line);
    try {
      r.svg = InlineSvg(StudySvg(st, table, "", c.design(), fmt::format("study{}-", i)),
                        fmt::format("role=\"img\" aria-label=\"Study {}\"", svg::Escape(r.name)));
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
    ev = Evaluate(*wb->problem(), c.design(), EvaluateOptions::OnTheCores());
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
  if (ev.ok()) in.snapshot.summary.soft_unmet = ui::SoftUnmetNames(ev);
  for (const ui::ProblemChart& pc : wb->charts()) in.chart_constraints.push_back(pc.constraint);
  // The whole optimization's path, not the workbench's last 24 entries.
  const auto trail = FullTrail(*wb, c.design(), progress);
  for (std::size_t i = 0; i < in.snapshot.charts.size() && i < trail.size(); ++i) {
    ui::ChartView& v = in.snapshot.charts[i];
    // A switched-off chart shows nothing of this problem (its points were of another).
    const ConstraintDefinition* d = problem.constraints.Find(wb->charts()[i].constraint);
    v.trail =
        d && !IsOn(*d, problem.settings.constraints) ? std::vector<hq::ChartPoint>{} : trail[i];
  }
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

// Whether the regular file `path` starts as a page this command writes (its head up to the
// generator tag, byte for byte: a page that merely embeds one is not a report).
bool IsRotorhqReport(const std::string& path) {
  const std::string want(ReportHead());
  std::ifstream f(path, std::ios::binary);
  std::string head(want.size(), '\0');
  f.read(head.data(), static_cast<std::streamsize>(head.size()));
  return f.gcount() == static_cast<std::streamsize>(want.size()) && head == want;
}

std::string WriteReport(const Case& c, const std::string& out, bool force, bool progress) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!c.session_path.empty() && fs::equivalent(out, c.session_path, ec))
    throw UsageError(fmt::format("The report '{}' would replace the session file itself.", out));
  if (out.empty()) throw UsageError("Give the report's file name with -o.");
  const fs::path folder = fs::path(out).parent_path();
  if (!folder.empty() && !fs::is_directory(folder, ec))
    throw UsageError(fmt::format("The folder of '{}' does not exist.", out));
  const bool exists = fs::exists(out, ec);
  if (exists && fs::is_directory(out, ec))
    throw UsageError(fmt::format("'{}' is a folder; give the report's file name with -o.", out));
  // Not read at all unless it is a regular file (a FIFO would block the read).
  if (exists && !fs::is_regular_file(out, ec))
    throw UsageError(fmt::format("'{}' exists and is not a regular file; give another -o.", out));
  if (exists && !force && !IsRotorhqReport(out)) {
    throw UsageError(fmt::format(
        "'{}' exists and is not a rotorhq report; give another -o or --force to replace it.", out));
  }
  const ReportInput in = GatherReport(c, UtcNow(), progress);
  // A file that appears at `out` while the report is made is not replaced (the write refuses).
  sessions::WriteFileAtomically(out, RenderReportHtml(in), "report",
                                {.overwrite = exists, .keep_backup = false});
  return in.snapshot.summary.failure;
}

int RunFullWorkbench(const std::string& session_path) {
  ui::WorkbenchServices services;
  services.report = [](const sessions::Session& session, const hq::ChartSet& charts,
                       const std::string& path, const std::string& out, bool unsaved) {
    Case c;
    c.label = path.empty() ? std::string("a new session (not saved)")
                           : path + (unsaved ? " with unsaved changes (from the workbench)" : "");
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
      if (!o->session.empty() && ::stat(o->session.c_str(), &st) != 0) {
        throw UsageError(
            errno == ENOENT
                ? fmt::format("Session file '{}' does not exist.", o->session)
                : fmt::format("Session file '{}': {}.", o->session, std::strerror(errno)));
      }
      const Case c = LoadCaseForCommand(o->session);
      const std::string out = o->output.empty() ? ui::ReportPathFor(o->session) : o->output;
      const std::string failure = WriteReport(c, out, o->force, true);
      fmt::print("Wrote the report of {} to {}\n", c.label, out);
      if (failure.empty()) return kExitOk;
      // Written, and it says so on its first page; the exit code tells scripts, as eval's does.
      fmt::print(stderr, "rotorhq: the design could not be evaluated ({}); the report says so.\n",
                 failure);
      return kExitNumerical;
    };
  });
}

}  // namespace rotorhq::cli
