#pragma once
/// \file
/// The scalar types the model's right-hand side is written for: `double`, and forward-mode
/// automatic-differentiation numbers (Eigen's AutoDiffScalar with a fixed-size derivative vector)
/// that carry exact first derivatives through every operation. The model's sub-models are
/// templates on the scalar type S and are instantiated for exactly these types (explicit
/// instantiations in their .cpp files), so that the value computed with a Jet is bit-for-bit the
/// double one and its derivatives are exact (no truncation error, unlike finite differences).
///  - Jet<kDesignDirections>: derivatives along the design variables (forward sensitivities,
///    trim sensitivities' right-hand sides), and Jet<kHalfDirections> for half of them;
///  - Jet<kWideDirections>: up to 44 directions at once: the 34 states and 10 design variables
///    (CVODE's exact Jacobian, the trim Jacobian, the tests against finite differences);
///  - TangentJet: a jet along one direction whose parts are wide jets, i.e. second derivatives:
///    the wide jet's Jacobian and its derivative along the direction (how the linearization moves
///    with a design variable, trim included).

// clang-format off
#include <Eigen/Dense>  // before the AutoDiff module, which needs Eigen's core
#include <unsupported/Eigen/AutoDiff>
// clang-format on
#include <cmath>
#include <type_traits>

namespace rotorhq {

/// A forward-mode AD number with N derivative directions.
template <int N>
using Jet = Eigen::AutoDiffScalar<Eigen::Matrix<double, N, 1>>;

/// Directions of a design-sensitivity jet: one per design variable (kNumDesignVariables).
inline constexpr int kDesignDirections = 10;
/// Directions of a wide jet: enough for the 34 states and the 10 design variables together.
inline constexpr int kWideDirections = 44;
/// Directions of a half jet: half the design variables, for sensitivity runs split over two threads
/// (a jet's cost grows with its width, so each thread differentiates only its own directions).
inline constexpr int kHalfDirections = 5;
using DesignJet = Jet<kDesignDirections>;
using WideJet = Jet<kWideDirections>;
using HalfJet = Jet<kHalfDirections>;
/// value(): a wide jet (f and its Jacobian); derivatives()(0): their derivative along one
/// direction.
using TangentJet = Eigen::AutoDiffScalar<Eigen::Matrix<WideJet, 1, 1>>;

template <class S>
using Vector3T = Eigen::Matrix<S, 3, 1>;
template <class S>
using Matrix3T = Eigen::Matrix<S, 3, 3>;

/// The value of a scalar (itself for double).
inline double ValueOf(double x) { return x; }
template <class D>
double ValueOf(const Eigen::AutoDiffScalar<D>& x) {
  return ValueOf(x.value());  // jets of jets: the innermost value
}

/// Sets the innermost value of x to v, leaving every derivative as it is.
inline void SetValue(double& x, double v) { x = v; }
template <class D>
void SetValue(Eigen::AutoDiffScalar<D>& x, double v) {
  SetValue(x.value(), v);
}

/// Whether S is a jet of jets (second derivatives).
template <class S>
inline constexpr bool kIsNestedJet = false;
template <>
inline constexpr bool kIsNestedJet<TangentJet> = true;

/// A jet with value v and no derivatives (a constant), or v itself for double.
template <class S>
S Constant(double v) {
  return S(v);
}

/// sqrt(a^2 + b^2): std::hypot for double (as the double model always computed it), the plain
/// formula for jets (AutoDiffScalar has no hypot). At a = b = 0 (hover's in-plane hub speed) the
/// function has a kink; its jet there has zero derivatives, which is exact for the model's use
/// (the advance ratio enters Pitt-Peters only squared).
template <class S>
S Hypot(const S& a, const S& b) {
  if constexpr (std::is_same_v<S, double>) {
    return std::hypot(a, b);
  } else {
    using std::sqrt;
    if (ValueOf(a) == 0.0 && ValueOf(b) == 0.0) return S(0.0 * a);
    return S(sqrt(a * a + b * b));
  }
}

/// max(a, floor) with the derivative of the branch taken.
template <class S>
S AtLeast(const S& a, double floor) {
  return ValueOf(a) >= floor ? a : S(floor);
}

}  // namespace rotorhq
