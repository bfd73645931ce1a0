#pragma once
/// \file
/// A steppable optimizer over the design in CONDUIT's phases (the paper's two when no constraint is
/// soft or an objective): minimise the sum of the hard constraints' violations while the design is
/// infeasible (feasibility), then the soft constraints' with the hard ones held (soft), then the
/// control effort plus the objective-class constraints' g with the hard and met soft ones held
/// (objective). A soft constraint that cannot be met does not stop the run: the objective phase
/// follows, holding it no worse, and the record and summary say so.
///
/// Method: sequential approximate optimization with move limits, in the spirit of the paper's FSQP
/// runs and of its Taylor-series discussion (Eq. (12)). At the current accepted design X_k
/// (evaluated with the full nonlinear model; gradients by the chosen methods):
///   minimise  f_k + grad f_k . d + 1/2 d' H_k d          (H_k: damped BFGS of the objective)
///   subject to g_j,k + grad g_j,k . d <= -delta_j       (every constraint linearized, Eq. (12))
///              |d_i| <= mu |X_i|, side constraints      (move limits; mu = 0.4, the paper's)
/// in scaled variables (X_i / |X_i,0|); in the feasibility phase the objective is the sum of slack
/// variables t_j >= g_j,k + grad g_j,k . d, t_j >= 0. NLopt solves this approximate subproblem with
/// the chosen algorithm (SLSQP, CCSA or COBYLA). The candidate X_k + d is then evaluated with the
/// full model and ACCEPTED only if it improves: in the effort phase it must be feasible and lower
/// the effort, in the feasibility phase it must lower the sum of violations. Otherwise it is
/// recorded as rejected, the move limit is halved and the subproblem solved again. Every accepted
/// iterate is therefore evaluated and checked by rotorhq itself, not by NLopt (NLopt 2.7.1's SLSQP
/// can report success at infeasible points), and once feasible the iterates stay feasible.
///
/// An ITERATION is one accepted design: k = 0 is the start, k = 1, 2, ... each accepted candidate.
/// Each iteration is recorded as an IterationRecord (design, objective, every constraint, gradient
/// method, evaluation counts, wall time); rejected candidates are recorded with accepted = false.

#include <array>
#include <atomic>
#include <chrono>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/design/gradient.hpp"
#include "core/design/problem.hpp"
#include "core/model/progress.hpp"
#include "core/optimize/settings.hpp"

namespace rotorhq {

enum class OptimizerStatus {
  kRunning,           ///< more iterations possible
  kConverged,         ///< objective change and step below tolerance
  kMaxIterations,     ///< iteration limit reached
  kStalled,           ///< no improving candidate even with a small move limit
  kCancelled,         ///< stopped by the user
  kEvaluationFailed,  ///< the starting design could not be evaluated (trim / simulation failure)
  kGradientFailed,    ///< a gradient could not be computed at the current design
};
std::string_view ToString(OptimizerStatus status);

/// Whether a candidate replaces the current design: feasible and lower effort once feasible, fewer
/// violations (or feasible) before. A candidate that could not be evaluated, or has a constraint
/// that cannot be evaluated (an unknown rotor-mode constraint, counted as violated), is rejected;
/// `note` says why (it goes into the rejected record).
struct CandidateVerdict {
  bool accept = false;
  std::string note;
};
CandidateVerdict JudgeCandidate(const Evaluation& current, const Evaluation& candidate);

/// The verdict in `phase`: feasibility, a lower hard violation (or feasible); soft, feasible and a
/// lower soft violation (or every soft constraint met); objective, feasible, every soft constraint
/// the current design meets still met and every other no worse, and a lower Evaluation::goal().
CandidateVerdict JudgeCandidate(const Evaluation& current, const Evaluation& candidate,
                                ObjectivePhase phase);

/// The soft constraints `ev` does not meet with their g, ", "-separated ("" if none).
std::string SoftUnmetText(const Evaluation& ev);

/// Summary of a run so far (Ceres style).
struct OptimizerSummary {
  OptimizerStatus status = OptimizerStatus::kRunning;
  std::string message;
  int iterations = 0;            ///< accepted iterations after the start
  int rejected = 0;              ///< rejected candidates
  int function_evaluations = 0;  ///< full evaluations
  int gradient_evaluations = 0;
  double initial_objective = 0;  ///< of the starting design (J, or violations if infeasible)
  double initial_control_effort = 0;
  double final_objective = 0;
  double final_control_effort = 0;
  bool initial_feasible = false;
  bool final_feasible = false;                          ///< checked by rotorhq's own evaluation
  ObjectivePhase phase = ObjectivePhase::kFeasibility;  ///< the phase the run is (or ended) in
  ObjectivePhase initial_phase = ObjectivePhase::kFeasibility;  ///< the starting design's
  /// CPU time of the evaluations' second threads (their manoeuvres over two threads), not in the
  /// stepping thread's CPU time.
  double evaluation_worker_cpu_s = 0;
  /// The soft constraints the soft phase could not meet (SoftUnmetText when it gave up), "" if
  /// none: the objective was minimized with them held no worse.
  std::string soft_unmet;
  double wall_time_s = 0;
  /// Time spent in the gradients (ComputeProblemGradient), summed over the run: wall clock, CPU
  /// time of the stepping thread and of the threads the gradients started (the exact method's
  /// sensitivity runs), and the part of that CPU time spent in the two quickness gradients.
  double gradient_wall_s = 0;
  double gradient_cpu_s = 0;
  double quickness_gradient_cpu_s = 0;
  /// Of gradient_cpu_s, the part on threads other than the stepping thread.
  double gradient_worker_cpu_s = 0;
  /// e.g. "converged after 12 iterations: effort 18.86 -> 7.12 deg^2 s, feasible".
  std::string OneLine() const;
};

/// The gradient options the optimizer uses for `settings` within `bounds`: finite-difference step
/// and floor, fit weighting, bounds (frozen variables, progress and cancellation are the
/// caller's).
GradientOptions MakeGradientOptions(const OptimizerSettings& settings, const DesignBounds& bounds);

/// The history record of an evaluation, the one conversion of an Evaluation into a record (the
/// optimizer's iterations and the workbench's evaluations): the design; objective and effort (0
/// when the evaluation failed: a record is always finite); feasibility and phase; every
/// constraint's value and the largest violation; the gradient label of `settings`; `note`, followed
/// by the failure message, or by the constraints that cannot be evaluated. k, the evaluation counts
/// and the wall time are the caller's.
IterationRecord RecordOfEvaluation(const Evaluation& ev, const std::string& kind, bool accepted,
                                   const OptimizerSettings& settings, const std::string& note);

/// The optimizer: holds the solver state between iterations, so a run can be stepped, paused and
/// resumed without loss. Not thread-safe except RequestCancel(); OptimizationWorker
/// (core/optimize/worker.hpp) runs one on its own thread.
class Optimizer {
 public:
  /// Evaluates the start (record k = 0). Throws std::invalid_argument for invalid settings or a
  /// start outside the bounds.
  Optimizer(Problem problem, const Design& start, const OptimizerSettings& settings,
            const DesignBounds& bounds = DesignBounds::Default());

  /// Performs one iteration (possibly several rejected candidates first). Returns the accepted
  /// record, or nullopt when the run has ended (see summary()).
  std::optional<IterationRecord> Step();
  /// Steps until the run ends; `on_record` sees every record (accepted and rejected) as it is made.
  void Run(const std::function<void(const IterationRecord&)>& on_record = {});

  bool done() const { return summary_.status != OptimizerStatus::kRunning; }
  const OptimizerSummary& summary() const { return summary_; }
  /// Every record so far: k = 0, accepted iterations and rejected candidates, in order.
  const std::vector<IterationRecord>& history() const { return history_; }
  /// The current accepted design's evaluation.
  const Evaluation& current() const { return *current_; }
  const Problem& problem() const { return problem_; }
  const OptimizerSettings& settings() const { return settings_; }
  /// Called with every new record (from the thread that steps).
  void SetRecordCallback(std::function<void(const IterationRecord&)> cb) {
    on_record_ = std::move(cb);
  }
  /// Adjusts the gradient options after MakeGradientOptions (e.g. the accuracy guard's thresholds
  /// or the condensation's slow-mode limit), for studies and tests; call before Step().
  void SetGradientOptionsAdjuster(std::function<void(GradientOptions&)> adjust) {
    adjust_gradient_options_ = std::move(adjust);
  }
  /// Thread-safe: makes the current or next Step() stop as soon as possible (status kCancelled).
  void RequestCancel() { cancel_.store(true); }

 private:
  bool KeepGoing() const { return !cancel_.load(); }
  // RequestCancel() as the progress callback of the evaluations and gradients.
  Progress CancelCheck() const {
    return [this](double, double) { return KeepGoing(); };
  }
  bool ComputeGradient();
  // The phase of the current design: feasibility until feasible, then soft until the soft
  // constraints hold (or the soft phase gave up), then objective.
  ObjectivePhase NextPhase() const;
  // Ends the soft phase without its constraints met: the objective phase follows, holding them no
  // worse. Returns the note that says so (also kept for the next record).
  std::string GiveUpSoft(const std::string& why);
  // A fresh Hessian approximation at the start of each phase.
  void PrepareHessian();
  IterationRecord MakeRecord(const Evaluation& ev, const std::string& kind, bool accepted,
                             const std::string& note) const;
  /// Appends `r` to the history and passes it to the record callback.
  void Emit(IterationRecord r);
  void Finish(OptimizerStatus status, std::string message);
  // Solves the approximate subproblem; returns the candidate design or nullopt with `why`.
  std::optional<Design> SolveSubproblem(double move_limit, std::string* why) const;
  std::optional<Design> SolveSubproblem(double move_limit, bool relaxed, std::string* why) const;

  Problem problem_;
  OptimizerSettings settings_;
  DesignBounds bounds_;
  std::unique_ptr<Evaluation> current_;
  std::optional<ProblemGradient> gradient_;
  std::vector<int> free_;  // indices of free variables
  std::array<double, kNumDesignVariables> scale_{};
  Eigen::MatrixXd hessian_;  // BFGS approximation in scaled free variables
  std::optional<ObjectivePhase> hessian_phase_;
  ObjectivePhase phase_ = ObjectivePhase::kFeasibility;
  bool soft_given_up_ = false;
  std::string pending_note_;  // for the next accepted record (the end of the soft phase)
  double move_limit_ = 0.4;
  std::vector<IterationRecord> history_;
  OptimizerSummary summary_;
  std::chrono::steady_clock::time_point start_time_;
  std::atomic<bool> cancel_{false};
  std::function<void(const IterationRecord&)> on_record_;
  std::function<void(GradientOptions&)> adjust_gradient_options_;
  int accepted_ = 0;
};

}  // namespace rotorhq
