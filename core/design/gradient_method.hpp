#pragma once
/// \file
/// The gradient methods of the design problem and the record of a low-order gradient that fell back
/// to the full one: value types of the design layer, named by the optimizer's settings
/// (core/optimize/settings.hpp), the session files and the workbench.

#include <optional>
#include <string>
#include <string_view>

namespace rotorhq {

/// How the gradient of a quickness constraint is computed (the paper's methods):
/// full / full-central: finite differences of the full nonlinear trim + simulation (one-sided /
/// central); tf3, tf21, tf31: low-order transfer-function fits of Eqs. (5)-(7); ss4, ss10, ss14:
/// state-space condensation of Eqs. (8)-(9) keeping the state sets of Eq. (11); exact: forward
/// sensitivities of the full nonlinear model (trim by the implicit function theorem, the manoeuvre
/// by CVODES, the quickness terms at their extrema; core/design/exact_gradient.hpp).
enum class GradientMethod { kFull, kFullCentral, kTf3, kTf21, kTf31, kSs4, kSs10, kSs14, kExact };
inline constexpr int kNumGradientMethods = 9;

/// "full", "full-central", "tf3", "tf21", "tf31", "ss4", "ss10", "ss14".
std::string_view ToString(GradientMethod method);
std::optional<GradientMethod> ParseGradientMethod(std::string_view name);
/// Human description, e.g. "three poles and one zero, Eq. (5)".
std::string_view Describe(GradientMethod method);
/// True for the transfer-function fits (tf3, tf21, tf31), whose Eq. (7) weighting applies.
bool IsTransferFunctionFit(GradientMethod method);
/// True for the methods that differentiate the full nonlinear model itself (full, full-central,
/// exact), false for the low-order ones.
bool IsFullModelMethod(GradientMethod method);

/// Where the gradient of the control effort J (the objective once feasible) comes from:
/// nonlinear: finite differences of J from the perturbed nonlinear manoeuvres, the same J the
///   optimizer accepts or rejects candidates by (with `full` these runs exist anyway; with a
///   low-order method they cost two nonlinear simulations per free variable);
/// linearized: finite differences of J simulated on the perturbed closed-loop linearizations (no
///   extra nonlinear simulation; an approximation of the function being minimised).
enum class EffortGradient { kNonlinear, kLinearized };
std::string_view ToString(EffortGradient source);
std::optional<EffortGradient> ParseEffortGradient(std::string_view name);

/// A quickness constraint whose low-order gradient failed (the accuracy guard, an unstable model, a
/// failed fit) at the design a step was taken from, so that the full gradient was used for it.
struct GradientFallback {
  std::string constraint;  ///< e.g. "roll quickness"
  std::string method;      ///< the method that failed, e.g. "ss4"
  std::string reason;      ///< one sentence
  bool operator==(const GradientFallback&) const = default;
};

}  // namespace rotorhq
