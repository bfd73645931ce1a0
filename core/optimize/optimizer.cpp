#include "core/optimize/optimizer.hpp"

#include <fmt/format.h>
#include <nlopt.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace rotorhq {

std::string_view ToString(OptimizerStatus s) {
  switch (s) {
    case OptimizerStatus::kRunning:
      return "running";
    case OptimizerStatus::kConverged:
      return "converged";
    case OptimizerStatus::kMaxIterations:
      return "iteration limit";
    case OptimizerStatus::kStalled:
      return "stalled";
    case OptimizerStatus::kCancelled:
      return "cancelled";
    case OptimizerStatus::kEvaluationFailed:
      return "evaluation failed";
    case OptimizerStatus::kGradientFailed:
      return "gradient failed";
  }
  return "?";
}

std::string OptimizerSummary::OneLine() const {
  const bool effort = initial_phase == ObjectivePhase::kObjective &&
                      phase == ObjectivePhase::kObjective && final_feasible &&
                      initial_objective == initial_control_effort &&
                      final_objective == final_control_effort;
  return fmt::format(
      "{} after {} iterations ({} rejected candidates, {} evaluations): {} {:.4g} -> {:.4g}{}, "
      "final design {}{}",
      ToString(status), iterations, rejected, function_evaluations,
      effort ? "control effort" : "objective", initial_objective, final_objective,
      effort ? " deg^2 s"
             : fmt::format(" (control effort {:.4g} -> {:.4g} deg^2 s)", initial_control_effort,
                           final_control_effort),
      final_feasible ? "feasible" : "INFEASIBLE",
      soft_unmet.empty() ? "" : ", soft constraints not met: " + soft_unmet);
}

namespace {

constexpr double kBackoff = 1e-3;  // linearized constraints must hold with this margin (g units)

// The approximate subproblem in scaled steps d (and slacks t for the violation rows):
//   minimise  sum t + reg/2 |d|^2   (linear_objective: the feasibility and soft phases)
//          or c.d + 1/2 d'H d       (the objective phase)
//   subject to g_j + G_j d - t_j <= bound_j  (t_j only for the rows with a slack, t >= 0)
struct Subproblem {
  int n = 0;  // free design variables (scaled steps d)
  int m = 0;  // constraint rows
  int slacks = 0;
  bool linear_objective = false;
  Eigen::VectorXd c;  // objective gradient (scaled)
  Eigen::MatrixXd H;
  Eigen::VectorXd g;  // constraint values
  Eigen::MatrixXd G;  // constraint gradients (m x n, scaled)
  std::vector<double> bound;
  std::vector<int> slack;  // the row's slack index (after the n steps), or -1
  double regularization = 1e-3;
};

double SubObjective(unsigned nx, const double* x, double* grad, void* data) {
  const auto* s = static_cast<const Subproblem*>(data);
  try {
    const Eigen::Map<const Eigen::VectorXd> d(x, s->n);
    if (!s->linear_objective) {
      const Eigen::VectorXd hd = s->H * d;
      if (grad) Eigen::Map<Eigen::VectorXd>(grad, s->n) = s->c + hd;
      return s->c.dot(d) + 0.5 * d.dot(hd);
    }
    // sum of slacks + a small regularization of the step.
    double f = 0.5 * s->regularization * d.squaredNorm();
    for (int j = 0; j < s->slacks; ++j) f += x[s->n + j];
    if (grad) {
      for (int i = 0; i < s->n; ++i) grad[i] = s->regularization * x[i];
      for (int j = 0; j < s->slacks; ++j) grad[s->n + j] = 1.0;
    }
    (void)nx;
    return f;
  } catch (...) {
    return HUGE_VAL;  // never let an exception cross into C
  }
}

void SubConstraints(unsigned m, double* result, unsigned nx, const double* x, double* grad,
                    void* data) {
  const auto* s = static_cast<const Subproblem*>(data);
  const Eigen::Map<const Eigen::VectorXd> d(x, s->n);
  for (unsigned j = 0; j < m; ++j) {
    const int t = s->slack[j];
    double v = s->g[j] + s->G.row(j).dot(d) - s->bound[j];
    if (t >= 0) v -= x[s->n + t];
    result[j] = v;
    if (grad) {
      double* row = grad + j * nx;
      for (unsigned i = 0; i < nx; ++i) row[i] = 0.0;
      for (int i = 0; i < s->n; ++i) row[i] = s->G(j, i);
      if (t >= 0) row[s->n + t] = -1.0;
    }
  }
}

nlopt_algorithm ToNlopt(Algorithm a) {
  switch (a) {
    case Algorithm::kSlsqp:
      return NLOPT_LD_SLSQP;
    case Algorithm::kCcsa:
      return NLOPT_LD_CCSAQ;
    case Algorithm::kCobyla:
      return NLOPT_LN_COBYLA;
  }
  return NLOPT_LD_SLSQP;
}

}  // namespace

CandidateVerdict JudgeCandidate(const Evaluation& current, const Evaluation& candidate) {
  return JudgeCandidate(current, candidate, ObjectivePhaseOf(current));
}

CandidateVerdict JudgeCandidate(const Evaluation& current, const Evaluation& candidate,
                                ObjectivePhase phase) {
  CandidateVerdict v;
  if (!candidate.ok()) {
    v.note = "candidate could not be evaluated";
    return v;
  }
  if (candidate.unknown_constraints > 0) {
    // An unknown constraint counts as violated: such a candidate is never accepted.
    v.note = "candidate has constraints that cannot be evaluated, counted as violated (" +
             UnknownConstraintsText(candidate) + ")";
    return v;
  }
  if (phase == ObjectivePhase::kFeasibility) {
    v.accept = candidate.feasible || candidate.violation < current.violation;
    if (!v.accept) v.note = "candidate does not reduce the constraint violation";
    return v;
  }
  if (!candidate.feasible) {
    v.note = "candidate is infeasible";
    return v;
  }
  if (phase == ObjectivePhase::kSoft) {
    v.accept = candidate.soft_met() || (candidate.unknown_soft <= current.unknown_soft &&
                                        candidate.soft_violation < current.soft_violation);
    if (!v.accept) v.note = "candidate does not reduce the soft constraints' violation";
    return v;
  }
  // The objective phase: a soft constraint met stays met, one that could not be met gets no worse
  // (it is held where the soft phase left it), and the objective must go down.
  for (std::size_t j = 0; j < current.constraints.size() && j < candidate.constraints.size(); ++j) {
    const ConstraintValue &a = current.constraints[j], &b = candidate.constraints[j];
    if (a.on && a.cls == ConstraintClass::kObjective && a.known && !b.known) {
      v.note = fmt::format("candidate's objective term {} cannot be evaluated", b.name);
      return v;
    }
    if (!a.on || a.cls != ConstraintClass::kSoft || !a.known) continue;
    if (!b.known || b.value > std::max(a.value, 0.0)) {
      v.note = fmt::format("candidate loses the soft constraint {} ({:+.4g} -> {})", b.name,
                           a.value, b.known ? fmt::format("{:+.4g}", b.value) : "unknown");
      return v;
    }
  }
  v.accept = candidate.goal() < current.goal();
  if (!v.accept) {
    v.note = candidate.objective_terms == 0.0 && current.objective_terms == 0.0
                 ? "candidate does not lower the effort"
                 : "candidate does not lower the objective";
  }
  return v;
}

std::string SoftUnmetText(const Evaluation& ev) {
  std::string text;
  for (const ConstraintValue& c : ev.constraints) {
    if (!c.on || c.cls != ConstraintClass::kSoft || (c.known && c.value <= 0.0)) continue;
    if (!text.empty()) text += ", ";
    text += c.known ? fmt::format("{} (g {:+.4g})", c.name, c.value) : c.name + " (unknown)";
  }
  return text;
}

Optimizer::Optimizer(Problem problem, const Design& start, const OptimizerSettings& settings,
                     const DesignBounds& bounds)
    : problem_(std::move(problem)), settings_(settings), bounds_(bounds) {
  settings_.Validate();
  bounds_.Validate();
  ValidateDesign(start, bounds_);
  start_time_ = std::chrono::steady_clock::now();
  move_limit_ = settings_.use_move_limits ? settings_.move_limit_fraction : 10.0;
  for (int i = 0; i < kNumDesignVariables; ++i) {
    const auto k = static_cast<std::size_t>(i);
    if (!settings_.frozen[k]) free_.push_back(i);
    scale_[k] = std::max(std::abs(start[i]), 0.1 * (bounds_.upper[k] - bounds_.lower[k]));
  }
  EvaluateOptions eo;
  eo.progress = CancelCheck();
  eo.threads = kEvaluationThreads;
  current_ = std::make_unique<Evaluation>(Evaluate(problem_, start, eo));
  phase_ = ObjectivePhaseOf(*current_);
  summary_.phase = summary_.initial_phase = phase_;
  summary_.function_evaluations = 1;
  summary_.evaluation_worker_cpu_s = current_->worker_cpu_seconds;
  summary_.initial_feasible = current_->feasible;
  summary_.initial_objective = current_->objective();
  summary_.initial_control_effort = current_->control_effort;
  summary_.final_objective = summary_.initial_objective;
  summary_.final_control_effort = current_->control_effort;
  summary_.final_feasible = current_->feasible;
  IterationRecord r = MakeRecord(*current_, "iteration", true, "start");
  history_.push_back(r);
  if (!current_->ok()) {
    Finish(OptimizerStatus::kEvaluationFailed,
           "the starting design cannot be evaluated: " + current_->message);
    return;
  }
  if (current_->unknown_constraints > 0) {
    // Neither phase can start from a design whose constraints cannot all be evaluated: no gradient
    // exists for an unknown constraint, and "feasible" could not be vouched for.
    Finish(OptimizerStatus::kEvaluationFailed,
           "the starting design has constraints that cannot be evaluated: " +
               UnknownConstraintsText(*current_));
    return;
  }
  if (free_.empty()) {
    Finish(OptimizerStatus::kConverged, "every design variable is frozen");
    return;
  }
  if (settings_.max_iterations == 0) Finish(OptimizerStatus::kMaxIterations, "max_iterations is 0");
}

IterationRecord RecordOfEvaluation(const Evaluation& ev, const std::string& kind, bool accepted,
                                   const OptimizerSettings& settings, const std::string& note) {
  IterationRecord r;
  r.kind = kind;
  r.accepted = accepted;
  r.design = ev.design;
  // A record is always finite (it goes to the journal and the session file): a design that could
  // not be evaluated has objective and effort 0, no constraint values, feasible false, and the
  // reason in `note`.
  r.objective = ev.ok() ? ev.objective() : 0.0;
  r.control_effort = ev.ok() ? ev.control_effort : 0.0;
  r.feasible = ev.ok() && ev.feasible;
  r.phase = ToString(ObjectivePhaseOf(ev));
  double mv = 0;
  for (const auto& c : ev.ok() ? ev.constraints : std::vector<ConstraintValue>{}) {
    if (!c.on) continue;  // switched off: no value
    r.constraints.push_back({c.name, c.value});
    if (c.enforced && c.known) mv = std::max(mv, c.value);  // the hard constraints' violation
  }
  r.max_violation = mv;
  r.gradient_method = GradientMethodLabel(settings);
  r.note = ev.ok() ? note : (note.empty() ? ev.message : note + ": " + ev.message);
  if (ev.ok() && ev.unknown_constraints > 0 &&
      note.find("cannot be evaluated") == std::string::npos) {
    r.note += (r.note.empty() ? "" : "; ") + std::string("constraints that cannot be evaluated: ") +
              UnknownConstraintsText(ev);
  }
  return r;
}

IterationRecord Optimizer::MakeRecord(const Evaluation& ev, const std::string& kind, bool accepted,
                                      const std::string& note) const {
  IterationRecord r = RecordOfEvaluation(ev, kind, accepted, settings_, note);
  if (ev.ok()) {
    // A record is of the optimizer's phase (which has gone on to the objective when the soft
    // constraints cannot be met), and so is its objective (a rejected candidate's too).
    r.phase = ToString(phase_);
    r.objective = ev.objective(phase_);
  }
  r.k = accepted_;
  r.function_evaluations = summary_.function_evaluations;
  r.gradient_evaluations = summary_.gradient_evaluations;
  r.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_time_).count();
  return r;
}

void Optimizer::Emit(IterationRecord r) {
  history_.push_back(std::move(r));
  if (on_record_) on_record_(history_.back());
}

void Optimizer::Finish(OptimizerStatus status, std::string message) {
  summary_.status = status;
  summary_.message = std::move(message);
  summary_.iterations = accepted_;
  summary_.final_objective = current_->ok() ? current_->objective(phase_) : std::nan("");
  summary_.phase = phase_;
  if (!summary_.soft_unmet.empty()) {
    summary_.message += "; soft constraints not met (the objective phase held them no worse): " +
                        summary_.soft_unmet;
  }
  summary_.final_control_effort = current_->control_effort;
  summary_.final_feasible = current_->ok() && current_->feasible;
  summary_.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_time_).count();
}

GradientOptions MakeGradientOptions(const OptimizerSettings& settings, const DesignBounds& bounds) {
  GradientOptions go;
  go.relative_step = settings.relative_step;
  go.step_floor_fraction = settings.step_floor_fraction;
  go.fit.weighting = settings.fit_weighting;
  go.bounds = bounds;
  return go;
}

bool Optimizer::ComputeGradient() {
  GradientOptions go = MakeGradientOptions(settings_, bounds_);
  for (int i = 0; i < kNumDesignVariables; ++i)
    go.skip[static_cast<std::size_t>(i)] = settings_.frozen[static_cast<std::size_t>(i)];
  go.progress = CancelCheck();
  if (adjust_gradient_options_) adjust_gradient_options_(go);
  PerturbationSet set(problem_, *current_, go);
  gradient_ = ComputeProblemGradient(set, settings_.roll_quickness_gradient,
                                     settings_.pitch_quickness_gradient, settings_.effort_gradient);
  ++summary_.gradient_evaluations;
  summary_.gradient_wall_s += gradient_->seconds;
  summary_.gradient_cpu_s += gradient_->cpu_seconds;
  summary_.quickness_gradient_cpu_s += gradient_->quickness_cpu_seconds;
  summary_.gradient_worker_cpu_s += gradient_->worker_cpu_seconds;
  return gradient_->ok;
}

std::optional<Design> Optimizer::SolveSubproblem(double mu, std::string* why) const {
  std::string first;
  if (auto d = SolveSubproblem(mu, false, &first)) return d;
  if (phase_ != ObjectivePhase::kFeasibility) {
    if (auto d = SolveSubproblem(mu, true, why)) return d;
  }
  if (why->empty()) *why = first;
  return std::nullopt;
}

std::optional<Design> Optimizer::SolveSubproblem(double mu, bool relaxed, std::string* why) const {
  const Evaluation& ev = *current_;
  const ProblemGradient& pg = *gradient_;
  Subproblem s;
  s.n = static_cast<int>(free_.size());
  s.linear_objective = phase_ != ObjectivePhase::kObjective;
  // The rows by phase: feasibility, the hard constraints with slacks; soft, the hard ones held and
  // the soft ones with slacks; objective, the hard and the met soft ones held, the unmet soft ones
  // no worse. Checked-only and switched-off constraints are neither constrained nor summed; an
  // objective-class one is in the objective.
  std::vector<std::size_t> rows;
  for (std::size_t j = 0; j < ev.constraints.size(); ++j) {
    const ConstraintValue& c = ev.constraints[j];
    if (!c.on || !c.known) continue;
    const bool hard = c.cls == ConstraintClass::kHard;
    const bool soft = c.cls == ConstraintClass::kSoft;
    if (!hard && !(soft && phase_ != ObjectivePhase::kFeasibility)) continue;
    const bool with_slack =
        phase_ == ObjectivePhase::kFeasibility || (phase_ == ObjectivePhase::kSoft && soft);
    rows.push_back(j);
    // Keep a small margin from the boundary (it absorbs linearization and gradient errors; aiming
    // at g = 0 lands a linearization error short of it). In relaxed mode a nearly active
    // constraint is only asked not to get worse, so that d = 0 stays feasible; a soft constraint
    // the soft phase could not meet is held where it is.
    double bound = -kBackoff;
    if (!with_slack && (relaxed || (soft && c.value > 0.0))) bound = std::max(-kBackoff, c.value);
    s.bound.push_back(bound);
    s.slack.push_back(with_slack ? s.slacks++ : -1);
  }
  s.m = static_cast<int>(rows.size());
  const std::array<double, kNumDesignVariables> objective =
      PhaseObjectiveGradient(pg, ev, phase_, problem_.settings.constraints.objective_weight);
  s.c.resize(s.n);
  s.G.resize(s.m, s.n);
  s.g.resize(s.m);
  for (int a = 0; a < s.n; ++a) {
    const auto i = static_cast<std::size_t>(free_[static_cast<std::size_t>(a)]);
    s.c[a] = objective[i] * scale_[i];
    for (int j = 0; j < s.m; ++j)
      s.G(j, a) = pg.constraints[rows[static_cast<std::size_t>(j)]][i] * scale_[i];
  }
  for (int j = 0; j < s.m; ++j) s.g[j] = ev.constraints[rows[static_cast<std::size_t>(j)]].value;
  s.H = hessian_;
  const int nx = s.n + s.slacks;
  std::vector<double> lo(static_cast<std::size_t>(nx)), hi(static_cast<std::size_t>(nx)),
      x(static_cast<std::size_t>(nx), 0.0);
  for (int a = 0; a < s.n; ++a) {
    const int i = free_[static_cast<std::size_t>(a)];
    const auto k = static_cast<std::size_t>(i);
    const double reach = mu * std::max(std::abs(ev.design[i]), 0.1 * scale_[k]) / scale_[k];
    lo[static_cast<std::size_t>(a)] =
        std::max(-reach, (bounds_.lower[k] - ev.design[i]) / scale_[k]);
    hi[static_cast<std::size_t>(a)] =
        std::min(reach, (bounds_.upper[k] - ev.design[i]) / scale_[k]);
  }
  for (int j = 0; j < s.m; ++j) {
    const int t = s.slack[static_cast<std::size_t>(j)];
    if (t < 0) continue;
    const auto k = static_cast<std::size_t>(s.n + t);
    lo[k] = 0.0;
    hi[k] = 1e6;
    // A feasible start for the slacks.
    x[k] = std::max(0.0, s.g[j] - s.bound[static_cast<std::size_t>(j)]) + 1e-9;
  }
  nlopt_opt opt = nlopt_create(ToNlopt(settings_.algorithm), static_cast<unsigned>(nx));
  if (!opt) {
    *why = "NLopt could not create the subproblem solver";
    return std::nullopt;
  }
  nlopt_set_lower_bounds(opt, lo.data());
  nlopt_set_upper_bounds(opt, hi.data());
  nlopt_set_min_objective(opt, &SubObjective, &s);
  std::vector<double> tol(static_cast<std::size_t>(s.m), 1e-10);
  nlopt_add_inequality_mconstraint(opt, static_cast<unsigned>(s.m), &SubConstraints, &s,
                                   tol.data());
  nlopt_set_xtol_rel(opt, 1e-10);
  nlopt_set_ftol_rel(opt, 1e-12);
  nlopt_set_maxeval(opt, settings_.algorithm == Algorithm::kCobyla ? 4000 : 800);
  if (settings_.algorithm == Algorithm::kCobyla) {
    std::vector<double> step(static_cast<std::size_t>(nx));
    for (int a = 0; a < nx; ++a)
      step[static_cast<std::size_t>(a)] = std::max(
          1e-4, 0.25 * (hi[static_cast<std::size_t>(a)] - lo[static_cast<std::size_t>(a)]));
    nlopt_set_initial_step(opt, step.data());
  }
  double fmin = 0.0;
  const nlopt_result res = nlopt_optimize(opt, x.data(), &fmin);
  nlopt_destroy(opt);
  if (res < 0 && res != NLOPT_ROUNDOFF_LIMITED) {
    *why = fmt::format("the approximate subproblem was not solved (NLopt {} returned {})",
                       ToString(settings_.algorithm), nlopt_result_to_string(res));
    return std::nullopt;
  }
  // rotorhq checks the subproblem solution itself: it must satisfy the linearized constraints
  // (NLopt's SLSQP can claim success at an infeasible point).
  std::vector<double> cv(static_cast<std::size_t>(s.m));
  SubConstraints(static_cast<unsigned>(s.m), cv.data(), static_cast<unsigned>(nx), x.data(),
                 nullptr, &s);
  double worst = -HUGE_VAL;  // of the rows without a slack
  for (int j = 0; j < s.m; ++j) {
    if (s.slack[static_cast<std::size_t>(j)] < 0)
      worst = std::max(worst, cv[static_cast<std::size_t>(j)]);
  }
  if (worst > 1e-6) {
    *why = fmt::format(
        "the approximate subproblem has no feasible step within the move limit (worst linearized "
        "constraint {:+.2e})",
        worst);
    return std::nullopt;
  }
  Design next = ev.design;
  for (int a = 0; a < s.n; ++a) {
    const int i = free_[static_cast<std::size_t>(a)];
    const auto k = static_cast<std::size_t>(i);
    next[i] = std::clamp(ev.design[i] + x[static_cast<std::size_t>(a)] * scale_[k],
                         bounds_.lower[k], bounds_.upper[k]);
  }
  return next;
}

ObjectivePhase Optimizer::NextPhase() const {
  if (!current_->feasible) return ObjectivePhase::kFeasibility;
  if (!soft_given_up_ && !current_->soft_met()) return ObjectivePhase::kSoft;
  return ObjectivePhase::kObjective;
}

std::string Optimizer::GiveUpSoft(const std::string& why) {
  soft_given_up_ = true;
  summary_.soft_unmet = SoftUnmetText(*current_);
  phase_ = ObjectivePhase::kObjective;
  move_limit_ = settings_.use_move_limits ? settings_.move_limit_fraction : 10.0;
  pending_note_ = fmt::format(
      "the soft constraints cannot be met ({}): {}; going on with the objective, holding them no "
      "worse",
      why, summary_.soft_unmet);
  return pending_note_;
}

void Optimizer::PrepareHessian() {
  const int n = static_cast<int>(free_.size());
  if (hessian_phase_ == phase_ && hessian_.rows() == n) return;
  // Start each phase with H = lambda I sized so that the unconstrained step reaches the move
  // limit.
  const auto objective = PhaseObjectiveGradient(*gradient_, *current_, phase_,
                                                problem_.settings.constraints.objective_weight);
  double gnorm = 0;
  for (int a = 0; a < n; ++a) {
    const auto i = static_cast<std::size_t>(free_[static_cast<std::size_t>(a)]);
    gnorm += std::pow(objective[i] * scale_[i], 2);
  }
  const double lambda =
      std::max(std::sqrt(gnorm) / std::max(settings_.move_limit_fraction, 0.05), 1e-8);
  hessian_ = lambda * Eigen::MatrixXd::Identity(n, n);
  hessian_phase_ = phase_;
}

std::optional<IterationRecord> Optimizer::Step() {
  if (done()) return std::nullopt;
  if (accepted_ >= settings_.max_iterations) {
    Finish(OptimizerStatus::kMaxIterations,
           fmt::format("reached the limit of {} iterations", settings_.max_iterations));
    return std::nullopt;
  }
  if (!gradient_) {
    if (!ComputeGradient()) {
      if (!KeepGoing()) {
        Finish(OptimizerStatus::kCancelled, "stopped by the user");
      } else {
        Finish(OptimizerStatus::kGradientFailed,
               "gradient at the current design failed: " + gradient_->message);
      }
      return std::nullopt;
    }
  }
  const int n = static_cast<int>(free_.size());
  const double mu_max = settings_.use_move_limits ? settings_.move_limit_fraction : 10.0;
  const double weight = problem_.settings.constraints.objective_weight;
  // The end of a phase without a better design: the soft phase hands over to the objective (true);
  // otherwise the run ends (false): converged in the objective phase, stalled in the feasibility
  // phase.
  auto end_phase = [&](const std::string& why) {
    if (phase_ == ObjectivePhase::kSoft) {
      GiveUpSoft(why);
      return true;
    }
    Finish(phase_ == ObjectivePhase::kFeasibility ? OptimizerStatus::kStalled
                                                  : OptimizerStatus::kConverged,
           why);
    return false;
  };
  while (true) {
    if (!KeepGoing()) {
      Finish(OptimizerStatus::kCancelled, "stopped by the user");
      return std::nullopt;
    }
    PrepareHessian();
    std::string why;
    const std::optional<Design> candidate = SolveSubproblem(move_limit_, &why);
    if (!candidate) {
      move_limit_ *= 0.5;
      if (move_limit_ < 1e-3 * mu_max) {
        if (end_phase(why)) continue;
        return std::nullopt;
      }
      continue;
    }
    // A step too small to matter: the approximate problem's optimum is here (feasibility phase:
    // no way to reduce the violations).
    double step = 0;
    for (int i : free_)
      step = std::max(step, std::abs((*candidate)[i] - current_->design[i]) /
                                scale_[static_cast<std::size_t>(i)]);
    if (step < settings_.tolerance) {
      if (end_phase(
              fmt::format("the approximate subproblem's step is below {:g}", settings_.tolerance)))
        continue;
      return std::nullopt;
    }
    EvaluateOptions eo;
    eo.progress = CancelCheck();
    // The candidate's rotor groups follow the current design's modes (continuation), the ones its
    // linearized constraints were built on.
    eo.reference_modes = &current_->closed_loop_modes;
    eo.threads = kEvaluationThreads;
    auto next = std::make_unique<Evaluation>(Evaluate(problem_, *candidate, eo));
    ++summary_.function_evaluations;
    summary_.evaluation_worker_cpu_s += next->worker_cpu_seconds;
    if (next->status == EvaluationStatus::kCancelled) {
      Finish(OptimizerStatus::kCancelled, "stopped by the user");
      return std::nullopt;
    }
    const Evaluation& cur = *current_;
    const auto [accept, note] = JudgeCandidate(cur, *next, phase_);
    if (!accept) {
      ++summary_.rejected;
      const bool last = 0.5 * move_limit_ < 1e-3 * mu_max;
      std::string rej_note =
          fmt::format("{}; move limit {:.3g} -> {:.3g}", note, move_limit_, 0.5 * move_limit_);
      IterationRecord rej = MakeRecord(*next, "rejected", false, "");
      move_limit_ *= 0.5;
      if (last && phase_ == ObjectivePhase::kSoft) {
        // Said in this record: the soft phase ends here.
        rej_note += "; " + GiveUpSoft(fmt::format("no candidate reduces their violation within a "
                                                  "move limit of {:.2g}",
                                                  move_limit_ * 2));
        pending_note_.clear();
      }
      rej.note = rej_note + (rej.note.empty() ? "" : "; " + rej.note);
      rej.fallbacks = gradient_->fallbacks;  // the gradient this candidate was built on
      Emit(std::move(rej));
      if (move_limit_ < 1e-3 * mu_max) {
        if (phase_ == ObjectivePhase::kObjective) {
          // Feasible, and no feasible improvement even for tiny moves: a constrained optimum within
          // the accuracy of the gradients in use.
          Finish(OptimizerStatus::kConverged,
                 fmt::format("no feasible improvement within a {:.2g} % move: a constrained "
                             "optimum within the accuracy "
                             "of the {} gradients (last candidate: {})",
                             200 * move_limit_, ToString(settings_.roll_quickness_gradient), note));
        } else {
          Finish(OptimizerStatus::kStalled,
                 fmt::format("no candidate reduces the violations within a move limit of {:.2g}",
                             move_limit_ * 2));
        }
        if (done()) return std::nullopt;
      }
      continue;
    }
    // Accepted.
    const ObjectivePhase old_phase = phase_;
    const double old_objective = cur.objective(phase_);
    const Design old_design = cur.design;
    const std::array<double, kNumDesignVariables> old_grad =
        PhaseObjectiveGradient(*gradient_, cur, phase_, weight);
    // The record of this iteration says which constraints the step's gradient took from `full`.
    const std::vector<GradientFallback> step_fallbacks = gradient_->fallbacks;
    current_ = std::move(next);
    ++accepted_;
    phase_ = NextPhase();
    const bool phase_change = old_phase != phase_;
    const bool have_gradient = ComputeGradient();
    if (have_gradient && !phase_change) {
      // Damped BFGS (Powell) on the phase's objective in scaled free variables.
      const auto new_grad = PhaseObjectiveGradient(*gradient_, *current_, phase_, weight);
      Eigen::VectorXd s(n), y(n);
      for (int a = 0; a < n; ++a) {
        const auto i = static_cast<std::size_t>(free_[static_cast<std::size_t>(a)]);
        s[a] =
            (current_->design[static_cast<int>(i)] - old_design[static_cast<int>(i)]) / scale_[i];
        y[a] = (new_grad[i] - old_grad[i]) * scale_[i];
      }
      const Eigen::VectorXd hs = hessian_ * s;
      const double shs = s.dot(hs), sy = s.dot(y);
      if (shs > 1e-300) {
        Eigen::VectorXd r = y;
        if (sy < 0.2 * shs) {
          const double theta = 0.8 * shs / (shs - sy);
          r = theta * y + (1.0 - theta) * hs;
        }
        const double sr = s.dot(r);
        if (sr > 1e-300) hessian_ += -(hs * hs.transpose()) / shs + (r * r.transpose()) / sr;
      }
    }
    move_limit_ = std::min(mu_max, move_limit_ * 1.5);
    std::string rec_note = pending_note_;
    pending_note_.clear();
    if (phase_change) {
      const bool any_soft = std::any_of(
          current_->constraints.begin(), current_->constraints.end(),
          [](const ConstraintValue& c) { return c.on && c.cls == ConstraintClass::kSoft; });
      const std::string what =
          phase_ == ObjectivePhase::kSoft ? "feasible: switching to the soft constraints"
          : old_phase == ObjectivePhase::kSoft
              ? "the soft constraints hold: switching to the objective"
          : any_soft ? "feasible, and the soft constraints hold already: switching to the objective"
                     : "feasible: switching to the control-effort objective";
      rec_note = rec_note.empty() ? what : rec_note + "; " + what;
    }
    IterationRecord rec = MakeRecord(*current_, "iteration", true, rec_note);
    rec.fallbacks = step_fallbacks;
    Emit(rec);
    summary_.iterations = accepted_;
    summary_.final_objective = current_->objective(phase_);
    summary_.final_control_effort = current_->control_effort;
    summary_.final_feasible = current_->feasible;
    summary_.phase = phase_;
    summary_.wall_time_s = rec.wall_time_s;
    const bool small_change =
        !phase_change && std::abs(old_objective - summary_.final_objective) <
                             settings_.tolerance * std::max(1.0, std::abs(old_objective));
    if (!have_gradient) {
      Finish(KeepGoing() ? OptimizerStatus::kGradientFailed : OptimizerStatus::kCancelled,
             KeepGoing() ? "gradient at the new design failed: " + gradient_->message
                         : "stopped by the user");
    } else if (small_change && phase_ == ObjectivePhase::kObjective) {
      Finish(OptimizerStatus::kConverged,
             fmt::format("the {} changed by less than {:g} of its value",
                         current_->objective_terms == 0.0 ? "control effort" : "objective",
                         settings_.tolerance));
    } else if (accepted_ >= settings_.max_iterations) {
      Finish(OptimizerStatus::kMaxIterations,
             fmt::format("reached the limit of {} iterations", settings_.max_iterations));
    } else if (small_change && phase_ == ObjectivePhase::kSoft) {
      GiveUpSoft(fmt::format("their violation changed by less than {:g}", settings_.tolerance));
    }
    return history_.back();
  }
}

void Optimizer::Run(const std::function<void(const IterationRecord&)>& on_record) {
  auto saved = on_record_;
  if (on_record) on_record_ = on_record;
  while (!done()) Step();
  on_record_ = saved;
}

}  // namespace rotorhq
