// rotorhq study: trade studies around the session's design (core/optimize/study.hpp) on the cores
// of one machine, or over MPI ranks under mpirun (src/study_mpi.hpp); rows to a CSV
// (sessions/study_file.hpp), the description and a summary into the session.
#include <fmt/format.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <memory>
#include <mutex>
#include <thread>

#include "core/model/parallel_for.hpp"
#include "core/optimize/study.hpp"
#include "sessions/safe_file.hpp"
#include "sessions/session_file.hpp"
#include "sessions/stop_signal.hpp"
#include "sessions/study_file.hpp"
#include "src/case.hpp"
#include "src/cli_common.hpp"
#include "src/problem_options.hpp"
#include "src/report.hpp"
#include "src/study_mpi.hpp"
#include "src/study_svg.hpp"

namespace rotorhq::cli {

namespace {

struct StudyOptions {
  std::string session;
  std::string study;  // --study NAME: one the session describes
  std::string kind;
  std::vector<std::string> vary;
  std::vector<std::string> param;
  std::optional<int> points;
  std::optional<long long> seed;
  std::optional<int> max_iterations;
  std::string name;
  std::string csv;
  bool resume = false;
  bool overwrite = false;
  std::optional<int> threads;
  bool json = false;
  bool quiet = false;
  std::string svg;             // --svg FILE: the study's picture
  std::string svg_constraint;  // --svg-constraint ID
};

double Now() {
  using namespace std::chrono;
  return duration<double>(steady_clock::now().time_since_epoch()).count();
}

std::vector<std::string> SplitColon(const std::string& s) {
  std::vector<std::string> parts(1);
  for (char c : s) {
    if (c == ':') {
      parts.emplace_back();
    } else {
      parts.back() += c;
    }
  }
  return parts;
}

double ParseNumber(const std::string& text, const std::string& option, const std::string& value) {
  try {
    std::size_t used = 0;
    const double v = std::stod(text, &used);
    if (used == text.size() && std::isfinite(v)) return v;
  } catch (const std::exception&) {
  }
  throw UsageError(fmt::format("{} '{}': \"{}\" is not a number.", option, value, text));
}

// --vary NAME=LO:HI[:COUNT]
StudyVariable ParseVary(const std::string& v, bool grid) {
  const auto eq = v.find('=');
  const auto parts = SplitColon(eq == std::string::npos ? "" : v.substr(eq + 1));
  if (eq == std::string::npos || parts.size() != (grid ? 3u : 2u)) {
    throw UsageError(fmt::format("--vary '{}': expected NAME=LOWER:UPPER{} (SI units, e.g. {}).", v,
                                 grid ? ":COUNT" : "",
                                 grid ? "k_beta=90000:150000:11" : "k_beta=90000:150000"));
  }
  StudyVariable out;
  out.name = v.substr(0, eq);
  out.lower = ParseNumber(parts[0], "--vary", v);
  out.upper = ParseNumber(parts[1], "--vary", v);
  if (grid) {
    const double n = ParseNumber(parts[2], "--vary", v);
    if (n != std::floor(n) || n < 0 || n > 1e6) {
      throw UsageError(fmt::format("--vary '{}': the count \"{}\" is not a whole number of points.", v, parts[2]));
    }
    out.count = static_cast<int>(n);
  }
  return out;
}

// --param NAME=normal:MEAN:SD | NAME=normal:P% | NAME=uniform:LO:HI | NAME=uniform:P%
StudyParameter ParseParam(const std::string& v, const Aircraft& aircraft, const Design& design) {
  const auto eq = v.find('=');
  const std::string usage = fmt::format(
      "--param '{}': expected NAME=normal:MEAN:SD, NAME=normal:P% (mean the session's value, sd P % "
      "of it), NAME=uniform:LOWER:UPPER or NAME=uniform:P% (the session's value +- P %).",
      v);
  if (eq == std::string::npos) throw UsageError(usage);
  StudyParameter p;
  p.name = v.substr(0, eq);
  const auto parts = SplitColon(v.substr(eq + 1));
  const auto d = ParseDistribution(parts[0]);
  if (!d || parts.size() < 2 || parts.size() > 3) throw UsageError(usage);
  p.distribution = *d;
  if (parts.size() == 3) {
    p.a = ParseNumber(parts[1], "--param", v);
    p.b = ParseNumber(parts[2], "--param", v);
    return p;
  }
  if (parts[1].empty() || parts[1].back() != '%') throw UsageError(usage);
  const double pct = ParseNumber(parts[1].substr(0, parts[1].size() - 1), "--param", v);
  double nominal = 0;
  if (const UncertainQuantity* q = FindUncertainQuantity(p.name)) {
    nominal = q->get(aircraft);
  } else if (const auto i = FindDesignVariable(p.name)) {
    nominal = design[*i];
  } else {
    // ValidateStudy names the choices.
    return p;
  }
  const double spread = std::abs(nominal) * pct / 100.0;
  if (p.distribution == Distribution::kNormal) {
    p.a = nominal;
    p.b = spread;
  } else {
    p.a = nominal - spread;
    p.b = nominal + spread;
  }
  return p;
}

std::string Slug(const std::string& name) {
  std::string s;
  for (char c : name) {
    const bool keep = std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_';
    s += keep ? c : '-';
  }
  return s.empty() ? "study" : s;
}

std::string DefaultName(const StudySpec& spec) {
  std::string s(ToString(spec.kind));
  for (const std::string& n : StudyInputNames(spec)) s += "-" + n;
  return s;
}

// The study to run: --study NAME from the session, or the one the options describe.
StudySpec SpecFromOptions(const StudyOptions& o, const Case& c) {
  const bool described = !o.kind.empty() || !o.vary.empty() || !o.param.empty() || o.points ||
                         o.seed || o.max_iterations;
  if (!o.study.empty()) {
    if (!o.name.empty()) {
      throw UsageError(fmt::format("--name names a new study; --study '{}' runs one the session "
                                   "describes: give one or the other.",
                                   o.study));
    }
    if (described) {
      throw UsageError(fmt::format(
          "--study '{}' runs the study the session describes; --kind, --vary, --param, --points, "
          "--seed and --max-iterations describe a new one: give one or the other.",
          o.study));
    }
    for (const auto& s : c.session.studies) {
      if (s.spec.name == o.study) {
        StudySpec spec = s.spec;
        if (!o.csv.empty()) spec.csv = o.csv;
        return spec;
      }
    }
    std::string names;
    for (const auto& s : c.session.studies) names += (names.empty() ? "" : ", ") + s.spec.name;
    throw UsageError(fmt::format("The session '{}' has no study \"{}\" ({}).", c.label, o.study,
                                 names.empty() ? "it has none" : "it has: " + names));
  }
  if (o.kind.empty()) {
    throw UsageError(
        "rotorhq study needs --kind grid|lhs|montecarlo|multistart (a new study) or --study NAME "
        "(one the session describes).");
  }
  const auto kind = ParseStudyKind(o.kind);
  if (!kind) {
    throw UsageError(fmt::format(
        "--kind '{}': unknown kind (expected one of: grid, lhs, montecarlo, multistart).", o.kind));
  }
  StudySpec spec;
  spec.kind = *kind;
  for (const std::string& v : o.vary) spec.variables.push_back(ParseVary(v, *kind == StudyKind::kGrid));
  for (const std::string& p : o.param) spec.parameters.push_back(ParseParam(p, c.aircraft(), c.design()));
  if (*kind == StudyKind::kGrid && o.points) {
    throw UsageError("--points is not an option of a grid: its points are the product of the "
                     "--vary counts.");
  }
  // A grid's points are its counts' product: the field stays 0, as the session file has it.
  if (*kind != StudyKind::kGrid) spec.points = o.points.value_or(*kind == StudyKind::kMultistart ? 8 : 100);
  if (o.seed) {
    if (*kind == StudyKind::kGrid) throw UsageError("--seed is not an option of a grid: it draws nothing.");
    if (*o.seed < 0 || *o.seed > (1LL << 53)) throw UsageError("--seed must be from 0 to 2^53.");
    spec.seed = static_cast<std::uint64_t>(*o.seed);
  }
  if (o.max_iterations) {
    if (*kind != StudyKind::kMultistart) {
      throw UsageError("--max-iterations is an option of a multistart study, which runs optimizations.");
    }
    spec.max_iterations = *o.max_iterations;
  }
  spec.name = o.name.empty() ? DefaultName(spec) : o.name;
  if (!o.csv.empty()) {
    spec.csv = o.csv;
  } else if (!c.session_path.empty()) {
    spec.csv = std::filesystem::path(c.session_path).stem().string() + "." + Slug(spec.name) + ".csv";
  } else {
    spec.csv = Slug(spec.name) + ".csv";
  }
  for (const auto& s : c.session.studies) {
    if (s.spec.name != spec.name && s.spec.csv == spec.csv) {
      throw UsageError(fmt::format("The study \"{}\" of the session already writes its rows to '{}'; "
                                   "give this one another file with -o.",
                                   s.spec.name, spec.csv));
    }
    if (s.spec.name == spec.name && !(s.spec == spec)) {
      throw UsageError(fmt::format(
          "The session already has a study \"{}\" with another description; run it with --study "
          "\"{}\", or give the new one another --name.",
          spec.name, spec.name));
    }
  }
  return spec;
}

// The CSV's path on disk: relative to the session's folder (as the session stores it), or to the
// working directory for the built-in case.
std::string CsvPathOnDisk(const StudySpec& spec, const Case& c) {
  const std::filesystem::path p(spec.csv);
  if (p.is_absolute() || c.session_path.empty()) return spec.csv;
  return (std::filesystem::path(sessions::FolderOf(c.session_path)) / p).string();
}

// What would fail only after the points: the picture's target and form, the session's folder,
// and a CSV that is the session file itself.
void CheckBeforeRunning(const StudyOptions& o, const Case& c, const StudySpec& spec) {
  namespace fs = std::filesystem;
  const std::string csv = CsvPathOnDisk(spec, c);
  std::error_code ec;
  if (!c.session_path.empty() && fs::equivalent(csv, c.session_path, ec)) {
    throw UsageError(fmt::format("-o '{}' is the session file itself: the rows need a file of their own.", spec.csv));
  }
  if (!o.svg.empty()) {
    if (spec.kind != StudyKind::kMonteCarlo && spec.variables.size() < 2) {
      throw UsageError(fmt::format("--svg draws a map of two variables; study \"{}\" varies one.", spec.name));
    }
    const std::string dir = sessions::FolderOf(o.svg);
    if (::access(dir.c_str(), W_OK) != 0) {
      throw UsageError(fmt::format("--svg '{}': the folder '{}' does not exist or cannot be written.", o.svg, dir));
    }
  }
  if (!c.session_path.empty()) {
    const std::string dir = sessions::FolderOf(c.session_path);
    if (::access(dir.c_str(), W_OK) != 0) {
      throw UsageError(fmt::format("The session's folder '{}' cannot be written: the study's summary "
                                   "could not be saved in '{}'.",
                                   dir, c.session_path));
    }
  }
}

struct Progress {
  long long total = 0;
  long long done = 0;
  long long failed = 0;
  double start = Now();
  double last = Now();
  bool quiet = false;
  void Row(const StudyRow& r) { Row(r.status == "ok" || r.evaluated); }
  void Row(bool ok) {
    ++done;
    failed += ok ? 0 : 1;
    const double t = Now();
    if (quiet || t - last < 5.0) return;
    last = t;
    const double rate = done / std::max(1e-9, t - start);
    fmt::print(stderr, "study: {}/{} points ({:.0f} %), {} failed, {:.1f} points/s, {:.0f} s left\n",
               done, total, 100.0 * done / std::max<long long>(1, total), failed, rate,
               (total - done) / std::max(1e-9, rate));
  }
};

int RunStudy(const StudyOptions& o) {
  if (o.resume && o.overwrite) throw UsageError("--resume and --overwrite cannot be given together.");
  const bool under_mpi = LaunchedByMpi() && LaunchedJobSize() > 1;
  if (under_mpi && !MpiAvailable()) {
    throw UsageError(fmt::format(
        "rotorhq was started by an MPI launcher with {} processes but was built without MPI: each "
        "would run the whole study; rebuild with Open MPI installed (libopenmpi-dev) or run it "
        "without mpirun.",
        LaunchedJobSize()));
  }
  if (under_mpi && o.threads) {
    throw UsageError("--threads is for one machine; under mpirun each rank computes on one thread (give mpirun -n instead).");
  }
  std::unique_ptr<MpiJob> job;
  if (under_mpi) job = std::make_unique<MpiJob>();
  const int rank = job ? job->rank() : 0;
  const int processes = job ? job->size() : 1;

  // Everything that can fail before the points is checked on every rank alike (rank 0 first loads
  // the session, creating it if needed, and takes its lock); rank 0 reports a failure, and every
  // rank ends.
  std::optional<Case> c;
  std::optional<StudySpec> spec;
  std::optional<Problem> problem;
  std::optional<StudyPlan> plan;
  std::unique_ptr<sessions::StudyCsvWriter> writer;
  std::string header, csv_path;
  auto attempt = [&](const std::function<void()>& step) {
    std::string error;
    try {
      step();
    } catch (const UsageError& e) {
      error = e.what();
    } catch (const std::invalid_argument& e) {  // FileError, the validators
      error = e.what();
    } catch (const std::exception& e) {
      if (!job) throw;
      error = fmt::format("internal error: {}", e.what());  // every rank must still agree below
    }
    if (!job) {
      if (!error.empty()) throw UsageError(error);
      return true;
    }
    if (job->AllOk(error.empty())) return true;
    // Every rank usually fails alike: rank 0 says it once; another rank speaks only for itself.
    const bool root_failed = !job->RootOk(error.empty());
    if (!error.empty() && (rank == 0 || !root_failed)) {
      fmt::print(stderr, "rotorhq: {}{}\n", rank == 0 ? "" : fmt::format("rank {}: ", rank), error);
    }
    return false;
  };
  if (!attempt([&] {
        if (rank == 0) c = o.session.empty() ? DefaultCase() : LoadCaseForWriting(o.session, "rotorhq study");
      })) {
    return kExitUsage;
  }
  if (!attempt([&] {
        if (rank != 0) c = o.session.empty() ? DefaultCase() : LoadCaseForCommand(o.session);
        spec = SpecFromOptions(o, *c);
        try {
          ValidateStudy(*spec, c->session.bounds);
        } catch (const std::invalid_argument& e) {
          throw UsageError(fmt::format("Study \"{}\": {}", spec->name, e.what()));
        }
        CheckBeforeRunning(o, *c, *spec);
        problem = MakeProblem(*c, ProblemOptions{});
        plan.emplace(*spec, c->session.bounds);
        if (!o.svg_constraint.empty() && !problem->constraints.Find(o.svg_constraint)) {
          throw UsageError(fmt::format("--svg-constraint \"{}\" is not a constraint of the problem.",
                                       o.svg_constraint));
        }
        if (!o.svg_constraint.empty() && o.svg.empty()) {
          throw UsageError("--svg-constraint chooses the constraint of --svg's picture, which is not given.");
        }
        header = StudyCsvHeader(*spec, *problem);
        csv_path = CsvPathOnDisk(*spec, *c);
        if (rank == 0) {
          const auto mode = o.resume      ? sessions::StudyCsvMode::kResume
                            : o.overwrite ? sessions::StudyCsvMode::kOverwrite
                                          : sessions::StudyCsvMode::kNew;
          writer = std::make_unique<sessions::StudyCsvWriter>(
              csv_path, header, *plan, mode, sessions::StudyBasis(c->session, *spec, c->session_path));
        }
      })) {
    return kExitUsage;
  }

  // The points still to compute, in index order; rank 0 knows which are done and tells the rest.
  std::vector<long long> todo;
  for (long long i = 0; i < plan->size(); ++i) {
    if (rank != 0 || !writer->done().count(i)) todo.push_back(i);
  }
  const int threads =
      job ? 1 : std::max(1, o.threads.value_or(static_cast<int>(std::thread::hardware_concurrency())));
  if (rank == 0 && !o.quiet && !o.json) {
    fmt::print("Study \"{}\" ({}) of {}: {} points, {} to compute{}, on {} process{} x {} thread{}\n",
               spec->name, ToString(spec->kind), c->label, plan->size(),
               plan->size() - static_cast<long long>(writer->done().size()),
               writer->resumed_rows()
                   ? fmt::format(" ({} kept from the earlier run{})", writer->resumed_rows(),
                                 writer->dropped_torn_line() ? ", its torn last row dropped" : "")
                   : "",
               processes, processes == 1 ? "" : "es", threads, threads == 1 ? "" : "s");
    fmt::print("  rows: {}\n", csv_path);
    std::fflush(stdout);
  }
  sessions::ClearStopRequest();
  if (rank == 0) {
    sessions::InstallStopSignalHandlers();
    sessions::InstallInterruptHandler();
  }
  std::atomic<double> compute_seconds{0.0};
  auto compute = [&](long long i) {
    const double t = ThreadCpuSeconds();
    std::string line;
    try {
      line = StudyCsvLine(RunStudyPoint(*problem, c->design(), c->session.bounds,
                                        c->session.optimizer, *plan, i));
    } catch (const std::exception& e) {  // out of memory: the other ranks would wait forever
      if (job) {
        fmt::print(stderr, "rotorhq: rank {}: point {}: {}\n", rank, i, e.what());
        job->Abort(70);
      }
      StudyRow r;  // on threads: a row that says so
      r.index = i;
      r.inputs = plan->Inputs(i);
      r.g.assign(problem->constraints.size(), std::nullopt);
      r.levels.assign(problem->constraints.size(), std::nullopt);
      r.multistart = spec->kind == StudyKind::kMultistart;
      r.status = "internal error";
      r.message = e.what();
      line = StudyCsvLine(r);
    }
    double expected = compute_seconds.load();
    while (!compute_seconds.compare_exchange_weak(expected, expected + ThreadCpuSeconds() - t)) {
    }
    return line;
  };
  Progress progress;
  progress.quiet = o.quiet || o.json;
  progress.total = rank == 0 ? static_cast<long long>(todo.size()) : 0;
  const double t0 = Now();
  MpiRunStats mpi_stats;
  if (job) {
    // Only rank 0's list matters: it hands the indices out.
    mpi_stats = job->Run(
        rank == 0 ? todo : std::vector<long long>{}, compute,
        [&](long long i, const std::string& line) {
          try {
            writer->Append(i, line);
          } catch (const std::exception& e) {
            // The other ranks wait for work: end the whole job (the rows so far are kept).
            fmt::print(stderr, "rotorhq: {}\n", e.what());
            job->Abort(kExitUsage);
          }
          // Evaluated (its feasible field set): ok, or an optimizer's ending of a multi-start.
          const auto f = SplitCsvLine(line);
          const std::size_t feasible_col = 2 + plan->Inputs(i).size();
          progress.Row(f && f->size() > feasible_col && !(*f)[feasible_col].empty());
        },
        [] { return sessions::StopRequested(); });
  } else {
    std::mutex m;
    std::string write_error;
    ParallelFor(static_cast<int>(todo.size()), threads, [&](int k) {
      if (sessions::StopRequested()) return;
      {
        std::lock_guard<std::mutex> l(m);
        if (!write_error.empty()) return;
      }
      const long long i = todo[static_cast<std::size_t>(k)];
      const StudyRow row = RunStudyPoint(*problem, c->design(), c->session.bounds,
                                         c->session.optimizer, *plan, i);
      const std::string line = StudyCsvLine(row);
      std::lock_guard<std::mutex> l(m);
      try {
        writer->Append(i, line);
      } catch (const std::exception& e) {
        write_error = e.what();
        return;
      }
      progress.Row(row);
    });
    if (!write_error.empty()) throw sessions::FileError(write_error);
  }
  if (rank != 0) return kExitOk;
  const double wall = Now() - t0;
  const sessions::StudyCsvRows rows = writer->Finish();
  const bool complete = static_cast<long long>(rows.lines.size()) == plan->size();
  sessions::StudyRunInfo info{wall, processes, threads, spec->csv};
  const nlohmann::json summary = sessions::StudySummary(*spec, plan->size(), rows, info);
  const long long computed = job ? mpi_stats.points : progress.done;
  // A resume that computed nothing leaves the session's summary (and its run's time) as it was.
  bool unchanged = false;
  for (const auto& st : c->session.studies) {
    unchanged = unchanged || (computed == 0 && st.spec == *spec && st.summary.contains("done") &&
                              st.summary["done"] == rows.lines.size());
  }
  std::string saved;
  if (!c->session_path.empty() && !unchanged) {
    sessions::Session session = c->session;
    bool found = false;
    for (auto& s : session.studies) {
      if (s.spec.name == spec->name) {
        s.spec = *spec;
        s.summary = summary;
        found = true;
      }
    }
    if (!found) session.studies.push_back({*spec, summary});
    sessions::SaveSession(session, c->session_path);
    saved = c->session_path;
  }
  std::string svg_note;
  if (!o.svg.empty()) {
    const std::string text = StudySvg({*spec, summary}, ui::LoadStudyTable(csv_path),
                                      o.svg_constraint, c->design());
    sessions::WriteFileAtomically(o.svg, text, "SVG file", {.overwrite = true, .keep_backup = false});
    svg_note = o.svg;
  }
  // A point's cost: its CPU time (this process's points; under MPI the wall time's share).
  const double per_point = computed <= 0 ? 0.0
                           : job         ? wall * processes / computed
                                         : compute_seconds.load() / computed;
  if (o.json) {
    Json j = {{"study", spec->name},
              {"kind", std::string(ToString(spec->kind))},
              {"csv", csv_path},
              {"complete", complete},
              {"computed", computed},
              {"wall_s", wall},
              {"processes", processes},
              {"threads_per_process", threads},
              {"points_per_s", computed / std::max(1e-9, wall)}};
    if (job) j["mpi_seconds_per_point"] = computed ? mpi_stats.mpi_seconds / computed : 0.0;
    j["summary"] = Json::parse(summary.dump());
    if (!saved.empty()) j["session"] = saved;
    if (!svg_note.empty()) j["svg"] = svg_note;
    fmt::print("{}\n", j.dump(2));
  } else if (!o.quiet) {
    fmt::print("\n{} {} points in {:.1f} s ({:.2f} points/s, {:.3f} s of CPU per point){}\n",
               complete ? "Done:" : "Stopped:", computed, wall, computed / std::max(1e-9, wall),
               per_point,
               job ? fmt::format("; MPI layer {:.3f} ms per point ({:.3f} % of a point)",
                                 computed ? 1e3 * mpi_stats.mpi_seconds / computed : 0.0,
                                 computed && per_point > 0
                                     ? 100.0 * mpi_stats.mpi_seconds / computed / per_point
                                     : 0.0)
                   : "");
    fmt::print("  {} of {} points in the CSV: {} feasible, {} at Level 1{}\n", rows.lines.size(),
               plan->size(), summary.value("feasible", 0), summary.value("level1", 0),
               summary.contains("probability_of_leaving_level1")
                   ? fmt::format("; probability of leaving Level 1 {:.3f} (95 %: {:.3f}-{:.3f}, over "
                                 "the {} points whose Level is known)",
                                 summary["probability_of_leaving_level1"].get<double>(),
                                 summary["probability_of_leaving_level1_ci95"][0].get<double>(),
                                 summary["probability_of_leaving_level1_ci95"][1].get<double>(),
                                 summary["level_determined"].get<int>())
                   : "");
    for (const auto& [status, n] : summary["by_status"].items()) {
      if (status != "ok") fmt::print("  {} point(s) with status \"{}\"\n", n.get<int>(), status);
    }
    if (summary.contains("best")) {
      fmt::print("  best feasible: point {} with objective {:.4f}\n",
                 summary["best"]["index"].get<long long>(), summary["best"]["objective"].get<double>());
    }
    if (summary.contains("sensitivity") && !summary["sensitivity"]["objective"].empty()) {
      fmt::print("  objective sensitivity (standardized coefficients):");
      for (const auto& e : summary["sensitivity"]["objective"]) {
        fmt::print(" {} {:+.3f}", e["input"].get<std::string>(), e["coefficient"].get<double>());
      }
      fmt::print("\n");
    }
    if (!saved.empty()) fmt::print("  saved the study and its summary in {}\n", saved);
    if (!svg_note.empty()) fmt::print("  picture: {}\n", svg_note);
    if (!complete) fmt::print("  --resume continues it\n");
  }
  if (sessions::StopRequested()) return 128 + sessions::StopSignal();
  return complete ? kExitOk : kExitNumerical;
}

}  // namespace

void RegisterStudyCommand(CLI::App& app, Runner& selected) {
  auto o = std::make_shared<StudyOptions>();
  auto* cmd = app.add_subcommand(
      "study",
      "Trade study around the design: grid, Latin hypercube, Monte Carlo or multi-start; threads, "
      "or MPI ranks under mpirun");
  AddSessionOption(cmd, o->session);
  cmd->add_option("--study", o->study, "run the study of this name that the session describes");
  cmd->add_option("--kind", o->kind, "a new study: grid, lhs, montecarlo or multistart");
  cmd->add_option("--vary", o->vary,
                  "grid NAME=LOWER:UPPER:COUNT, lhs/multistart NAME=LOWER:UPPER (SI; repeatable)");
  cmd->add_option("--param", o->param,
                  "montecarlo: NAME=normal:MEAN:SD, NAME=normal:P%, NAME=uniform:LOWER:UPPER or "
                  "NAME=uniform:P% (ixx, iyy, izz, ixz, gross_mass, lock_number, blade_inertia, "
                  "hinge_offset, or a design variable for a gain's tolerance)");
  cmd->add_option("--points", o->points, "lhs, montecarlo, multistart: number of points (100; 8)");
  cmd->add_option("--seed", o->seed, "lhs, montecarlo, multistart: the draws' seed (1)");
  cmd->add_option("--max-iterations", o->max_iterations, "multistart: per optimization (15)");
  cmd->add_option("--name", o->name, "the study's name in the session (default from its kind)");
  cmd->add_option("-o,--csv", o->csv,
                  "the rows' CSV (default SESSION.NAME.csv beside the session)");
  cmd->add_flag("--resume", o->resume, "continue a stopped run: keep the CSV's rows, skip them");
  cmd->add_flag("--overwrite", o->overwrite, "start the CSV again even if it has rows");
  cmd->add_option("--threads", o->threads, "threads on one machine (default: every core)")
      ->check(CLI::Range(1, 256));
  cmd->add_option("--svg", o->svg,
                  "also draw the study as SVG: a grid's map of a constraint's g with its Level "
                  "regions and the g = 0 contour, a hypercube's points, a Monte Carlo histogram");
  cmd->add_option("--svg-constraint", o->svg_constraint,
                  "the constraint --svg draws (default: the first, roll quickness)");
  cmd->add_flag("--json", o->json, "machine-readable summary on stdout");
  cmd->add_flag("--quiet", o->quiet, "no progress and no summary");
  cmd->callback([&selected, o] {
    selected = [o] { return RunStudy(*o); };
  });
}

}  // namespace rotorhq::cli
