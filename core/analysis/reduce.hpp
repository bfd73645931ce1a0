#pragma once
/// \file
/// State-space condensation (static residualization) of the reference paper, Eqs. (8)-(9).

#include <complex>
#include <vector>

#include "core/analysis/linear_model.hpp"

namespace rotorhq {

/// Condenses a linear model onto the states `keep_indices` (0-based, kept in the given order),
/// setting the derivative of every other state to zero (paper Eq. (8)-(9)):
///   x_C = -A_CC^-1 (A_CR x_R + B_C u),
///   A_1 = A_RR - A_RC A_CC^-1 A_CR,   B_1 = B_R - A_RC A_CC^-1 B_C,
///   C_1 = C_R  - C_C  A_CC^-1 A_CR,   D_1 = D   - C_C  A_CC^-1 B_C,
/// so that y = C_R x_R + C_C x_C + D u is expressed in x_R and u alone. The DC gain of every
/// channel is preserved exactly (Schur complement); dynamics are preserved only where the condensed
/// states are fast. State names of the kept states, and all input/output names, are carried over.
///
/// Throws std::invalid_argument (one sentence) when the model is invalid (ValidateLinearModel),
/// when keep_indices is empty, repeats a state or names one out of range, or when A_CC is singular
/// (the condensed states have no unique steady state, so Eq. (9) is undefined). Keeping every state
/// returns the model with its states permuted.
LinearModel Condense(const LinearModel& model, const std::vector<int>& keep_indices);

/// A condensation that residualizes only the fast part of the removed states and holds the slow
/// part at trim (CondenseTwoTimeScale).
struct TwoTimeScaleCondensation {
  LinearModel model;              ///< states: keep_indices, in the given order
  double split_radius_rad_s = 0;  ///< |lambda| dividing slow from fast; 0: none held
  /// Eigenvalues of A_CC held at trim (|lambda| < split radius), 1/s; complex pairs both listed.
  std::vector<std::complex<double>> slow_eigenvalues;
  int residualized_modes = 0;  ///< eigenvalues of A_CC residualized (Eq. (9))
};

/// Condenses onto `keep_indices` in two time scales. The removed block's eigenvalues with
/// |lambda| >= split_radius_rad_s are fast: their part of x_C is residualized as in Eq. (9)
/// (P_f x_C' = 0). Those with |lambda| < split_radius_rad_s are slow: over a manoeuvre shorter than
/// their time constant they hardly move, so their part of x_C is held at trim (zero), which is the
/// truncation of their modal coordinates. With x_C = P_f x_C (P_f the spectral projector of A_CC
/// onto its fast invariant subspace, P_s = I - P_f):
///   x_C = S_R x_R + S_U u,   [S_R S_U] = -(A_CC + r P_s)^-1 P_f [A_CR B_C],
/// r = split_radius_rad_s (A_CC + r P_s equals A_CC on the fast subspace, where it is invertible,
/// and is invertible on the slow one since |lambda_s| < r), and A_1 = A_RR + A_RC S_R etc. as in
/// Condense. When A_CC has no slow eigenvalue (or split_radius_rad_s is 0) this is Eq. (9)
/// exactly; when a removed state is decoupled and slow, this drops its row and column. P_f comes
/// from the matrix sign function of the Cayley transform of A_CC / r (Newton's iteration), which
/// stays exact where A_CC has repeated eigenvalues without a full set of eigenvectors.
///
/// Throws std::invalid_argument (one sentence) for what Condense refuses, for a negative
/// split radius, and when an eigenvalue of A_CC lies on the split circle (the split is undefined).
TwoTimeScaleCondensation CondenseTwoTimeScale(const LinearModel& model,
                                              const std::vector<int>& keep_indices,
                                              double split_radius_rad_s);

/// The split radius that separates the eigenvalues of the removed block A_CC (the states not in
/// `keep_indices`) with |lambda| < slow_below_rad_s from the others: the geometric middle of the
/// gap between the largest slow and the smallest fast modulus, so that a small change of the model
/// (a perturbed design) keeps the same modes on each side. 0 when no eigenvalue is slow. Throws as
/// Condense for invalid arguments.
double SlowModeSplitRadius(const LinearModel& model, const std::vector<int>& keep_indices,
                           double slow_below_rad_s);

}  // namespace rotorhq
