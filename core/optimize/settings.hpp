#pragma once
/// \file
/// Optimizer settings and the record of one iteration: plain value types shared by the optimizer
/// (core/optimize/optimizer.hpp), the session files and the workbench. The gradient methods they
/// name are the design layer's (core/design/gradient_method.hpp).

#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/analysis/transfer_function_fit.hpp"
#include "core/design/design.hpp"
#include "core/design/gradient_method.hpp"

namespace rotorhq {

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

/// True when the roll or the pitch quickness gradient of `settings` is a transfer-function fit, so
/// that its fit_weighting matters.
bool UsesTransferFunctionFits(const OptimizerSettings& settings);

/// The quickness gradient methods of `settings` as recorded in the history: "tf3", or "tf3/tf21"
/// when roll and pitch differ, with " frequency-integral" appended when a fit uses that weighting
/// (the default per-point weighting is not written, so earlier records read the same), and ",
/// effort linearized" when the objective's gradient comes from the linearizations.
std::string GradientMethodLabel(const OptimizerSettings& settings);

/// One constraint's value in a record: the constraint's stable id (its name, ConstraintNames()) and
/// g (g <= 0 is feasible).
struct ConstraintSample {
  std::string id;
  double value = 0;
  bool operator==(const ConstraintSample&) const = default;
};

/// One entry of the optimization history. An "iteration" is one accepted design: the optimizer
/// solved the approximate subproblem at the previous accepted design, evaluated the candidate with
/// the full model and accepted it (rejected candidates are recorded with accepted = false and do
/// not count). k = 0 is the starting design. Evaluations made by the user (edits in the workbench)
/// are recorded with kind "evaluation".
struct IterationRecord {
  int k = 0;
  std::string kind = "iteration";  ///< "iteration" | "rejected" | "evaluation"
  bool accepted = true;
  Design design;
  double objective = 0;  ///< the phase's: hard violations, soft violations, or J (+ objective g)
  double control_effort = 0;  ///< J, deg^2 s
  double max_violation = 0;   ///< max(g_j, 0) over the hard constraints
  bool feasible = false;
  /// The optimizer's phase: "feasibility" (the hard constraints' violations), "soft" (the soft
  /// ones'), "objective" (the control effort and any objective-class g); records written before
  /// the phases have "effort" for "objective".
  std::string phase;
  /// g of every evaluated constraint (switched-off ones have none), keyed by id, in evaluation
  /// order (empty when the design could not be evaluated).
  std::vector<ConstraintSample> constraints;
  std::string gradient_method;  ///< of the quickness constraints, e.g. "tf3"
  int function_evaluations =
      0;  ///< full evaluations (trim + linearization + both manoeuvres) so far
  int gradient_evaluations = 0;  ///< gradients computed so far
  double wall_time_s = 0;        ///< since the start of the run
  /// e.g. "move limit halved". A design that could not be evaluated is recorded with objective and
  /// effort 0, no constraint values, feasible false, and the reason here.
  std::string note;
  /// The quickness constraints for which the gradient that produced this design (at the previous
  /// accepted design) used the full gradient because the chosen low-order method failed. Empty for
  /// the start and for evaluations.
  std::vector<GradientFallback> fallbacks;

  /// The value of the constraint `id`, or nullptr when the record has none (a design that could not
  /// be evaluated, a record written before the constraint existed).
  const double* Find(std::string_view id) const {
    for (const ConstraintSample& c : constraints) {
      if (c.id == id) return &c.value;
    }
    return nullptr;
  }
};

}  // namespace rotorhq
