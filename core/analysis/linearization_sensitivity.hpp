#pragma once
/// \file
/// Exact derivatives of the closed-loop linearization with respect to the design: dA/dX, dB/dX,
/// dC/dX and dD/dX along design directions, with the trim moving as the design does (its
/// sensitivities, TrimSensitivities). They are second derivatives of the azimuth-averaged model,
/// taken with jets of jets (TangentJet, core/model/scalar.hpp): no finite difference and no
/// perturbed trim. The matrices themselves come out of the same jets, exact Jacobians of the
/// equations Linearize differences.

#include <string>
#include <vector>

#include "core/analysis/linear_model.hpp"
#include "core/analysis/trim.hpp"

namespace rotorhq {

struct LinearizationSensitivity {
  bool ok = false;
  std::string message;  ///< why not, when !ok
  /// The closed loop as Linearize returns it (same signals and layout), its matrices exact.
  LinearModel closed_loop;
  /// The design directions differentiated (indices of the design jets' derivatives).
  std::vector<int> directions;
  /// Per direction, in that order: d(A, B, C, D)/d direction (the matrices only, no signals).
  std::vector<LinearModel> derivatives;
  double cpu_seconds = 0;  ///< CPU time of every thread it used
};

/// The closed loop about `trim` (converged, of model `m`) and its derivatives along `directions`
/// of `design` (each parameter's jet derivatives say how it moves along each direction, as for
/// TrimSensitivities), the trim moving by `sensitivity` (TrimSensitivities of the same design).
/// azimuth_samples 0: the aircraft's. The directions are spread over `threads` threads.
LinearizationSensitivity ClosedLoopLinearizationSensitivity(
    const ModelParameters& m, const DesignParametersT<DesignJet>& design, const TrimResult& trim,
    const TrimSensitivity& sensitivity, const std::vector<int>& directions,
    int azimuth_samples = 0, int threads = 1);

}  // namespace rotorhq
