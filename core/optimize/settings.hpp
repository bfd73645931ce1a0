#pragma once
/// \file
/// Optimizer settings and the record of one iteration: plain value types shared by the optimizer
/// (core/optimize/optimizer.hpp), the session files and the workbench.

#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/analysis/transfer_function_fit.hpp"
#include "core/design/design.hpp"

namespace rotorhq {

/// How the gradient of a quickness constraint is computed (issue 4; the paper's methods):
/// full / full-central: finite differences of the full nonlinear trim + simulation (one-sided /
/// central); tf3, tf21, tf31: low-order transfer-function fits of Eqs. (5)-(7); ss4, ss10, ss14:
/// state-space condensation of Eqs. (8)-(9) keeping the state sets of Eq. (11).
enum class GradientMethod { kFull, kFullCentral, kTf3, kTf21, kTf31, kSs4, kSs10, kSs14 };
inline constexpr int kNumGradientMethods = 8;

/// "full", "full-central", "tf3", "tf21", "tf31", "ss4", "ss10", "ss14".
std::string_view ToString(GradientMethod method);
std::optional<GradientMethod> ParseGradientMethod(std::string_view name);
/// Human description, e.g. "three poles and one zero, Eq. (5)".
std::string_view Describe(GradientMethod method);
/// True for the transfer-function fits (tf3, tf21, tf31), whose Eq. (7) weighting applies.
bool IsTransferFunctionFit(GradientMethod method);

/// Where the gradient of the control effort J (the objective once feasible) comes from:
/// nonlinear: finite differences of J from the perturbed nonlinear manoeuvres, the same J the optimizer
///   accepts or rejects candidates by (with `full` these runs exist anyway; with a low-order method they
///   cost two nonlinear simulations per free variable);
/// linearized: finite differences of J simulated on the perturbed closed-loop linearizations (no extra
///   nonlinear simulation; an approximation of the function being minimised).
enum class EffortGradient { kNonlinear, kLinearized };
std::string_view ToString(EffortGradient source);
std::optional<EffortGradient> ParseEffortGradient(std::string_view name);

/// NLopt algorithm used for the approximate subproblem of each iteration (see optimizer.hpp).
enum class Algorithm { kSlsqp, kCcsa, kCobyla };
std::string_view ToString(Algorithm algorithm);
std::optional<Algorithm> ParseAlgorithm(std::string_view name);

/// Options with documented defaults (Ceres style). Validate() throws std::invalid_argument.
struct OptimizerSettings {
  Algorithm algorithm = Algorithm::kSlsqp;
  /// Gradient method of the roll and pitch quickness constraints; all other gradients are finite
  /// differences of their own functions (linearizations only).
  GradientMethod roll_quickness_gradient = GradientMethod::kTf3;
  GradientMethod pitch_quickness_gradient = GradientMethod::kTf3;
  /// Eq. (7) weighting of the tf3 / tf21 / tf31 fits (core/analysis/transfer_function_fit.hpp).
  FitWeighting fit_weighting = FitWeighting::kPerPoint;
  /// Source of the objective's gradient (the same for every quickness method, so that runs with
  /// different quickness methods differ only in the quickness gradient).
  EffortGradient effort_gradient = EffortGradient::kNonlinear;
  int max_iterations = 40;
  /// Move limit per iteration as a fraction of each variable's current value (the paper's 40 %);
  /// disabled when `use_move_limits` is false (the side constraints still hold).
  bool use_move_limits = true;
  double move_limit_fraction = 0.4;
  /// Finite-difference step, relative to |X_i| (the paper's 0.1 %), with an absolute floor of
  /// `step_floor_fraction` of the variable's range for values near zero.
  double relative_step = 1e-3;
  double step_floor_fraction = 1e-4;
  /// Converged when the objective changes by less than this fraction over an accepted iteration and
  /// the step is below it in scaled variables.
  double tolerance = 1e-4;
  /// Variables held at their current values.
  std::array<bool, kNumDesignVariables> frozen{};
  void Validate() const;
};

/// True when the roll or the pitch quickness gradient of `settings` is a transfer-function fit, so that
/// its fit_weighting matters.
bool UsesTransferFunctionFits(const OptimizerSettings& settings);

/// The quickness gradient methods of `settings` as recorded in the history: "tf3", or "tf3/tf21" when
/// roll and pitch differ, with " frequency-integral" appended when a fit uses that weighting (the
/// default per-point weighting is not written, so earlier records read the same), and ", effort
/// linearized" when the objective's gradient comes from the linearizations.
std::string GradientMethodLabel(const OptimizerSettings& settings);

/// A quickness constraint whose low-order gradient failed (the accuracy guard, an unstable model, a
/// failed fit) at the design a step was taken from, so that the full gradient was used for it.
struct GradientFallback {
  std::string constraint;  ///< e.g. "roll quickness"
  std::string method;      ///< the method that failed, e.g. "ss4"
  std::string reason;      ///< one sentence
  bool operator==(const GradientFallback&) const = default;
};

/// One entry of the optimization history. An "iteration" is one accepted design: the optimizer solved
/// the approximate subproblem at the previous accepted design, evaluated the candidate with the full
/// model and accepted it (rejected candidates are recorded with accepted = false and do not count).
/// k = 0 is the starting design. Evaluations made by the user (edits in the workbench) are recorded with
/// kind "evaluation".
struct IterationRecord {
  int k = 0;
  std::string kind = "iteration";          ///< "iteration" | "rejected" | "evaluation"
  bool accepted = true;
  Design design;
  double objective = 0;                    ///< J when feasible, sum of violations otherwise
  double control_effort = 0;               ///< J, deg^2 s
  double max_violation = 0;                ///< max(g_j, 0)
  bool feasible = false;
  std::string phase;                       ///< "feasibility" (minimise violations) or "effort"
  std::vector<double> constraints;         ///< g_j in ConstraintNames() order
  std::string gradient_method;             ///< of the quickness constraints, e.g. "tf3"
  int function_evaluations = 0;            ///< full evaluations (trim + linearization + both manoeuvres) so far
  int gradient_evaluations = 0;            ///< gradients computed so far
  double wall_time_s = 0;                  ///< since the start of the run
  /// e.g. "move limit halved". A design that could not be evaluated is recorded with objective and
  /// effort 0, no constraint values, feasible false, and the reason here.
  std::string note;
  /// The quickness constraints for which the gradient that produced this design (at the previous
  /// accepted design) used the full gradient because the chosen low-order method failed. Empty for
  /// the start and for evaluations.
  std::vector<GradientFallback> fallbacks;
};

}  // namespace rotorhq
