#include "core/analysis/cvode_integrator.hpp"

#include <cvodes/cvodes.h>
#include <fmt/format.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <exception>
#include <limits>
#include <stdexcept>

namespace rotorhq {

struct CvodeIntegrator::Impl {
  SUNContext ctx = nullptr;
  N_Vector y = nullptr;
  N_Vector abstol = nullptr;
  SUNMatrix jac = nullptr;
  SUNLinearSolver ls = nullptr;
  void* mem = nullptr;
  Rhs rhs;
  RootFunctions roots;
  int n = 0;
  int n_roots = 0;
  std::optional<Eigen::MatrixXd> constant_jacobian;
  decltype(CvodeOptions::jacobian) jacobian;
  double relative_tolerance = 0.0;
  // Forward sensitivities: yS holds ns vectors (CVODES's layout; also the workspace for reading
  // and re-initializing them), S_work/Sdot_work the n x ns matrices the user's callback sees.
  SensitivityRhs sensitivity_rhs;
  bool sensitivities_enabled = false;
  int ns = 0;
  N_Vector* yS = nullptr;
  N_Vector* abstol_S = nullptr;
  Eigen::MatrixXd S_work, Sdot_work;
  Eigen::MatrixXd S_initial;  // the sensitivities of the last (re)initialization
  std::string cvode_message;  // last message from CVODE's error handler
  std::string* callback_error = nullptr;

  ~Impl() {
    if (mem) CVodeFree(&mem);  // also frees CVODES's sensitivity memory
    if (abstol_S) N_VDestroyVectorArray(abstol_S, ns);
    if (yS) N_VDestroyVectorArray(yS, ns);
    if (ls) SUNLinSolFree(ls);
    if (jac) SUNMatDestroy(jac);
    if (abstol) N_VDestroy(abstol);
    if (y) N_VDestroy(y);
    if (ctx) SUNContext_Free(&ctx);
  }

  void StoreSensitivities(const Eigen::MatrixXd& S) {
    S_initial = S;
    for (int j = 0; j < ns; ++j)
      Eigen::Map<Eigen::VectorXd>(N_VGetArrayPointer(yS[j]), n) = S.col(j);
  }
  // Sensitivities at t (CVodeGetSensDky). Before the first step since a (re)initialization there
  // is no step to interpolate in (the step size is still 0): they are the initial ones.
  int GetSensitivities(double t, Eigen::MatrixXd& S) {
    long steps = 0;
    realtype t_current = 0.0;
    if (CVodeGetNumSteps(mem, &steps) == CV_SUCCESS && steps == 0 &&
        CVodeGetCurrentTime(mem, &t_current) == CV_SUCCESS && t == t_current) {
      S = S_initial;
      return CV_SUCCESS;
    }
    const int flag = CVodeGetSensDky(mem, t, 0, yS);
    if (flag < 0) return flag;
    S.resize(n, ns);
    for (int j = 0; j < ns; ++j)
      S.col(j) = Eigen::Map<const Eigen::VectorXd>(N_VGetArrayPointer(yS[j]), n);
    return flag;
  }
  int ReInitSensitivities(const Eigen::MatrixXd& S) {
    StoreSensitivities(S);
    return CVodeSensReInit(mem, CV_STAGGERED, yS);
  }
};

struct CvodeCallbacks {
  // Runs a user callback for CVODE: no exception may cross into C, so one becomes flag -1 with its
  // message kept for the result (`what` names the callback when the exception carries no message).
  template <typename F>
  static int Guarded(CvodeIntegrator::Impl* impl, const char* what, F&& callback) {
    try {
      return callback();
    } catch (const std::exception& e) {
      if (impl->callback_error) *impl->callback_error = e.what();
      return -1;
    } catch (...) {
      if (impl->callback_error)
        *impl->callback_error = fmt::format("unknown exception in {}", what);
      return -1;
    }
  }
  static int Rhs(realtype t, N_Vector y, N_Vector ydot, void* user) {
    auto* impl = static_cast<CvodeIntegrator::Impl*>(user);
    return Guarded(impl, "the right-hand side", [&] {
      Eigen::Map<const Eigen::VectorXd> ym(N_VGetArrayPointer(y), impl->n);
      Eigen::Map<Eigen::VectorXd> dm(N_VGetArrayPointer(ydot), impl->n);
      const int flag = impl->rhs(t, ym, dm);
      if (flag == 0 && !dm.allFinite()) return 1;  // let CVODE retry with a smaller step
      return flag;
    });
  }
  static int Root(realtype t, N_Vector y, realtype* gout, void* user) {
    auto* impl = static_cast<CvodeIntegrator::Impl*>(user);
    return Guarded(impl, "a root function", [&] {
      Eigen::Map<const Eigen::VectorXd> ym(N_VGetArrayPointer(y), impl->n);
      Eigen::Map<Eigen::VectorXd> gm(gout, impl->n_roots);
      return impl->roots(t, ym, gm) == 0 ? 0 : -1;
    });
  }
  static int SensitivityRhs(int ns, realtype t, N_Vector y, N_Vector ydot, N_Vector* yS,
                            N_Vector* ySdot, void* user, N_Vector, N_Vector) {
    auto* impl = static_cast<CvodeIntegrator::Impl*>(user);
    return Guarded(impl, "the sensitivity right-hand side", [&] {
      const int n = impl->n;
      Eigen::Map<const Eigen::VectorXd> ym(N_VGetArrayPointer(y), n);
      Eigen::Map<const Eigen::VectorXd> ydm(N_VGetArrayPointer(ydot), n);
      for (int j = 0; j < ns; ++j)
        impl->S_work.col(j) = Eigen::Map<const Eigen::VectorXd>(N_VGetArrayPointer(yS[j]), n);
      impl->Sdot_work.setZero();
      const int flag = impl->sensitivity_rhs(t, ym, ydm, impl->S_work, impl->Sdot_work);
      if (flag != 0) return flag;
      if (!impl->Sdot_work.allFinite()) return 1;  // let CVODE retry with a smaller step
      for (int j = 0; j < ns; ++j)
        Eigen::Map<Eigen::VectorXd>(N_VGetArrayPointer(ySdot[j]), n) = impl->Sdot_work.col(j);
      return 0;
    });
  }
  static int Jac(realtype t, N_Vector y, N_Vector, SUNMatrix J, void* user, N_Vector, N_Vector,
                 N_Vector) {
    auto* impl = static_cast<CvodeIntegrator::Impl*>(user);
    Eigen::Map<Eigen::MatrixXd> jm(SUNDenseMatrix_Data(J), impl->n,
                                   impl->n);  // column-major, like Eigen
    if (!impl->jacobian) {
      jm = *impl->constant_jacobian;
      return 0;
    }
    return Guarded(impl, "the Jacobian", [&] {
      Eigen::Map<const Eigen::VectorXd> ym(N_VGetArrayPointer(y), impl->n);
      jm.setZero();
      const int flag = impl->jacobian(t, ym, jm);
      if (flag == 0 && !jm.allFinite()) return 1;  // a recoverable failure: CVODE retries
      return flag;
    });
  }
  static void Error(int code, const char* module, const char* function, char* msg, void* user) {
    auto* impl = static_cast<CvodeIntegrator::Impl*>(user);
    impl->cvode_message = fmt::format("{} in {} ({}, flag {})", msg ? msg : "",
                                      function ? function : "?", module ? module : "CVODE", code);
  }
};

namespace {

void Check(int flag, const char* function, const std::string& detail = {}) {
  if (flag < 0) {
    throw std::runtime_error(fmt::format("CVODE setup failed in {} (flag {}){}", function, flag,
                                         detail.empty() ? "" : ": " + detail));
  }
}

}  // namespace

CvodeIntegrator::CvodeIntegrator(Rhs rhs, double t0, const Eigen::VectorXd& y0,
                                 const CvodeOptions& options)
    : impl_(std::make_unique<Impl>()) {
  Impl& I = *impl_;
  I.rhs = std::move(rhs);
  I.n = static_cast<int>(y0.size());
  I.constant_jacobian = options.constant_jacobian;
  I.jacobian = options.jacobian;
  I.relative_tolerance = options.relative_tolerance;
  t_reached_ = t0;
  I.callback_error = &callback_error_;
  if (options.absolute_tolerance.size() != y0.size()) {
    throw std::invalid_argument(
        "CVODE: the absolute tolerance vector does not match the state size.");
  }
  if (I.constant_jacobian &&
      (I.constant_jacobian->rows() != I.n || I.constant_jacobian->cols() != I.n)) {
    throw std::invalid_argument("CVODE: the constant Jacobian does not match the state size.");
  }
  Check(SUNContext_Create(nullptr, &I.ctx), "SUNContext_Create");
  I.y = N_VNew_Serial(I.n, I.ctx);
  I.abstol = N_VNew_Serial(I.n, I.ctx);
  if (!I.y || !I.abstol)
    throw std::runtime_error("CVODE setup failed in N_VNew_Serial (out of memory).");
  Eigen::Map<Eigen::VectorXd>(N_VGetArrayPointer(I.y), I.n) = y0;
  Eigen::Map<Eigen::VectorXd>(N_VGetArrayPointer(I.abstol), I.n) = options.absolute_tolerance;
  I.mem = CVodeCreate(CV_BDF, I.ctx);
  if (!I.mem) throw std::runtime_error("CVODE setup failed in CVodeCreate.");
  Check(CVodeSetErrHandlerFn(I.mem, &CvodeCallbacks::Error, &I), "CVodeSetErrHandlerFn");
  Check(CVodeInit(I.mem, &CvodeCallbacks::Rhs, t0, I.y), "CVodeInit", I.cvode_message);
  Check(CVodeSetUserData(I.mem, &I), "CVodeSetUserData");
  Check(CVodeSVtolerances(I.mem, options.relative_tolerance, I.abstol), "CVodeSVtolerances",
        I.cvode_message);
  I.jac = SUNDenseMatrix(I.n, I.n, I.ctx);
  I.ls = SUNLinSol_Dense(I.y, I.jac, I.ctx);
  if (!I.jac || !I.ls)
    throw std::runtime_error("CVODE setup failed in SUNDenseMatrix/SUNLinSol_Dense.");
  Check(CVodeSetLinearSolver(I.mem, I.ls, I.jac), "CVodeSetLinearSolver", I.cvode_message);
  if (I.jacobian || I.constant_jacobian)
    Check(CVodeSetJacFn(I.mem, &CvodeCallbacks::Jac), "CVodeSetJacFn");
  Check(CVodeSetMaxNumSteps(I.mem, options.max_steps), "CVodeSetMaxNumSteps");
  if (options.max_step_s > 0) Check(CVodeSetMaxStep(I.mem, options.max_step_s), "CVodeSetMaxStep");
}

CvodeIntegrator::~CvodeIntegrator() = default;

bool CvodeIntegrator::SetStopTime(double t) {
  stop_time_ = t;
  const int flag = CVodeSetStopTime(impl_->mem, t);
  if (flag < 0) {
    error_ = fmt::format("CVodeSetStopTime failed (flag {}): {}", flag, impl_->cvode_message);
    return false;
  }
  return true;
}

void CvodeIntegrator::SetRootFunctions(int n_roots, RootFunctions g) {
  Impl& I = *impl_;
  I.roots = std::move(g);
  I.n_roots = n_roots;
  Check(CVodeRootInit(I.mem, n_roots, n_roots > 0 ? &CvodeCallbacks::Root : nullptr),
        "CVodeRootInit", I.cvode_message);
}

void CvodeIntegrator::EnableSensitivities(SensitivityRhs fS, const Eigen::MatrixXd& S0,
                                          const Eigen::MatrixXd& absolute_tolerance,
                                          bool error_control) {
  Impl& I = *impl_;
  if (!fS) throw std::invalid_argument("CVODES: the sensitivity right-hand side is empty.");
  if (S0.rows() != I.n || S0.cols() < 1) {
    throw std::invalid_argument(
        fmt::format("CVODES: the initial sensitivities are {} x {}, expected {} x ns with ns >= 1.",
                    S0.rows(), S0.cols(), I.n));
  }
  if (absolute_tolerance.rows() != S0.rows() || absolute_tolerance.cols() != S0.cols()) {
    throw std::invalid_argument(fmt::format(
        "CVODES: the sensitivity absolute tolerances are {} x {}, expected {} x {} like S0.",
        absolute_tolerance.rows(), absolute_tolerance.cols(), S0.rows(), S0.cols()));
  }
  if (!(absolute_tolerance.array() >= 0.0).all())
    throw std::invalid_argument("CVODES: a sensitivity absolute tolerance is negative or NaN.");
  if (I.yS) throw std::runtime_error("CVodeSensInit: sensitivities are already enabled.");

  // CVodeSensInit sets only the sensitivities' value, not the rest of their step history: once
  // steps were taken, start afresh at the time reached.
  long steps = 0;
  Check(CVodeGetNumSteps(I.mem, &steps), "CVodeGetNumSteps");
  if (steps > 0) {
    const double stop_time = stop_time_;
    Check(CVodeGetDky(I.mem, t_reached_, 0, I.y), "CVodeGetDky", I.cvode_message);
    ReInit(t_reached_, Eigen::Map<Eigen::VectorXd>(N_VGetArrayPointer(I.y), I.n), nullptr);
    if (stop_time > t_reached_ && !SetStopTime(stop_time)) throw std::runtime_error(error_);
  }

  const int ns = static_cast<int>(S0.cols());
  I.yS = N_VCloneVectorArray(ns, I.y);
  if (!I.yS)
    throw std::runtime_error("CVODES setup failed in N_VCloneVectorArray (out of memory).");
  I.abstol_S = N_VCloneVectorArray(ns, I.y);
  I.ns = ns;
  if (!I.abstol_S)
    throw std::runtime_error("CVODES setup failed in N_VCloneVectorArray (out of memory).");
  for (int j = 0; j < ns; ++j) {
    Eigen::Map<Eigen::VectorXd>(N_VGetArrayPointer(I.abstol_S[j]), I.n) = absolute_tolerance.col(j);
  }
  I.sensitivity_rhs = std::move(fS);
  I.S_work.resize(I.n, ns);
  I.Sdot_work.resize(I.n, ns);
  I.StoreSensitivities(S0);
  Check(CVodeSensInit(I.mem, ns, CV_STAGGERED, &CvodeCallbacks::SensitivityRhs, I.yS),
        "CVodeSensInit", I.cvode_message);
  Check(CVodeSensSVtolerances(I.mem, I.relative_tolerance, I.abstol_S), "CVodeSensSVtolerances",
        I.cvode_message);
  Check(CVodeSetSensErrCon(I.mem, error_control ? SUNTRUE : SUNFALSE),
        "CVodeSetSensErrCon", I.cvode_message);
  I.sensitivities_enabled = true;
}

bool CvodeIntegrator::SensitivitiesEnabled() const { return impl_->sensitivities_enabled; }

bool CvodeIntegrator::Sensitivities(Eigen::MatrixXd& S) {
  Impl& I = *impl_;
  if (!I.sensitivities_enabled) {
    error_ = "Sensitivities: forward sensitivity analysis is not enabled.";
    return false;
  }
  const int flag = I.GetSensitivities(t_reached_, S);
  if (flag < 0) {
    error_ = fmt::format("CVodeGetSensDky failed at t = {} s (flag {}): {}", t_reached_, flag,
                         I.cvode_message);
    return false;
  }
  return true;
}

void CvodeIntegrator::Restart(double t, const Eigen::VectorXd& y) {
  Impl& I = *impl_;
  if (!I.sensitivities_enabled) {
    ReInit(t, y, nullptr);
    return;
  }
  Eigen::MatrixXd S;
  Check(I.GetSensitivities(t, S), "CVodeGetSensDky", I.cvode_message);
  ReInit(t, y, &S);
}

void CvodeIntegrator::Restart(double t, const Eigen::VectorXd& y, const Eigen::MatrixXd& S) {
  Impl& I = *impl_;
  if (!I.sensitivities_enabled)
    throw std::logic_error("CVODES: Restart with sensitivities, but they are not enabled.");
  if (S.rows() != I.n || S.cols() != I.ns) {
    throw std::invalid_argument(
        fmt::format("CVODES: the restart sensitivities are {} x {}, expected {} x {}.", S.rows(),
                    S.cols(), I.n, I.ns));
  }
  ReInit(t, y, &S);
}

void CvodeIntegrator::ReInit(double t, const Eigen::VectorXd& y, const Eigen::MatrixXd* S) {
  Impl& I = *impl_;
  if (y.size() != I.n)
    throw std::invalid_argument("CVODE: the restart state does not match the state size.");
  Eigen::Map<Eigen::VectorXd>(N_VGetArrayPointer(I.y), I.n) = y;
  Check(CVodeReInit(I.mem, t, I.y), "CVodeReInit", I.cvode_message);
  if (S) Check(I.ReInitSensitivities(*S), "CVodeSensReInit", I.cvode_message);
  // CVODE 6.4 keeps a stop time across CVodeReInit (and has no CVodeClearStopTime): move it out of
  // the way; the caller sets the next one.
  Check(CVodeSetStopTime(I.mem, std::numeric_limits<double>::max()), "CVodeSetStopTime");
  stop_time_ = std::numeric_limits<double>::max();
  t_reached_ = t;
}

bool CvodeIntegrator::AdvanceTo(double t_out, Eigen::VectorXd& y) {
  Impl& I = *impl_;
  double t_reached = 0.0;
  int flag = CV_SUCCESS;
  roots_found_.clear();
  for (int recoveries = 0;; ++recoveries) {
    do {
      flag = CVode(I.mem, t_out, I.y, &t_reached, CV_NORMAL);
    } while (flag == CV_TSTOP_RETURN && t_reached < t_out);
    // A root function that stays exactly zero just after a root it returned (a signal whose
    // derivative vanishes on an interval) makes CVODE refuse to go on ("Root found at and very near
    // t"). Restart at the current point: CVODE's start-up check then holds such a function inactive
    // until it leaves zero.
    if (flag != CV_ILL_INPUT || I.n_roots == 0 || recoveries >= 8 ||
        I.cvode_message.find("very near") == std::string::npos) {
      break;
    }
    // Restart at the point last returned (the root): CVODE's internal time may already lie beyond
    // it.
    const double t_back = t_reached_;
    // The sensitivities restart with it, from their value there (read before CVodeReInit discards
    // the step history they are interpolated from).
    if (CVodeGetDky(I.mem, t_back, 0, I.y) < 0) break;
    Eigen::MatrixXd S_back;
    if (I.sensitivities_enabled && I.GetSensitivities(t_back, S_back) < 0) break;
    if (CVodeReInit(I.mem, t_back, I.y) < 0) break;
    if (I.sensitivities_enabled && I.ReInitSensitivities(S_back) < 0) break;
    CVodeSetStopTime(I.mem, stop_time_ > t_back ? stop_time_ : std::numeric_limits<double>::max());
    I.cvode_message.clear();
  }
  t_reached_ = t_reached;
  if (flag == CV_ROOT_RETURN) {
    roots_found_.assign(static_cast<std::size_t>(I.n_roots), 0);
    if (CVodeGetRootInfo(I.mem, roots_found_.data()) < 0) {
      error_ = "CVodeGetRootInfo failed after a root was found.";
      return false;
    }
  }
  if (flag < 0) {
    const char* name = CVodeGetReturnFlagName(flag);
    error_ = fmt::format("integration failed at t = {:.4f} s: CVode returned {}{}{}", t_reached,
                         name ? name : "?", I.cvode_message.empty() ? "" : " - " + I.cvode_message,
                         callback_error_.empty() ? "" : " (" + callback_error_ + ")");
    if (name) free(const_cast<char*>(name));
    return false;
  }
  y = Eigen::Map<Eigen::VectorXd>(N_VGetArrayPointer(I.y), I.n);
  return true;
}

CvodeStats CvodeIntegrator::Stats() const {
  CvodeStats s;
  long v = 0;
  if (CVodeGetNumSteps(impl_->mem, &v) == CV_SUCCESS) s.steps = v;
  if (CVodeGetNumRhsEvals(impl_->mem, &v) == CV_SUCCESS) s.rhs_evaluations = v;
  if (CVodeGetNumJacEvals(impl_->mem, &v) == CV_SUCCESS) s.jacobian_evaluations = v;
  if (CVodeGetNumErrTestFails(impl_->mem, &v) == CV_SUCCESS) s.error_test_failures = v;
  if (CVodeGetNumNonlinSolvConvFails(impl_->mem, &v) == CV_SUCCESS)
    s.nonlinear_convergence_failures = v;
  long lin_rhs = 0;
  if (CVodeGetNumLinRhsEvals(impl_->mem, &lin_rhs) == CV_SUCCESS) s.rhs_evaluations += lin_rhs;
  if (impl_->sensitivities_enabled) {
    if (CVodeGetSensNumRhsEvals(impl_->mem, &v) == CV_SUCCESS) s.sensitivity_rhs_evaluations = v;
    if (CVodeGetSensNumErrTestFails(impl_->mem, &v) == CV_SUCCESS)
      s.sensitivity_error_test_failures = v;
  }
  return s;
}

}  // namespace rotorhq
