// rotorhq session new | show | validate | upgrade --session FILE
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <sys/stat.h>

#include <memory>
#include <optional>
#include <numbers>

#include "core/design/problem.hpp"
#include "sessions/journal.hpp"
#include "sessions/session_file.hpp"
#include "sessions/session_lock.hpp"
#include "src/case.hpp"
#include "src/cli_common.hpp"
#include "src/report.hpp"

namespace rotorhq::cli {
namespace {

struct SessionOptions {
  std::string path;
  std::string preset = std::string(sessions::kDefaultPreset);
  std::string name;
  bool force = false;
  bool json = false;
};

void RequirePath(const SessionOptions& o) {
  if (o.path.empty()) throw UsageError("--session needs the name of a session file.");
}

void PrintWarnings(const sessions::LoadedSession& loaded) {
  for (const std::string& w : loaded.warnings) fmt::print(stderr, "rotorhq: warning: {}\n", w);
}

int RunNew(const SessionOptions& o) {
  RequirePath(o);
  struct stat st {};
  if (!o.force && ::lstat(o.path.c_str(), &st) == 0) {
    throw UsageError(fmt::format(
        "session file '{}' already exists; pass --force to replace it (the old one is then "
        "kept as '{}.bak').",
        o.path, o.path));
  }
  sessions::Session session = sessions::MakePreset(o.preset);
  if (!o.name.empty()) session.name = o.name;
  const sessions::SessionLock lock = LockSessionOrThrow(o.path, "rotorhq session new");
  for (const std::string& n : sessions::CreateSessionFile(session, o.path, o.force)) {
    fmt::print(stderr, "rotorhq: {}\n", n);
  }
  fmt::print("Created session file '{}' from preset {}.\n", o.path, o.preset);
  return kExitOk;
}

std::string Count(std::size_t n, const char* one, const char* many) {
  return fmt::format("{} {}", n, n == 1 ? one : many);
}

void PrintSummary(const std::string& path, const sessions::LoadedSession& loaded) {
  const sessions::Session& s = loaded.session;
  const auto& a = s.aircraft;
  fmt::print("Session '{}' ({}), {} version {}{}\n", s.name, path, sessions::kSessionFormat,
             loaded.file_version,
             loaded.file_version == sessions::kSessionVersion
                 ? ""
                 : fmt::format(" (read as version {})", sessions::kSessionVersion));
  fmt::print("Aircraft: {}\n", a.name);
  fmt::print("  rotor R = {:g} m, {:g} rpm, {} blades, solidity {:g}; gross mass {:g} kg\n",
             a.rotor.radius_m, a.rotor.omega_rad_s * 60.0 / (2.0 * std::numbers::pi),
             a.rotor.num_blades, a.rotor.solidity, a.fuselage.gross_mass_kg);
  fmt::print("\n  {:<24} {:>11} {:>11} {:>11} {:>11} {:>11}  {}\n", "Design variables", "current",
             "start", "change", "lower", "upper", "unit");
  const auto& table = DesignTable();
  for (int i = 0; i < kNumDesignVariables; ++i) {
    const auto k = static_cast<std::size_t>(i);
    fmt::print("  X{} {:<9} {:<11} {:>11.5g} {:>11.5g} {:>+11.4g} {:>11.5g} {:>11.5g}  {}{}\n",
               i + 1, table[k].name, s.links[k], s.design[i], s.initial_design[i],
               s.design[i] - s.initial_design[i], s.bounds.lower[k], s.bounds.upper[k],
               table[k].unit, s.optimizer.frozen[k] ? "  (frozen)" : "");
  }
  fmt::print("\nSpecification: {}\n",
             s.spec_file ? fmt::format("built-in ADS-33 hover charts + '{}'", *s.spec_file)
                         : std::string("built-in ADS-33 hover charts"));
  const auto& m = s.problem.maneuvers;
  fmt::print(
      "Manoeuvres: roll {:g} deg, pitch {:g} deg, ramp {:g} s, duration {:g} s, {:g} Hz, rtol "
      "{:g}\n",
      m.roll_amplitude_rad * kRadToDeg, m.pitch_amplitude_rad * kRadToDeg, m.ramp_s, m.duration_s,
      m.sample_rate_hz, m.relative_tolerance);
  fmt::print("Objective: control effort, rate time constant {:g} s\n",
             s.problem.objective.rate_time_constant_s);
  const auto& c = s.problem.constraints;
  fmt::print(
      "Constraints: charts {}, {}, {}, {}; rotor margin {:g} 1/s, closed-loop margin {:g} 1/s\n",
      c.roll_quickness_chart, c.pitch_quickness_chart, c.roll_bandwidth_chart,
      c.pitch_bandwidth_chart, c.rotor_stability_margin_per_s, c.closed_loop_margin_per_s);
  std::string classes;
  for (const auto& [id, cls] : c.classes)
    classes += fmt::format("{}{} {}", classes.empty() ? "" : ", ", id, ToString(cls));
  std::string off;
  for (const std::string& id : c.off) off += (off.empty() ? "" : ", ") + id;
  fmt::print(
      "Classes: {} (the others their defaults); switched off: {}; design margin {:g} %, "
      "objective weight {:g} deg^2 s\n",
      classes.empty() ? "defaults" : classes, off.empty() ? "none" : off, 100 * c.design_margin,
      c.objective_weight);
  const auto& o = s.optimizer;
  fmt::print(
      "Optimizer: {}, quickness gradients roll {} / pitch {} (fits weighted {}), {} effort "
      "gradient, at most {} iterations, move limit {}, relative step {:g}, tolerance {:g}\n",
      ToString(o.algorithm), ToString(o.roll_quickness_gradient),
      ToString(o.pitch_quickness_gradient), ToString(o.fit_weighting), ToString(o.effort_gradient),
      o.max_iterations,
      o.use_move_limits ? fmt::format("{:g} %", o.move_limit_fraction * 100.0) : "off",
      o.relative_step, o.tolerance);
  std::size_t iterations = 0, evaluations = 0;
  for (const auto& r : s.history) {
    if (r.kind == "evaluation") {
      ++evaluations;
    } else {
      ++iterations;
    }
  }
  fmt::print("History: {} ({} optimizer, {} evaluations){}\n",
             Count(s.history.size(), "record", "records"), iterations, evaluations,
             loaded.replayed_records
                 ? fmt::format("; {} recovered from the journal", loaded.replayed_records)
                 : "");
  if (!s.history.empty()) {
    const auto& r = s.history.back();
    fmt::print("  last: k = {}, {}, objective {:g}, control effort {:g} deg^2 s, {}\n", r.k, r.kind,
               r.objective, r.control_effort,
               r.feasible ? "feasible" : fmt::format("max violation {:g}", r.max_violation));
  }
  fmt::print("Studies: {}\n", s.studies.empty() ? std::string("none") : Count(s.studies.size(), "study", "studies"));
  for (const auto& st : s.studies) {
    const auto& sum = st.summary;
    const std::string done =
        sum.contains("done") ? fmt::format("{} of {} points in its last run", sum["done"].dump(),
                                           StudyPointCount(st.spec))
                             : fmt::format("{} points, not run yet", StudyPointCount(st.spec));
    fmt::print("  \"{}\": {} {}, {}; rows in {}\n", st.spec.name, ToString(st.spec.kind),
               fmt::join(StudyInputNames(st.spec), " x "), done, st.spec.csv);
  }
  fmt::print("Notes: {}\n", s.notes.empty() ? "(none)" : s.notes);
}

int RunShow(const SessionOptions& o) {
  RequirePath(o);
  const sessions::LoadedSession loaded = sessions::LoadSession(o.path);
  PrintWarnings(loaded);
  const std::optional<sessions::LockHolder> holder = sessions::RunningLockHolder(o.path);
  if (holder) {
    // Its journal is that program's unsaved work, not a crash's to recover.
    fmt::print(stderr,
               "rotorhq: '{}' is open in {}; shown with that program's unsaved work from its "
               "journal{}, which is not in the file until it saves.\n",
               o.path, holder->pid != 0 ? holder->Describe() : "another program",
               loaded.replayed_records || loaded.state_recovered ? "" : " (none yet)");
  }
  for (const std::string& n : loaded.notices) {
    // (With a running holder the recovery notices would speak of a crash that did not happen.)
    if (holder && n.starts_with("Recovered")) continue;
    fmt::print(stderr, "rotorhq: {}\n", n);
  }
  if (o.json) {
    fmt::print("{}", sessions::SerializeSession(loaded.session));
    return kExitOk;
  }
  PrintSummary(o.path, loaded);
  return kExitOk;
}

int RunValidate(const SessionOptions& o) {
  RequirePath(o);
  const sessions::LoadedSession loaded = sessions::LoadSession(o.path);
  (void)sessions::ResolveCharts(loaded.session, o.path);
  PrintWarnings(loaded);
  std::string extra;
  if (loaded.file_version != sessions::kSessionVersion) {
    extra += fmt::format("; version {} (run 'rotorhq session upgrade' to rewrite it as version {})",
                         loaded.file_version, sessions::kSessionVersion);
  }
  if (loaded.replayed_records)
    extra += fmt::format("; {} more in its journal", loaded.replayed_records);
  if (!loaded.warnings.empty())
    extra += fmt::format("; {}", Count(loaded.warnings.size(), "warning", "warnings"));
  fmt::print("{}: valid {} '{}', {}{}.\n", o.path, sessions::kSessionFormat, loaded.session.name,
             Count(loaded.session.history.size(), "history record", "history records"), extra);
  return kExitOk;
}

int RunUpgrade(const SessionOptions& o) {
  RequirePath(o);
  const sessions::SessionLock lock = LockSessionOrThrow(o.path, "rotorhq session upgrade");
  const sessions::LoadedSession loaded = sessions::LoadSession(o.path);
  PrintWarnings(loaded);
  if (loaded.file_version == sessions::kSessionVersion) {
    fmt::print("{} is already version {}; nothing to do.\n", o.path, sessions::kSessionVersion);
    return kExitOk;
  }
  const sessions::SaveResult saved = sessions::SaveSession(loaded.session, o.path);
  fmt::print("Upgraded {} from version {} to version {}{}{}.\n", o.path, loaded.file_version,
             sessions::kSessionVersion,
             saved.backup_path.empty()
                 ? ""
                 : fmt::format(" (the previous file is kept as {})", saved.backup_path),
             loaded.replayed_records
                 ? fmt::format("; {} journal records folded in", loaded.replayed_records)
                 : "");
  if (!saved.journal_problem.empty())
    fmt::print(stderr, "rotorhq: warning: {}\n", saved.journal_problem);
  return kExitOk;
}

}  // namespace

void RegisterSessionCommands(CLI::App& app, Runner& selected) {
  auto* session =
      app.add_subcommand("session", "Session files: create, inspect, validate and upgrade them");
  session->require_subcommand(1);
  auto o = std::make_shared<SessionOptions>();
  // A sub-command on the session file --session FILE that runs `run` on the options.
  const auto add = [&](const char* name, const char* description, const char* file_help,
                       int (*run)(const SessionOptions&)) {
    auto* cmd = session->add_subcommand(name, description);
    cmd->add_option("--session", o->path, file_help)->required();
    cmd->callback([&selected, o, run] { selected = [o, run] { return run(*o); }; });
    return cmd;
  };

  auto* create =
      add("new", "Create a session file from a preset", "session file to create", RunNew);
  create->add_option("--preset", o->preset, "bo105-hover | paper-table2-initial")
      ->capture_default_str();
  create->add_option("--name", o->name, "title of the session (default: the preset's name)");
  create->add_flag("--force", o->force,
                   "replace an existing file (the old one is kept as FILE.bak)");
  auto* show = add("show", "Summarize a session file (design with units, settings, history)",
                   "session file", RunShow);
  show->add_flag("--json", o->json,
                 "print the whole session document (with any journal records replayed)");
  add("validate", "Check a session file; exit 0 if good, 2 with the reason if not", "session file",
      RunValidate);
  add("upgrade", "Rewrite an older session file in the current version", "session file",
      RunUpgrade);
}

}  // namespace rotorhq::cli
