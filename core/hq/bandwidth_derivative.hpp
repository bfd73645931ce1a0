#pragma once
/// \file
/// Exact derivatives of the bandwidth and the phase delay of a linear model's response with
/// respect to parameters that move the model (dA, dB, dC, dD per parameter), by the implicit
/// crossings of metrics.hpp's definitions:
///  - a phase crossing Phi(omega_c) = level moves by d omega_c = -(dPhi/dX)/(dPhi/d omega);
///  - the gain crossing |G(omega_g)|dB = |G(omega_180)|dB + 6 moves by
///    d omega_g = -(dH/dX + dH/d omega_180 d omega_180)/(dH/d omega_g);
///  - tau_p is the slope of the least-squares phase line over [omega_180, 2 omega_180], sampled at
///    omega_180 c_i, so it moves with the phase at the samples and with omega_180 itself.
/// with dG/dX = C M^-1 dA M^-1 B + C M^-1 dB + dC M^-1 B + dD and dG/d omega = -j C M^-2 B,
/// M = j omega I - A, evaluated at the crossings ComputeBandwidth found.

#include <string>
#include <vector>

#include "core/analysis/linear_model.hpp"
#include "core/hq/metrics.hpp"

namespace rotorhq::hq {

struct BandwidthDerivative {
  bool ok = false;
  std::string message;  ///< why not (a crossing the phase touches without crossing), when !ok
  /// Whether omega_BW (and tau_p) are defined at all; when not, the derivatives are zero.
  bool omega_bw_defined = false, tau_p_defined = false;
  std::vector<double> d_omega_bw;  ///< rad/s per unit of each parameter
  std::vector<double> d_tau_p;     ///< s per unit of each parameter
};

/// The derivatives of bw = ComputeBandwidth(response of `model` from `input` to `output`, type,
/// options) along each of `derivatives` (dA, dB, dC, dD of the model per parameter).
BandwidthDerivative DifferentiateBandwidth(const LinearModel& model, int input, int output,
                                           ResponseType type, const BandwidthResult& bw,
                                           const std::vector<LinearModel>& derivatives,
                                           const BandwidthOptions& options = {});

}  // namespace rotorhq::hq
