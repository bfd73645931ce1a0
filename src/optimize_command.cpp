// rotorhq optimize: run the optimizer on the current case, with a progress line and a JSON record.
#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <memory>
#include <optional>
#include <sstream>
#include <thread>

#include "core/optimize/margin_search.hpp"
#include "core/optimize/optimizer.hpp"
#include "sessions/journal.hpp"
#include "sessions/session.hpp"
#include "sessions/session_file.hpp"
#include "sessions/stop_signal.hpp"
#include "src/case.hpp"
#include "src/cli_common.hpp"
#include "src/problem_options.hpp"
#include "src/report.hpp"

namespace rotorhq::cli {

Json OptimizationToJson(const Optimizer& opt) {
  Json j;
  j["iterations"] = Json::array();
  j["rejected"] = Json::array();
  for (const auto& r : opt.history())
    (r.accepted ? j["iterations"] : j["rejected"]).push_back(sessions::RecordToJson(r));
  const OptimizerSummary& s = opt.summary();
  j["initial_objective"] = s.initial_objective;
  j["final_objective"] = s.final_objective;
  j["initial_control_effort"] = s.initial_control_effort;
  j["final_control_effort"] = s.final_control_effort;
  j["initial_feasible"] = s.initial_feasible;
  j["feasible"] = s.final_feasible;
  j["status"] = std::string(ToString(s.status));
  j["message"] = s.message;
  j["summary"] = s.OneLine();
  j["phase"] = std::string(ToString(s.phase));
  j["soft_unmet"] = s.soft_unmet;
  j["soft_unmet_constraints"] = Json::array();
  if (!s.soft_unmet.empty()) {
    for (const ConstraintValue& c : opt.current().constraints) {
      if (c.on && c.cls == ConstraintClass::kSoft && (!c.known || c.value > 0.0)) {
        j["soft_unmet_constraints"].push_back(
            {{"name", c.name}, {"value", c.known ? Json(c.value) : Json(nullptr)}});
      }
    }
  }
  j["design_margin"] = opt.problem().settings.constraints.design_margin;
  j["function_evaluations"] = s.function_evaluations;
  j["gradient_evaluations"] = s.gradient_evaluations;
  j["wall_time_s"] = s.wall_time_s;
  j["gradient_wall_time_s"] = s.gradient_wall_s;
  j["gradient_cpu_time_s"] = s.gradient_cpu_s;
  j["quickness_gradient_cpu_time_s"] = s.quickness_gradient_cpu_s;
  j["evaluation_worker_cpu_time_s"] = s.evaluation_worker_cpu_s;
  j["algorithm"] = std::string(ToString(opt.settings().algorithm));
  j["gradients"] = std::string(ToString(opt.settings().roll_quickness_gradient));
  j["fit_weighting"] = std::string(ToString(opt.settings().fit_weighting));
  j["effort_gradient"] = std::string(ToString(opt.settings().effort_gradient));
  j["final_design"] = DesignToJson(opt.current().design);
  return j;
}

namespace {

// Flags left out keep the session's optimizer settings (the defaults for a new session).
struct OptimizeOptions {
  std::optional<std::string> gradients;
  std::optional<std::string> fit_weighting;
  std::optional<std::string> effort_gradient;
  std::optional<std::string> algorithm;
  std::optional<int> max_iterations;
  std::optional<double> move_limit;
  bool no_move_limits = false;
  std::optional<std::string> freeze;
  bool json = false;
  bool quiet = false;
  bool no_save = false;
  bool max_margin = false;                         ///< the design-margin search instead
  std::optional<double> margin_tolerance_percent;  ///< its bracket tolerance
  std::string session;
};

// The session's optimizer settings with the command-line flags applied.
OptimizerSettings SettingsFor(const sessions::Session& session, const OptimizeOptions& o) {
  OptimizerSettings s = session.optimizer;
  if (o.gradients)
    s.roll_quickness_gradient = s.pitch_quickness_gradient = ParseMethodOrThrow(*o.gradients);
  if (o.fit_weighting) s.fit_weighting = ParseFitWeightingOrThrow(*o.fit_weighting);
  if (o.effort_gradient) {
    const auto e = ParseEffortGradient(*o.effort_gradient);
    if (!e) {
      throw UsageError(fmt::format("unknown --effort-gradient '{}'; use nonlinear or linearized.",
                                   *o.effort_gradient));
    }
    s.effort_gradient = *e;
  }
  if (o.algorithm) {
    const auto alg = ParseAlgorithm(*o.algorithm);
    if (!alg)
      throw UsageError(
          fmt::format("unknown algorithm '{}'; use slsqp, ccsa or cobyla.", *o.algorithm));
    s.algorithm = *alg;
  }
  if (o.max_iterations) {
    if (*o.max_iterations < 0 || *o.max_iterations > 10000)
      throw UsageError("--max-iter must be between 0 and 10000.");
    s.max_iterations = *o.max_iterations;
  }
  if (o.move_limit) {
    if (!(*o.move_limit > 0.0 && *o.move_limit <= 10.0))
      throw UsageError("--move-limit must be in (0, 10] (a fraction of each variable).");
    if (o.no_move_limits) throw UsageError("give --move-limit or --no-move-limits, not both.");
    s.move_limit_fraction = *o.move_limit;
    s.use_move_limits = true;
  }
  if (o.no_move_limits) s.use_move_limits = false;
  if (o.freeze) {
    s.frozen = {};
    std::stringstream ss(*o.freeze);
    for (std::string name; std::getline(ss, name, ',');) {
      if (name.empty()) continue;
      const auto i = FindDesignVariable(name);
      if (!i) throw UsageError(fmt::format("--freeze: unknown design variable '{}'.", name));
      s.frozen[static_cast<std::size_t>(*i)] = true;
    }
  }
  return s;
}

// The session's history as this run adds to it: every record (accepted, rejected) goes to the
// journal (fsync'ed) as soon as the optimizer makes it, numbered on from the session's last
// iteration.
class SessionRecorder {
 public:
  SessionRecorder(const Case& c, bool enabled)
      : path_(enabled ? c.session_path : std::string()), session_(c.session) {
    for (const auto& h : session_.history) {
      if (h.accepted && h.kind == "iteration") k_offset_ = std::max(k_offset_, h.k);
    }
    if (!path_.empty()) journal_ = sessions::Journal(path_);
  }
  bool active() const { return !path_.empty(); }
  /// Journals `record`; a failure is kept (error()) and the run is then stopped by the caller.
  void Add(IterationRecord record) {
    if (!active() || !error_.empty()) return;
    record.k += k_offset_;
    try {
      sessions::AppendToHistory(session_, journal_, std::move(record));
    } catch (const std::exception& e) {
      error_ = e.what();
    }
  }
  const std::string& error() const { return error_; }
  std::size_t added() const { return session_.history.size() - initial_; }
  /// Saves the session with the final design and the history (atomic, FILE.bak kept, the journal
  /// folded in); its optimizer settings stay as they were (the command-line flags are for this
  /// run). Returns a one-line report, or empty with error() set.
  std::string Save(const Design& final_design) {
    journal_.Close();
    session_.design = final_design;
    try {
      const sessions::SaveResult r = sessions::SaveSession(session_, path_);
      std::string line = fmt::format("saved session {} ({} new history records, {} in all)", path_,
                                     added(), session_.history.size());
      if (!r.journal_problem.empty()) line += fmt::format("; warning: {}", r.journal_problem);
      return line;
    } catch (const std::exception& e) {
      error_ = fmt::format("{} (every record is still in {})", e.what(), journal_.path());
      return {};
    }
  }

 private:
  std::string path_;
  sessions::Session session_;
  std::size_t initial_ = session_.history.size();
  int k_offset_ = 0;
  sessions::Journal journal_;
  std::string error_;
};

Json TrialToJson(const MarginTrial& t) {
  return {{"margin", t.margin},
          {"margin_percent", 100 * t.margin},
          {"met", t.met},
          {"status", std::string(ToString(t.summary.status))},
          {"iterations", t.summary.iterations},
          {"function_evaluations", t.summary.function_evaluations},
          {"control_effort_deg2_s", t.control_effort},
          {"wall_time_s", t.summary.wall_time_s},
          {"message", t.summary.message},
          {"blocking", t.blocking},
          {"design", DesignToJson(t.design)}};
}

// optimize --max-margin: the largest design margin every hard constraint can still meet, by
// complete optimizations (core/optimize/margin_search.hpp); the design at it is re-evaluated and
// checked, and saved to the session with that margin.
int RunMaxMargin(const OptimizeOptions& o, const ProblemOptions& po) {
  if (po.design_margin_percent) {
    throw UsageError(
        "--margin cannot be given with --max-margin: the search sets the design margin itself.");
  }
  const Case c =
      o.no_save ? LoadCaseForCommand(o.session) : LoadCaseForWriting(o.session, "rotorhq optimize");
  const OptimizerSettings s = SettingsFor(c.session, o);
  const Problem p = MakeProblem(c, po);
  MarginSearchOptions mo;
  if (o.margin_tolerance_percent) {
    if (!(*o.margin_tolerance_percent > 0.0 && *o.margin_tolerance_percent <= 50.0))
      throw UsageError("--margin-tolerance must be in (0, 50] %.");
    mo.tolerance = *o.margin_tolerance_percent / 100.0;
  }
  sessions::ClearStopRequest();
  sessions::InstallStopSignalHandlers();
  sessions::InstallInterruptHandler();
  std::atomic<bool> cancel{false}, finished{false};
  std::thread watcher([&] {
    while (!finished.load()) {
      if (sessions::StopRequested()) {
        cancel.store(true);
        break;
      }
      usleep(20000);
    }
  });
  if (!o.json && !o.quiet) {
    fmt::print(
        "Design-margin search for {}: complete optimizations ({} subproblems, {} quickness "
        "gradients) at margins from 0 to {:g} %, bisected to {:g} %, each warm-started from the "
        "last optimum met\n",
        c.label, ToString(s.algorithm), ToString(s.roll_quickness_gradient), 100 * mo.max_margin,
        100 * mo.tolerance);
    std::fflush(stdout);
  }
  const MarginSearchResult r = FindMaxDesignMargin(
      p, c.design(), s, c.session.bounds, mo,
      [&](const MarginTrial& t, int i) {
        if (o.json || o.quiet) return;
        fmt::print(
            "  optimization {:>2}: margin {:5.1f} %  {}  {:>3} iterations  J {:8.4f} deg^2 s  "
            "{:6.1f} s  ({}: {})\n",
            i + 1, 100 * t.margin, t.met ? "met    " : "NOT MET", t.summary.iterations,
            t.control_effort, t.summary.wall_time_s, ToString(t.summary.status), t.summary.message);
        if (!t.blocking.empty())
          fmt::print("                   not met at its end: {}\n", t.blocking);
        std::fflush(stdout);
      },
      &cancel);
  finished = true;
  watcher.join();
  // The design found, evaluated again at its margin: rotorhq's own check of the result.
  Problem at = p;
  at.settings.constraints.design_margin = r.max_margin;
  const Evaluation ev = Evaluate(at, r.design, EvaluateOptions::OnTheCores());
  const bool checked = r.status == MarginSearchStatus::kOk && ev.ok() && ev.feasible;
  std::string saved;
  if (!o.no_save && !c.session_path.empty() && checked) {
    sessions::Session session = c.session;
    session.design = r.design;
    session.problem.constraints.design_margin = r.max_margin;
    IterationRecord rec = RecordOfEvaluation(
        ev, "evaluation", true, s,
        fmt::format(
            "design-margin search: largest margin met {:.1f} % ({} optimizations, {:.0f} s)",
            100 * r.max_margin, r.trials.size(), r.wall_time_s));
    int k = 0;
    for (const auto& h : session.history) k = std::max(k, h.k);
    rec.k = k;
    session.history.push_back(rec);
    sessions::SaveSession(session, c.session_path);
    saved = fmt::format("saved session {} with the design and a {:.1f} % design margin",
                        c.session_path, 100 * r.max_margin);
  }
  if (o.json) {
    Json j;
    j["case"] = c.label;
    j["status"] = std::string(ToString(r.status));
    j["max_margin"] = r.max_margin;
    j["design_margin"] = r.max_margin;  // the margin of the design reported
    j["max_margin_percent"] = 100 * r.max_margin;
    j["not_met_margin"] = r.not_met ? Json(*r.not_met) : Json(nullptr);
    j["message"] = r.message;
    j["wall_time_s"] = r.wall_time_s;
    j["trials"] = Json::array();
    for (const auto& t : r.trials) j["trials"].push_back(TrialToJson(t));
    j["design"] = DesignToJson(r.design);
    j["checked_feasible_at_margin"] = checked;
    if (ev.ok()) j["control_effort_deg2_s"] = ev.control_effort;
    if (!saved.empty()) j["session"] = c.session_path;
    fmt::print("{}\n", j.dump(2));
  } else if (!o.quiet) {
    fmt::print("\n{} ({:.1f} s in all)\n", r.message, r.wall_time_s);
    if (r.status == MarginSearchStatus::kOk || r.status == MarginSearchStatus::kCancelled) {
      fmt::print("  design at {:.1f} %:", 100 * r.max_margin);
      for (int i = 0; i < kNumDesignVariables; ++i)
        fmt::print(" {} {:.5g}", DesignTable()[static_cast<std::size_t>(i)].name, r.design[i]);
      fmt::print("\n  evaluated again at that margin: {}{}\n",
                 !ev.ok()      ? "FAILED: " + ev.message
                 : ev.feasible ? "every hard constraint met"
                               : "INFEASIBLE (" + UnknownConstraintsText(ev) + ")",
                 ev.ok() ? fmt::format(", control effort {:.4f} deg^2 s", ev.control_effort) : "");
    }
    if (!saved.empty()) fmt::print("  {}\n", saved);
  }
  if (sessions::StopRequested()) return 128 + sessions::StopSignal();
  if (r.status == MarginSearchStatus::kFailed) return kExitNumerical;
  if (r.status == MarginSearchStatus::kInfeasibleAtZero) return kExitNumerical;
  if (r.status == MarginSearchStatus::kCancelled) return 130;
  return checked ? kExitOk : kExitNumerical;
}

int RunOptimize(const OptimizeOptions& o, const ProblemOptions& po) {
  if (o.max_margin) return RunMaxMargin(o, po);
  if (o.margin_tolerance_percent)
    throw UsageError("--margin-tolerance is an option of --max-margin, which is not given.");
  // Held for the whole run: a workbench (or another optimize) must not write the session meanwhile.
  const Case c =
      o.no_save ? LoadCaseForCommand(o.session) : LoadCaseForWriting(o.session, "rotorhq optimize");
  const OptimizerSettings s = SettingsFor(c.session, o);
  Problem p = MakeProblem(c, po);
  sessions::ClearStopRequest();
  // SIGHUP, SIGTERM and Ctrl-C stop the run after the current evaluation, with every completed
  // iteration in the journal and the session saved (sessions/stop_signal.hpp).
  sessions::InstallStopSignalHandlers();
  sessions::InstallInterruptHandler();
  const bool tty = !o.quiet && isatty(STDERR_FILENO);
  Optimizer opt(std::move(p), c.design(), s, c.session.bounds);
  SessionRecorder recorder(c, !o.no_save);
  recorder.Add(opt.history().front());
  opt.SetRecordCallback([&](const IterationRecord& r) {
    recorder.Add(r);
    if (!recorder.error().empty()) opt.RequestCancel();
  });
  if (!o.json && !o.quiet) {
    const bool fit = UsesTransferFunctionFits(s);
    fmt::print(
        "Optimizing {} with {} subproblems, {} quickness gradients{} and the {} effort gradient "
        "(move limit {}), at most {} iterations\n",
        c.label, ToString(s.algorithm), ToString(s.roll_quickness_gradient),
        fit ? fmt::format(" (fits weighted {})", ToString(s.fit_weighting)) : "",
        ToString(s.effort_gradient),
        s.use_move_limits ? fmt::format("{:.0f} %", 100 * s.move_limit_fraction) : "off",
        s.max_iterations);
    if (recorder.active()) {
      fmt::print("  every iteration is journalled to {} as it is made\n",
                 sessions::JournalPath(c.session_path));
    }
    fmt::print("  start: phase {}, objective {:.4f}{}\n", ToString(opt.summary().phase),
               opt.current().objective(),
               opt.current().feasible ? " (feasible)" : " (sum of hard violations, infeasible)");
    fmt::print(
        "  (phases: feasibility = the hard constraints' violations, soft = the soft ones', "
        "objective = the control effort{})\n",
        opt.current().objective_terms != 0.0 ? " + weighted objective-class g" : "");
    std::fflush(stdout);
  }
  // The signal handlers only set a flag (async-signal-safe); this watcher turns it into a
  // cancellation of the step in progress, so the run ends cleanly after the current evaluation.
  std::atomic<bool> finished{false};
  std::thread watcher([&] {
    while (!finished.load()) {
      if (sessions::StopRequested()) {
        opt.RequestCancel();
        break;
      }
      usleep(20000);
    }
  });
  while (!opt.done()) {
    const auto rec = opt.Step();
    if (!rec) break;
    if (!o.json && !o.quiet) {
      if (tty) fmt::print(stderr, "\r\033[K");
      const double max_g = rec->max_violation;
      fmt::print("  iteration {:>3}: {:<11} {:10.4f}  hard max(g,0) {:.4f}  {}  {:5.1f} s{}\n",
                 rec->k, rec->phase, rec->objective, max_g,
                 rec->feasible ? "feasible  " : "INFEASIBLE", rec->wall_time_s,
                 rec->note.empty() ? "" : "  (" + rec->note + ")");
      for (const auto& f : rec->fallbacks) {
        fmt::print("                  {} gradient: full instead of {} ({})\n", f.constraint,
                   f.method, f.reason);
      }
      std::fflush(stdout);
    } else if (tty) {
      fmt::print(stderr, "\r\033[Kiteration {}: objective {:.4f} ({}), {:.1f} s", rec->k,
                 rec->objective, rec->feasible ? "feasible" : "infeasible", rec->wall_time_s);
    }
  }
  finished = true;
  watcher.join();
  if (tty && (o.json || o.quiet)) fmt::print(stderr, "\r\033[K");
  std::string saved;
  const bool saved_attempted = recorder.active() && recorder.error().empty();
  if (saved_attempted) saved = recorder.Save(opt.current().design);
  if (o.json) {
    Json j = OptimizationToJson(opt);
    j["case"] = c.label;
    if (!saved.empty())
      j["session"] = {{"path", c.session_path}, {"records_added", recorder.added()}};
    fmt::print("{}\n", j.dump(2));
  } else if (!o.quiet) {
    fmt::print("\n{}\n  {}\n", opt.summary().OneLine(), opt.summary().message);
    fmt::print("  final design:");
    for (int i = 0; i < kNumDesignVariables; ++i)
      fmt::print(" {} {:.5g}", DesignTable()[static_cast<std::size_t>(i)].name,
                 opt.current().design[i]);
    fmt::print("\n");
    if (!saved.empty()) fmt::print("  {}\n", saved);
  }
  if (!recorder.error().empty()) {
    fmt::print(stderr, "rotorhq: {}\n",
               saved_attempted && saved.empty()
                   ? "the session could not be saved: " + recorder.error()
                   : "the run was stopped because an iteration could not be journalled: " +
                         recorder.error());
    return kExitUsage;
  }
  if (sessions::StopRequested()) return 128 + sessions::StopSignal();
  const auto st = opt.summary().status;
  if (st == OptimizerStatus::kEvaluationFailed || st == OptimizerStatus::kGradientFailed)
    return kExitNumerical;
  if (st == OptimizerStatus::kCancelled) return 130;
  return kExitOk;
}

}  // namespace

void RegisterOptimizeCommand(CLI::App& app, Runner& selected) {
  auto o = std::make_shared<OptimizeOptions>();
  auto po = std::make_shared<ProblemOptions>();
  auto* cmd = app.add_subcommand(
      "optimize",
      "Optimize the design in phases: the hard constraints' violations while infeasible, then the "
      "soft constraints', then the control effort (with any objective-class constraints)");
  cmd->add_option("--gradients", o->gradients,
                  "quickness gradient method: full, full-central, tf3, tf21, tf31, ss4, ss10, ss14, exact "
                  "(default: the session's; tf3)");
  cmd->add_option("--fit-weighting", o->fit_weighting,
                  "Eq. (7) weighting of the tf3/tf21/tf31 fits: per-point or frequency-integral "
                  "(default: the session's; per-point)");
  cmd->add_option("--effort-gradient", o->effort_gradient,
                  "source of the control effort's gradient: nonlinear (perturbed nonlinear "
                  "manoeuvres) or linearized (perturbed linearizations; cheaper, approximate) "
                  "(default: the session's; nonlinear)");
  cmd->add_option("--algorithm", o->algorithm,
                  "NLopt algorithm for the approximate subproblems: slsqp, ccsa, cobyla (default: "
                  "the session's; slsqp)");
  cmd->add_option("--max-iter", o->max_iterations,
                  "maximum number of accepted iterations (default: the session's; 40)");
  cmd->add_option(
      "--move-limit", o->move_limit,
      "move limit per iteration, fraction of each variable (default: the session's; 0.4)");
  cmd->add_flag("--no-move-limits", o->no_move_limits,
                "no move limits (only the side constraints)");
  cmd->add_option("--freeze", o->freeze,
                  "comma-separated design variables to hold, e.g. k_beta,k_zeta (replaces the "
                  "session's frozen set; '' frees all)");
  AddSessionOption(cmd, o->session);
  cmd->add_flag("--no-save", o->no_save,
                "with --session: do not journal the iterations or save the session");
  cmd->add_flag("--json", o->json, "print the iteration record as JSON");
  cmd->add_flag("--max-margin", o->max_margin,
                "design-margin optimization: the largest design margin at which every hard "
                "constraint can still be met (complete optimizations, bisected), and the design "
                "at it");
  cmd->add_option(
      "--margin-tolerance", o->margin_tolerance_percent,
      "with --max-margin: stop bisecting when the bracket is below this, % (default 1)");
  cmd->add_flag("--quiet", o->quiet, "no progress output");
  AddProblemOptions(cmd, *po);
  cmd->callback([&selected, o, po] { selected = [o, po] { return RunOptimize(*o, *po); }; });
}

}  // namespace rotorhq::cli
