#include "core/design/gradient_method.hpp"

#include <array>
#include <cstddef>

namespace rotorhq {

namespace {

struct MethodNames {
  GradientMethod method;
  std::string_view name;         ///< ToString
  std::string_view description;  ///< Describe
};

// Every method once, in the enum's order (checked below).
constexpr std::array<MethodNames, kNumGradientMethods> kMethods = {{
    {GradientMethod::kFull, "full", "full nonlinear model, one-sided finite differences"},
    {GradientMethod::kFullCentral, "full-central",
     "full nonlinear model, central differences (reference)"},
    {GradientMethod::kTf3, "tf3", "transfer-function fit, three poles"},
    {GradientMethod::kTf21, "tf21", "transfer-function fit, two poles and one zero"},
    {GradientMethod::kTf31, "tf31", "transfer-function fit, three poles and one zero, Eq. (5)"},
    {GradientMethod::kSs4, "ss4", "condensed 4-state model (p q phi theta), Eq. (9)"},
    {GradientMethod::kSs10, "ss10", "condensed 10-state model (+ six FCS states), Eq. (9)"},
    {GradientMethod::kSs14, "ss14", "condensed 14-state model of Eq. (11)"},
    {GradientMethod::kExact, "exact", "full nonlinear model, forward sensitivities (CVODES)"},
}};

constexpr bool InEnumOrder() {
  for (std::size_t i = 0; i < kMethods.size(); ++i) {
    if (static_cast<std::size_t>(kMethods[i].method) != i) return false;
  }
  return true;
}
static_assert(InEnumOrder(), "kMethods lists the gradient methods in the enum's order");

const MethodNames* Find(GradientMethod m) {
  const auto i = static_cast<std::size_t>(m);
  return i < kMethods.size() ? &kMethods[i] : nullptr;
}

}  // namespace

std::string_view ToString(GradientMethod m) {
  const MethodNames* n = Find(m);
  return n ? n->name : "?";
}

std::optional<GradientMethod> ParseGradientMethod(std::string_view name) {
  for (int i = 0; i < kNumGradientMethods; ++i) {
    const auto m = static_cast<GradientMethod>(i);
    if (ToString(m) == name) return m;
  }
  return std::nullopt;
}

std::string_view Describe(GradientMethod m) {
  const MethodNames* n = Find(m);
  return n ? n->description : "?";
}

std::string_view ToString(EffortGradient source) {
  switch (source) {
    case EffortGradient::kNonlinear:
      return "nonlinear";
    case EffortGradient::kLinearized:
      return "linearized";
  }
  return "?";
}

std::optional<EffortGradient> ParseEffortGradient(std::string_view name) {
  for (EffortGradient e : {EffortGradient::kNonlinear, EffortGradient::kLinearized}) {
    if (ToString(e) == name) return e;
  }
  return std::nullopt;
}

bool IsTransferFunctionFit(GradientMethod m) {
  return m == GradientMethod::kTf3 || m == GradientMethod::kTf21 || m == GradientMethod::kTf31;
}

bool IsFullModelMethod(GradientMethod m) {
  return m == GradientMethod::kFull || m == GradientMethod::kFullCentral ||
         m == GradientMethod::kExact;
}

}  // namespace rotorhq
