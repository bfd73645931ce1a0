// The gradients of the whole problem: every constraint by its gradient path and the objective
// (ComputeProblemGradient), with the finite differences of the perturbed designs behind the
// constraints that have no other gradient.
#include <fmt/format.h>

#include <algorithm>
#include <chrono>

#include "core/design/design_model.hpp"
#include "core/design/gradient.hpp"

namespace rotorhq {

// ---------------------------------------------------------------------------------------------------
// All gradients

namespace {

// Why a constraint that is unknown at the baseline or at a perturbed design has no gradient.
std::string UnknownGradientMessage(const ConstraintValue& base, const ConstraintValue& perturbed,
                                   int variable) {
  return fmt::format("{} is unknown {}: {}", base.name,
                     base.known
                         ? fmt::format("at the design perturbed in {}",
                                       DesignTable()[static_cast<std::size_t>(variable)].name)
                         : "at the baseline",
                     base.known ? perturbed.detail : base.detail);
}

// The rows of every constraint whose path is not kQuickness (those of kFullEvaluation only with
// `with_full_evaluations`) from the perturbed designs, and the control effort's (`with_effort`)
// from the perturbed nonlinear runs (`nonlinear_objective`) or linearizations; with
// `only_optimized`, the hard, soft and objective-class constraints only (what the optimization
// differentiates). Returns false with
// pg.message on failure.
// Constraints with `done` set already have their rows.
bool AddFiniteDifferenceGradients(PerturbationSet& set, ProblemGradient& pg, bool with_effort,
                                  bool nonlinear_objective, bool with_full_evaluations,
                                  bool only_optimized, const std::vector<bool>& done = {}) {
  const Evaluation& base = set.baseline();
  const Problem& problem = set.problem();
  const GradientOptions& o = set.options();
  auto wanted = [&](std::size_t j) {
    const ConstraintDefinition& d = problem.constraints[j];
    return !(j < done.size() && done[j]) && !(only_optimized && !IsOptimized(problem, d)) &&
           d.gradient != ConstraintGradientPath::kQuickness &&
           (with_full_evaluations || d.gradient != ConstraintGradientPath::kFullEvaluation);
  };
  bool any = with_effort;
  for (std::size_t j = 0; j < problem.constraints.size(); ++j) {
    any = any || wanted(j);
    if (wanted(j) && pg.methods.size() == problem.constraints.size())
      pg.methods[j] = problem.constraints[j].gradient == ConstraintGradientPath::kFullEvaluation
                          ? "evaluation differences"
                          : "linearization differences";
  }
  if (!any) return true;  // nothing to difference: no perturbed design at all
  const double omega = BuildModelParameters(problem.aircraft, base.design).omega_rad_s;
  const int to_difference = DifferencedVariables(o);
  int differenced = 0;
  for (int i = 0; i < kNumDesignVariables; ++i) {
    const auto ii = static_cast<std::size_t>(i);
    if (o.skip[ii]) continue;
    if (!ReportProgress(o.progress, differenced++, to_difference)) {
      pg.message = "cancelled";
      return false;
    }
    PerturbedDesign& p = set.Get(i, ForwardSign(set, i), true);
    if (!p.linearization) {
      pg.message =
          fmt::format("perturbed trim failed for {}: {}", DesignTable()[ii].name, p.trim.message);
      return false;
    }
    const LinearModel& cl = p.linearization->closed_loop;
    // What the linearization-based constraints read, computed once per perturbed design.
    std::optional<Evaluation> linear;
    for (std::size_t j = 0; j < problem.constraints.size(); ++j) {
      const ConstraintDefinition& d = problem.constraints[j];
      const ConstraintValue& b = base.constraints[j];
      // A checked-only or switched-off constraint has no gradient in the optimization (its row
      // stays zero), nor does one that has its row already.
      if (!wanted(j)) continue;
      switch (d.gradient) {
        case ConstraintGradientPath::kQuickness:
          break;
        case ConstraintGradientPath::kBandwidthChart: {
          // Chart coordinates differenced, composed with the baseline geometry (Eq. (4)'s form).
          const ChartEvaluation& ce = base.*(d.chart_evaluation);
          if (!ce.defined) break;
          const hq::BandwidthResult bw = ComputeBandwidth(cl, BandwidthLegOf(d.axis));
          if (!bw.omega_bw_rad_s) break;
          const double dx = (*bw.omega_bw_rad_s - ce.point.x) / p.step;
          const double dy = (bw.tau_p_s.value_or(0.0) - ce.point.y) / p.step;
          pg.constraints[j][ii] = ce.distance.dg_dx * dx + ce.distance.dg_dy * dy;
          break;
        }
        case ConstraintGradientPath::kLinearization: {
          if (!linear) {
            linear.emplace();
            linear->design = p.design;
            linear->trim = p.trim;
            linear->linearization = *p.linearization;
            // Continuation from the baseline: a perturbed design's groups follow the baseline's
            // modes, so a group whose content two modes share almost equally cannot jump between
            // them within a step.
            ModeOptions mo;
            mo.reference = &base.closed_loop_modes;
            linear->closed_loop_modes = ComputeModes(cl, omega, mo);
            const auto holds = AttitudeHolds(cl);
            linear->roll_hold = holds[0];
            linear->pitch_hold = holds[1];
          }
          const ConstraintValue v = EvaluateConstraint(d, problem, *linear);
          if (!b.known || !v.known) {
            pg.message = UnknownGradientMessage(b, v, i);
            return false;
          }
          pg.constraints[j][ii] = (v.value - b.value) / p.step;
          break;
        }
        case ConstraintGradientPath::kFullEvaluation: {
          if (!with_full_evaluations) break;
          const Evaluation& e = set.FullEvaluation(p);
          if (!e.ok()) {
            pg.message = fmt::format("perturbed evaluation failed for {}: {}",
                                     DesignTable()[ii].name, e.message);
            return false;
          }
          const ConstraintValue& v = e.constraints[j];
          if (!b.known || !v.known) {
            pg.message = UnknownGradientMessage(b, v, i);
            return false;
          }
          pg.constraints[j][ii] = (v.value - b.value) / p.step;
          break;
        }
      }
    }
    if (!with_effort) continue;
    if (nonlinear_objective) {
      const auto& rr = set.NonlinearRun(p, kLateral);
      const auto& rp = set.NonlinearRun(p, kLongitudinal);
      if (!rr.ok || !rp.ok) {
        pg.message = fmt::format("perturbed manoeuvre failed for {}: {}", DesignTable()[ii].name,
                                 rr.ok ? rp.message : rr.message);
        return false;
      }
      pg.control_effort[ii] = (rr.effort + rp.effort - base.control_effort) / p.step;
    } else {
      pg.control_effort[ii] = (set.LinearEffort(cl) - set.BaselineLinearEffort()) / p.step;
    }
  }
  return true;
}

}  // namespace

std::array<double, kNumDesignVariables> ConstraintGradientByFiniteDifferences(
    PerturbationSet& set, std::string_view id, std::string* message) {
  const ConstraintRegistry& registry = set.problem().constraints;
  const std::size_t j = registry.IndexOf(id);
  if (registry[j].gradient == ConstraintGradientPath::kQuickness) {
    throw std::invalid_argument("quickness constraints have their own gradient methods.");
  }
  ProblemGradient pg;
  pg.constraints.assign(registry.size(), {});
  const bool full = registry[j].gradient == ConstraintGradientPath::kFullEvaluation;
  if (!AddFiniteDifferenceGradients(set, pg, false, false, full, false) && message)
    *message = pg.message;
  return pg.constraints[j];
}

std::array<double, kNumDesignVariables> PhaseObjectiveGradient(const ProblemGradient& pg,
                                                               const Evaluation& ev,
                                                               ObjectivePhase phase,
                                                               double objective_weight) {
  std::array<double, kNumDesignVariables> out{};
  if (phase == ObjectivePhase::kObjective) out = pg.control_effort;
  for (std::size_t j = 0; j < pg.constraints.size() && j < ev.constraints.size(); ++j) {
    const ConstraintValue& c = ev.constraints[j];
    if (!c.on || !c.known) continue;
    double w = 0.0;
    if (phase == ObjectivePhase::kFeasibility) {
      w = c.cls == ConstraintClass::kHard && c.value > 0.0 ? 1.0 : 0.0;
    } else if (phase == ObjectivePhase::kSoft) {
      w = c.cls == ConstraintClass::kSoft && c.value > 0.0 ? 1.0 : 0.0;
    } else {
      w = c.cls == ConstraintClass::kObjective ? objective_weight : 0.0;
    }
    if (w == 0.0) continue;
    for (std::size_t i = 0; i < out.size(); ++i) out[i] += w * pg.constraints[j][i];
  }
  return out;
}

std::string_view PlannedGradientLabel(const ConstraintDefinition& d, GradientMethod roll_method,
                                      GradientMethod pitch_method) {
  using Path = ConstraintGradientPath;
  if (d.gradient == Path::kQuickness)
    return ToString(d.axis == kLongitudinal ? pitch_method : roll_method);
  const bool both_exact =
      roll_method == GradientMethod::kExact && pitch_method == GradientMethod::kExact;
  const bool exact_path = d.gradient == Path::kLinearization || d.gradient == Path::kBandwidthChart ||
                          (d.kind == ConstraintKind::kQuickness && d.chart_evaluation);
  return both_exact && exact_path ? std::string_view("exact") : std::string_view("fd");
}

namespace {

// The perturbed designs ComputeProblemGradient will ask for, and what of each: the forward design
// of every differenced variable (linearized for the low-order quickness methods, the differenced
// linearization rows and the linearized effort; its manoeuvres for `full` and the nonlinear
// effort; its full evaluation for the criteria differenced that way), and both designs of
// `full-central`'s axes. The rows `exact_rows` need none; a fallback found later asks for its own.
// With `quickness_only`, only what the quickness gradients use (computed first, so that their CPU
// time is theirs alone, as when every perturbed design was computed on first use).
std::vector<PerturbationNeed> PerturbationNeeds(const PerturbationSet& set, GradientMethod roll,
                                                GradientMethod pitch, EffortGradient effort,
                                                const std::vector<std::size_t>& exact_rows,
                                                bool quickness_only) {
  const Problem& problem = set.problem();
  const ConstraintRegistry& registry = problem.constraints;
  bool linearization = false, full_evaluation = false;
  std::vector<int> forward_runs, central_runs;
  for (std::size_t j = 0; j < registry.size(); ++j) {
    const ConstraintDefinition& d = registry[j];
    if (!IsOptimized(problem, d)) continue;
    if (d.gradient == ConstraintGradientPath::kQuickness) {
      const GradientMethod m = d.axis == kLongitudinal ? pitch : roll;
      if (m == GradientMethod::kFull) forward_runs.push_back(d.axis);
      else if (m == GradientMethod::kFullCentral) central_runs.push_back(d.axis);
      else if (m != GradientMethod::kExact) linearization = true;
      continue;
    }
    if (quickness_only) continue;
    if (std::find(exact_rows.begin(), exact_rows.end(), j) != exact_rows.end()) continue;
    if (d.gradient == ConstraintGradientPath::kFullEvaluation) full_evaluation = true;
    else linearization = true;
  }
  const bool exact_effort = effort == EffortGradient::kNonlinear && roll == GradientMethod::kExact &&
                            pitch == GradientMethod::kExact;
  if (quickness_only) {
    // the effort's perturbed designs come with the other rows'
  } else if (!exact_effort && effort == EffortGradient::kNonlinear) {
    forward_runs.push_back(kLateral);
    forward_runs.push_back(kLongitudinal);
  } else if (!exact_effort) {
    linearization = true;
  }
  std::sort(forward_runs.begin(), forward_runs.end());
  forward_runs.erase(std::unique(forward_runs.begin(), forward_runs.end()), forward_runs.end());
  std::vector<PerturbationNeed> needs;
  for (int i = 0; i < kNumDesignVariables; ++i) {
    if (set.options().skip[static_cast<std::size_t>(i)]) continue;
    const int sign = ForwardSign(set, i);
    if (linearization || full_evaluation || !forward_runs.empty()) {
      needs.push_back({i, sign, linearization, forward_runs, full_evaluation});
    }
    if (!central_runs.empty()) {
      for (int s : {+1, -1}) {
        if (s == sign && !needs.empty() && needs.back().variable == i && needs.back().sign == s) {
          auto& runs = needs.back().nonlinear_inputs;
          runs.insert(runs.end(), central_runs.begin(), central_runs.end());
        } else {
          needs.push_back({i, s, false, central_runs, false});
        }
      }
    }
  }
  return needs;
}

}  // namespace

ProblemGradient ComputeProblemGradient(PerturbationSet& set, GradientMethod roll_method,
                                       GradientMethod pitch_method, EffortGradient effort) {
  const auto t0 = std::chrono::steady_clock::now();
  const double c0 = ThreadCpuSeconds();
  const double w0 = set.WorkerCpuSeconds();
  ProblemGradient pg;
  const Evaluation& base = set.baseline();
  const ConstraintRegistry& registry = set.problem().constraints;
  pg.constraints.assign(registry.size(), {});
  pg.methods.assign(registry.size(), {});
  // The exact method's sensitivity runs (and the exact effort gradient's), both axes at once.
  const bool both_exact =
      roll_method == GradientMethod::kExact && pitch_method == GradientMethod::kExact;
  // The optimized rows outside the quickness path that are exact (PlannedGradientLabel's rule):
  // the linearization's, and quickness charts flown as other manoeuvres (the yaw pulse).
  std::vector<std::size_t> exact_rows;
  for (std::size_t j = 0; j < registry.size(); ++j) {
    const ConstraintDefinition& d = registry[j];
    if (d.gradient != ConstraintGradientPath::kQuickness && IsOptimized(set.problem(), d) &&
        PlannedGradientLabel(d, roll_method, pitch_method) == "exact")
      exact_rows.push_back(j);
  }
  auto is_chart = [&](std::size_t j) { return registry[j].kind == ConstraintKind::kQuickness; };
  std::vector<int> exact_axes;
  for (int input : {kLateral, kLongitudinal}) {
    const GradientMethod method = input == kLongitudinal ? pitch_method : roll_method;
    if (method == GradientMethod::kExact) exact_axes.push_back(input);
  }
  for (std::size_t j : exact_rows)
    if (is_chart(j)) exact_axes.push_back(registry[j].axis);
  if (exact_axes.size() > 1) set.PrefetchSensitivityRuns(exact_axes);
  set.Prefetch(PerturbationNeeds(set, roll_method, pitch_method, effort, exact_rows, true));
  for (const ConstraintDefinition& d : registry) {
    if (d.gradient != ConstraintGradientPath::kQuickness || !IsOptimized(set.problem(), d))
      continue;
    const GradientMethod method = d.axis == kLongitudinal ? pitch_method : roll_method;
    QuicknessGradient q = QuicknessConstraintGradient(set, d.id, method);
    const bool exact_failed =
        !q.ok && method == GradientMethod::kExact && q.message != "cancelled";
    if (!q.ok && (q.low_order_failed || exact_failed)) {
      // The low-order (or exact) method cannot be vouched for here: this constraint takes the
      // full gradient (its perturbed trims are shared with the other gradients; the baseline run
      // is the evaluation's).
      pg.fallbacks.push_back({d.id, std::string(ToString(method)), q.message});
      q = QuicknessConstraintGradient(set, d.id, GradientMethod::kFull);
    }
    pg.methods[registry.IndexOf(d.id)] = std::string(ToString(q.method));
    pg.quickness.push_back(std::move(q));
  }
  pg.quickness_cpu_seconds = ThreadCpuSeconds() - c0 + (set.WorkerCpuSeconds() - w0);
  for (const QuicknessGradient& q : pg.quickness) {
    if (!q.ok) {
      pg.message = fmt::format("{} gradient: {}", q.constraint, q.message);
      return pg;
    }
    auto& row = pg.constraints[registry.IndexOf(q.constraint)];
    for (const auto& c : q.components) row[static_cast<std::size_t>(c.variable)] = c.value;
  }
  // The other rows' and the effort's perturbed designs, over two threads.
  set.Prefetch(PerturbationNeeds(set, roll_method, pitch_method, effort, exact_rows, false));
  // With the exact method on both axes the nonlinear effort's gradient comes from the same
  // sensitivity runs (no perturbed manoeuvre at all).
  const bool exact_effort = effort == EffortGradient::kNonlinear && both_exact;
  // And those exact rows: the linearization's from its exact derivatives, the charts from their
  // sensitivity runs; one that has none is differenced below and listed as a fallback.
  std::vector<bool> done(registry.size(), false);
  for (std::size_t j : exact_rows) {
    std::string why;
    if (is_chart(j)) {
      done[j] = ExactQuicknessChartRow(set, registry[j], pg.constraints[j], why);
    } else {
      const LinearizationGradients& lg = set.ExactLinearization();
      done[j] = lg.ok && lg.exact[j];
      if (done[j]) pg.constraints[j] = lg.rows[j];
      why = lg.ok ? lg.failure[j] : lg.message;
    }
    if (done[j]) {
      pg.methods[j] = "exact";
    } else {
      pg.fallbacks.push_back({registry[j].id, "exact", why});
    }
  }
  if (!AddFiniteDifferenceGradients(set, pg, !exact_effort, effort == EffortGradient::kNonlinear,
                                    true, true, done)) {
    return pg;
  }
  if (exact_effort) {
    for (int input : {kLateral, kLongitudinal}) {
      const ManeuverSensitivity& run = set.SensitivityRun(input);
      if (!run.ok) {
        pg.message = "control effort gradient: " + run.message;
        return pg;
      }
      const Eigen::RowVectorXd dj =
          ControlEffortDerivative(run, base.trim, set.problem().settings.objective);
      for (std::size_t c = 0; c < run.variables.size(); ++c)
        pg.control_effort[static_cast<std::size_t>(run.variables[c])] +=
            dj[static_cast<Eigen::Index>(c)];
    }
  }
  pg.objective = PhaseObjectiveGradient(pg, base, ObjectivePhaseOf(base),
                                        set.problem().settings.constraints.objective_weight);
  pg.ok = true;
  pg.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  pg.worker_cpu_seconds = set.WorkerCpuSeconds() - w0;
  pg.cpu_seconds = ThreadCpuSeconds() - c0 + pg.worker_cpu_seconds;
  return pg;
}

}  // namespace rotorhq
