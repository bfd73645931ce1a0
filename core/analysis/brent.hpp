#pragma once
/// \file
/// Brent's method for a bracketed root of a scalar function (Brent 1973, as in Numerical Recipes'
/// zbrent): shared by the bandwidth crossings and the exact extrema of linear responses.

#include <functional>

namespace rotorhq {

/// A root of h in [a, b], given h(a) = fa and h(b) = fb of opposite sign (or zero); converges to
/// the floating-point resolution of the root (at most 200 iterations).
double BrentRoot(const std::function<double(double)>& h, double a, double b, double fa, double fb);

}  // namespace rotorhq
