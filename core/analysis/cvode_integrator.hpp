#pragma once
/// \file
/// RAII wrapper of SUNDIALS CVODES (BDF, dense direct linear solver), optionally with forward
/// sensitivity analysis (staggered corrector). Every CVODE return flag is
/// checked and reported with the function's name; CVODE's own error printing is routed into
/// LastError() (it must never reach the terminal, where it would corrupt the workbench screen). The
/// right-hand side callback never lets an exception escape into C.

#include <Eigen/Dense>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace rotorhq {

struct CvodeOptions {
  double relative_tolerance = 1e-6;
  Eigen::VectorXd absolute_tolerance;  ///< per state; must have the system's size
  long max_steps = 200000;
  double max_step_s = 0.0;  ///< 0: no limit
  /// If set, CVODE's Newton iteration uses this constant matrix as its Jacobian (e.g. the
  /// linearization about trim) instead of difference quotients: it only changes the iteration's
  /// convergence, not the accuracy of the solution, which the error test controls.
  std::optional<Eigen::MatrixXd> constant_jacobian;
  /// If set, CVODE's Newton matrix uses this exact Jacobian J = df/dy (n x n, zeroed on entry) at
  /// (t, y) (CVodeSetJacFn); it takes precedence over constant_jacobian. Returns 0 on success,
  /// > 0 for a recoverable error (also when J is not finite), < 0 for an unrecoverable one; an
  /// exception is caught and reported as an unrecoverable error.
  std::function<int(double t, const Eigen::Ref<const Eigen::VectorXd>& y,
                    Eigen::Ref<Eigen::MatrixXd> J)>
      jacobian;
};

struct CvodeStats {
  long steps = 0;
  long rhs_evaluations = 0;
  long jacobian_evaluations = 0;
  long error_test_failures = 0;
  long nonlinear_convergence_failures = 0;
  /// Calls of the sensitivity right-hand side since the last (re)initialization
  /// (CVodeGetSensNumRhsEvals) and the sensitivities' error test failures
  /// (CVodeGetSensNumErrTestFails); 0 without sensitivities.
  long sensitivity_rhs_evaluations = 0, sensitivity_error_test_failures = 0;
};

class CvodeIntegrator {
 public:
  /// f(t, y, ydot) returns 0 on success, > 0 for a recoverable error (CVODE retries with a smaller
  /// step), < 0 for an unrecoverable one (set a message with SetCallbackError first).
  using Rhs = std::function<int(double t, const Eigen::Ref<const Eigen::VectorXd>& y,
                                Eigen::Ref<Eigen::VectorXd> ydot)>;

  /// Throws std::runtime_error naming the CVODE function if the setup fails.
  CvodeIntegrator(Rhs rhs, double t0, const Eigen::VectorXd& y0, const CvodeOptions& options);
  ~CvodeIntegrator();
  CvodeIntegrator(const CvodeIntegrator&) = delete;
  CvodeIntegrator& operator=(const CvodeIntegrator&) = delete;

  /// Integrates to t_out (CV_NORMAL, interpolated output). Returns false on failure; LastError()
  /// says why. With root functions set, it stops early at a root (RootFound() then lists them);
  /// call it again with the same t_out to go on.
  bool AdvanceTo(double t_out, Eigen::VectorXd& y);
  /// Time reached by the last AdvanceTo (t_out, or the root's time when it stopped at a root); the
  /// start or restart time before the first.
  double TimeReached() const { return t_reached_; }

  /// g(t, y, gout) fills gout (size n_roots) with functions whose zero crossings CVODE locates
  /// (CVodeRootInit); returns 0, or non-zero to stop the integration as failed.
  using RootFunctions = std::function<int(double t, const Eigen::Ref<const Eigen::VectorXd>& y,
                                          Eigen::Ref<Eigen::VectorXd> gout)>;
  /// Throws std::runtime_error naming the CVODE function if the setup fails.
  void SetRootFunctions(int n_roots, RootFunctions g);
  /// After an AdvanceTo that stopped at a root: per root function 0 (no crossing), +1 (g rising
  /// through zero) or -1 (falling); empty when the last AdvanceTo did not stop at a root.
  const std::vector<int>& RootFound() const { return roots_found_; }
  /// Restarts the integration at (t, y) with the same options and root functions (CVodeReInit):
  /// used at input corners, where the right-hand side's derivative and the root functions may jump.
  /// With sensitivities enabled they stay continuous: they are read at t (CVodeGetSensDky, so t
  /// must lie in the last step taken, as TimeReached() does) and re-initialized with those
  /// (CVodeSensReInit). Throws std::runtime_error naming the CVODE function on failure.
  void Restart(double t, const Eigen::VectorXd& y);
  /// Forbid CVODE to step past t (an input corner); cleared automatically once reached.
  bool SetStopTime(double t);

  /// dS/dt = (df/dy) S + df/dp for all ns parameters at once: S and Sdot are n x ns (column j =
  /// parameter j). ydot = f(t, y) comes from CVODES. Returns 0 on success, > 0 for a recoverable
  /// error (also when Sdot is not finite), < 0 for an unrecoverable one (set a message with
  /// SetCallbackError first); an exception is caught and reported as an unrecoverable error.
  using SensitivityRhs = std::function<int(double t, const Eigen::Ref<const Eigen::VectorXd>& y,
                                           const Eigen::Ref<const Eigen::VectorXd>& ydot,
                                           const Eigen::Ref<const Eigen::MatrixXd>& S,
                                           Eigen::Ref<Eigen::MatrixXd> Sdot)>;
  /// Turns on forward sensitivity analysis (CVodeSensInit, CV_STAGGERED, the user's right-hand
  /// side; with `error_control` the sensitivities are in the error test, CVodeSetSensErrCon; without
  /// it the steps are the state's alone and S is integrated on them) from S0 (n x ns, ns >= 1) at
  /// the integrator's current time, TimeReached(); if steps were already taken, the state
  /// integration restarts there (CVodeReInit), since CVODES starts sensitivities only with a fresh
  /// step history. `absolute_tolerance` is n x ns (column j the absolute tolerances of S's column
  /// j, CVodeSensSVtolerances), the relative tolerance that of the state. Throws
  /// std::runtime_error naming the CVODE function on failure (or when already enabled),
  /// std::invalid_argument on size mismatch, an empty fS or a negative tolerance.
  void EnableSensitivities(SensitivityRhs fS, const Eigen::MatrixXd& S0,
                           const Eigen::MatrixXd& absolute_tolerance, bool error_control = true);
  /// True once EnableSensitivities succeeded.
  bool SensitivitiesEnabled() const;
  /// The sensitivities (n x ns) at TimeReached() (after a successful AdvanceTo, including one that
  /// stopped at a root), via CVodeGetSensDky at that time. Returns false with LastError() set on
  /// failure or when sensitivities are not enabled.
  bool Sensitivities(Eigen::MatrixXd& S);
  /// Restart that also re-initializes the sensitivities (CVodeSensReInit) to S (n x ns). Throws
  /// std::logic_error if sensitivities are not enabled, std::invalid_argument on size mismatch,
  /// std::runtime_error naming the CVODE function on failure.
  void Restart(double t, const Eigen::VectorXd& y, const Eigen::MatrixXd& S);

  const std::string& LastError() const { return error_; }
  CvodeStats Stats() const;
  /// Used by the right-hand side to explain a negative return.
  void SetCallbackError(std::string message) { callback_error_ = std::move(message); }

 private:
  struct Impl;
  // CVodeReInit at (t, y) and, if S is given, CVodeSensReInit with it; throws on failure.
  void ReInit(double t, const Eigen::VectorXd& y, const Eigen::MatrixXd* S);

  std::unique_ptr<Impl> impl_;
  std::string error_;
  std::string callback_error_;
  double t_reached_ = 0.0;
  double stop_time_ = 0.0;  // the last stop time set (re-applied after a recovery restart)
  std::vector<int> roots_found_;
  friend struct CvodeCallbacks;
};

}  // namespace rotorhq
