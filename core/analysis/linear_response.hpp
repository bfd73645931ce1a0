#pragma once
/// \file
/// Exact sampled response of a linear model to a piecewise-linear input (first-order hold).
///
/// Used to simulate low-order models (transfer-function fits, condensed models) thousands of times
/// during gradient evaluation: discretize once per model and time step, then each simulation is a
/// sequence of small matrix-vector products.

#include <Eigen/Dense>
#include <vector>

#include "core/analysis/linear_model.hpp"

namespace rotorhq {

/// First-order-hold discretization of x' = A x + B u, y = C x + D u at a fixed step:
///   x[k+1] = Phi x[k] + Gamma0 u[k] + Gamma1 u[k+1],   y[k] = C x[k] + D u[k],
/// exact when u is linear between samples. Computed from the matrix exponential of the augmented
/// matrix
/// [[A, B, 0], [0, 0, I], [0, 0, 0]] * dt (Eigen unsupported MatrixFunctions).
struct DiscreteLinearModel {
  Eigen::MatrixXd phi;     ///< n x n state transition over one step
  Eigen::MatrixXd gamma0;  ///< n x m, multiplies the input at the start of the step
  Eigen::MatrixXd gamma1;  ///< n x m, multiplies the input at the end of the step
  Eigen::MatrixXd C;       ///< p x n, copied from the model
  Eigen::MatrixXd D;       ///< p x m, copied from the model
  double dt_s = 0.0;       ///< time step (s)
};

/// Discretizes `model` with time step `dt_s` (s). Preconditions (std::invalid_argument otherwise):
/// the model passes ValidateLinearModel and dt_s is positive and finite.
DiscreteLinearModel DiscretizeFirstOrderHold(const LinearModel& model, double dt_s);

/// Sampled outputs of a linear simulation.
struct LinearResponse {
  std::vector<double> time_s;  ///< t[k] = k * dt (s), k = 0..N-1
  Eigen::MatrixXd outputs;     ///< N x p: row k holds y(t[k]) in the model's output units
};

/// Simulates `model` for the input samples `inputs` (N x m, row k = u(k dt); linear between
/// samples) from the initial state `x0` (size n; empty means zero). Exact (to rounding) for
/// piecewise-linear inputs whose corners lie on samples, e.g. a ramp-then-hold whose ramp time is a
/// multiple of dt. Preconditions (std::invalid_argument otherwise): inputs has m columns and at
/// least one row; x0 is empty or of size n.
LinearResponse SimulateLinearResponse(const DiscreteLinearModel& model,
                                      const Eigen::MatrixXd& inputs,
                                      const Eigen::VectorXd& x0 = Eigen::VectorXd());

/// Convenience overload: discretizes with `dt_s` and simulates.
LinearResponse SimulateLinearResponse(const LinearModel& model, double dt_s,
                                      const Eigen::MatrixXd& inputs,
                                      const Eigen::VectorXd& x0 = Eigen::VectorXd());

/// Input samples (N x num_inputs, N = round(duration_s / dt_s) + 1) of a ramp-then-hold on input
/// `input`: 0 at t = 0, rising linearly to `amplitude` at t = ramp_time_s, then held; all other
/// inputs zero. ramp_time_s = 0 gives an ideal step (the amplitude is applied from the first
/// sample, i.e. at t = 0+). The ramp corner is exact only when ramp_time_s is a multiple of dt_s.
/// Preconditions (std::invalid_argument otherwise): dt_s > 0, duration_s >= 0, ramp_time_s >= 0, 0
/// <= input < num_inputs.
Eigen::MatrixXd RampHoldInput(int num_inputs, int input, double amplitude, double ramp_time_s,
                              double dt_s, double duration_s);

/// exp(M tau) z for a small dense M, to rounding: the Taylor series applied to the vector (only
/// matrix-vector products), over as many equal sub-steps as make |M tau|_1 per sub-step at most
/// 0.5. Much cheaper than forming exp(M tau) when one vector is propagated to many times (root
/// finding inside a sampling interval). Preconditions: M square, z of its size, tau >= 0 and
/// finite.
Eigen::VectorXd PropagateExactly(const Eigen::MatrixXd& M, const Eigen::VectorXd& z, double tau);

}  // namespace rotorhq
