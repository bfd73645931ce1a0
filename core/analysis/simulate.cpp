#include "core/analysis/simulate.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>

#include "core/analysis/cvode_integrator.hpp"
#include "core/model/helicopter.hpp"

namespace rotorhq {

double StepInput::Value(double t) const {
  if (t <= start_s) return 0.0;
  if (ramp_s <= 0.0 || t >= start_s + ramp_s) return amplitude;
  return amplitude * (t - start_s) / ramp_s;
}

void SimulationOptions::Validate() const {
  if (!(duration_s > 0.0 && duration_s <= 600.0))
    throw std::invalid_argument("simulation duration must be in (0, 600] s.");
  if (!(sample_rate_hz >= 1.0 && sample_rate_hz <= 10000.0))
    throw std::invalid_argument("sample rate must be between 1 and 10000 Hz.");
  if (!(relative_tolerance >= 1e-12 && relative_tolerance <= 1e-2))
    throw std::invalid_argument("relative tolerance must be between 1e-12 and 1e-2.");
  if (!(absolute_tolerance_scale > 0.0))
    throw std::invalid_argument("absolute tolerance scale must be positive.");
}

std::string_view ToString(SimulationStatus status) {
  switch (status) {
    case SimulationStatus::kOk:
      return "ok";
    case SimulationStatus::kIntegratorFailure:
      return "integrator failure";
    case SimulationStatus::kCancelled:
      return "cancelled";
    case SimulationStatus::kInvalidInput:
      return "invalid input";
  }
  return "?";
}

std::vector<double> SimulationResult::StateColumn(int state) const {
  std::vector<double> v(static_cast<std::size_t>(states.rows()));
  for (Eigen::Index i = 0; i < states.rows(); ++i)
    v[static_cast<std::size_t>(i)] = states(i, state);
  return v;
}

std::vector<double> SimulationResult::OutputColumn(int output) const {
  std::vector<double> v(static_cast<std::size_t>(outputs.rows()));
  for (Eigen::Index i = 0; i < outputs.rows(); ++i)
    v[static_cast<std::size_t>(i)] = outputs(i, output);
  return v;
}

namespace {

double AbsoluteToleranceFor(const std::string_view unit, StateGroup group) {
  if (group == StateGroup::kInflow) return 1e-9;
  if (unit == "rad") return 1e-8;
  return 1e-7;
}

// Times at which inputs have corners: the integrator is told not to step across them.
std::vector<double> Corners(const std::vector<StepInput>& inputs, double duration) {
  std::vector<double> c;
  for (const auto& in : inputs) {
    for (double t : {in.start_s, in.start_s + std::max(in.ramp_s, 0.0)}) {
      if (t > 0.0 && t < duration) c.push_back(t);
    }
  }
  std::sort(c.begin(), c.end());
  c.erase(std::unique(c.begin(), c.end()), c.end());
  return c;
}

// Sum of the inputs' slopes on the interval that contains t (the ramps' slopes while they ramp).
Eigen::VectorXd InputSlopes(const std::vector<StepInput>& inputs, double t, int num_inputs) {
  Eigen::VectorXd du = Eigen::VectorXd::Zero(num_inputs);
  for (const auto& in : inputs) {
    if (in.ramp_s > 0.0 && t > in.start_s && t < in.start_s + in.ramp_s) {
      du[in.channel] += in.amplitude / in.ramp_s;
    }
  }
  return du;
}

// Records the extrema of the watched signals. g_i = w_x f(t, y) + w_u u'(t) on the current input
// interval; CVODE reports where g_i crosses zero (falling: a maximum of the signal).
class ExtremaRecorder {
 public:
  using InputAt = std::function<Eigen::VectorXd(double)>;
  ExtremaRecorder(const std::vector<WatchedSignal>& watch, CvodeIntegrator::Rhs rhs, InputAt u_at,
                  const std::vector<StepInput>& inputs, int num_states, int num_inputs)
      : watch_(watch),
        rhs_(std::move(rhs)),
        u_at_(std::move(u_at)),
        inputs_(inputs),
        n_(num_states),
        nu_(num_inputs),
        ydot_(num_states),
        extrema_(watch.size()) {
    for (const auto& w : watch_) {
      if (w.state_weights.size() != n_ ||
          (w.input_weights.size() != 0 && w.input_weights.size() != nu_)) {
        throw std::invalid_argument(
            "a watched signal's weights do not match the model's states and inputs.");
      }
    }
  }
  int size() const { return static_cast<int>(watch_.size()); }
  // Whether a signal depends on the inputs directly (its derivative then jumps at input corners).
  bool HasInputTerms() const {
    for (const auto& w : watch_) {
      if (w.input_weights.size() != 0 && w.input_weights.cwiseAbs().maxCoeff() > 0.0) return true;
    }
    return false;
  }
  // The input slopes of the interval that begins at t (right limit).
  void EnterInterval(double t, double t_next) {
    du_ = InputSlopes(inputs_, 0.5 * (t + t_next), nu_);
  }
  int Derivatives(double t, const Eigen::Ref<const Eigen::VectorXd>& y,
                  Eigen::Ref<Eigen::VectorXd> g) {
    const int flag = rhs_(t, y, ydot_);
    if (flag != 0) return flag;
    for (int i = 0; i < size(); ++i) {
      const auto& w = watch_[static_cast<std::size_t>(i)];
      g[i] = w.state_weights.dot(ydot_) + (w.input_weights.size() ? w.input_weights.dot(du_) : 0.0);
    }
    return 0;
  }
  double Value(int i, double t, const Eigen::VectorXd& y) const {
    const auto& w = watch_[static_cast<std::size_t>(i)];
    return w.state_weights.dot(y) + (w.input_weights.size() ? w.input_weights.dot(u_at_(t)) : 0.0);
  }
  // d value / d p of signal i from the state sensitivities S (empty without them).
  Eigen::RowVectorXd Sensitivity(int i, const Eigen::MatrixXd* S) const {
    if (S == nullptr) return {};
    return watch_[static_cast<std::size_t>(i)].state_weights * *S;
  }
  void Add(int i, double t, const Eigen::VectorXd& y, bool maximum, bool corner,
           const Eigen::MatrixXd* S) {
    extrema_[static_cast<std::size_t>(i)].extrema.push_back(
        {t, Value(i, t, y), maximum, corner, Sensitivity(i, S)});
  }
  void Begin(double t, const Eigen::VectorXd& y, const Eigen::MatrixXd* S) {
    for (int i = 0; i < size(); ++i) {
      extrema_[static_cast<std::size_t>(i)].initial_value = Value(i, t, y);
      extrema_[static_cast<std::size_t>(i)].initial_value_sensitivity = Sensitivity(i, S);
    }
  }
  void End(double t, const Eigen::VectorXd& y, const Eigen::MatrixXd* S) {
    Eigen::VectorXd g(size());
    if (Derivatives(t, y, g) != 0) g.setZero();
    for (int i = 0; i < size(); ++i) {
      auto& e = extrema_[static_cast<std::size_t>(i)];
      e.final_value = Value(i, t, y);
      e.final_value_sensitivity = Sensitivity(i, S);
      e.final_slope = g[i];
      e.t_end_s = t;
    }
  }
  std::vector<SignalExtrema> Take() { return std::move(extrema_); }

 private:
  const std::vector<WatchedSignal>& watch_;
  CvodeIntegrator::Rhs rhs_;
  InputAt u_at_;
  const std::vector<StepInput>& inputs_;
  int n_, nu_;
  Eigen::VectorXd ydot_, du_;
  std::vector<SignalExtrema> extrema_;
};

// Forward sensitivities for Drive: their right-hand side, initial values and tolerances.
struct SensitivityHooks {
  CvodeIntegrator::SensitivityRhs rhs;
  bool error_control = false;
  Eigen::MatrixXd initial;             // n x ns
  Eigen::MatrixXd absolute_tolerance;  // n x ns
};

// Shared driver: integrates `rhs` from y0, samples at the output rate, records via `record` (with
// the state sensitivities when `sens` is given, else nullptr); with watched signals, locates their
// extrema by root finding and restarts the integration at input corners.
template <typename Record>
SimulationResult Drive(CvodeIntegrator::Rhs rhs, const Eigen::VectorXd& y0, const CvodeOptions& cv,
                       const std::vector<StepInput>& inputs, const SimulationOptions& options,
                       ExtremaRecorder::InputAt u_at, int num_inputs, Record record,
                       const SensitivityHooks* sens = nullptr) {
  SimulationResult result;
  const int samples =
      static_cast<int>(std::floor(options.duration_s * options.sample_rate_hz + 1e-9)) + 1;
  const double dt = 1.0 / options.sample_rate_hz;
  result.time_s.reserve(static_cast<std::size_t>(samples));
  std::optional<ExtremaRecorder> watch;
  if (!options.watch.empty()) {
    watch.emplace(options.watch, rhs, std::move(u_at), inputs, static_cast<int>(y0.size()),
                  num_inputs);
  }
  CvodeIntegrator integ(std::move(rhs), 0.0, y0, cv);
  Eigen::MatrixXd S;
  const Eigen::MatrixXd* S_ptr = nullptr;
  if (sens) {
    integ.EnableSensitivities(sens->rhs, sens->initial, sens->absolute_tolerance,
                              sens->error_control);
    S = sens->initial;
    S_ptr = &S;
  }
  // The sensitivities at the time the integrator reached (a root, a corner or a sample).
  auto read_sensitivities = [&] { return !sens || integ.Sensitivities(S); };
  const std::vector<double> corners = Corners(inputs, options.duration_s);
  std::size_t next_corner = 0;
  auto interval_end = [&](double t) {
    return next_corner < corners.size() ? corners[next_corner]
                                        : std::max(t, options.duration_s) + 1.0;
  };
  if (watch) {
    // Without direct input terms the derivatives are continuous across corners: one interval.
    watch->EnterInterval(0.0, interval_end(0.0));
    integ.SetRootFunctions(
        watch->size(), [&](double t, const Eigen::Ref<const Eigen::VectorXd>& y,
                           Eigen::Ref<Eigen::VectorXd> g) { return watch->Derivatives(t, y, g); });
    watch->Begin(0.0, y0, S_ptr);
  }
  // Advances to t_out, recording every root on the way.
  auto advance = [&](double t_out, Eigen::VectorXd& y) {
    while (true) {
      if (!integ.AdvanceTo(t_out, y)) return false;
      if (integ.RootFound().empty()) return read_sensitivities();
      const double tr = integ.TimeReached();
      if (!read_sensitivities()) return false;
      for (int i = 0; i < watch->size(); ++i) {
        const int dir = integ.RootFound()[static_cast<std::size_t>(i)];
        if (dir != 0) watch->Add(i, tr, y, dir < 0, false, S_ptr);
      }
      if (tr >= t_out) return true;
    }
  };
  Eigen::VectorXd y = y0;
  for (int i = 0; i < samples; ++i) {
    const double t = i * dt;
    if (i > 0) {
      // Stop exactly at input corners between the previous sample and this one.
      while (next_corner < corners.size() && corners[next_corner] <= t) {
        const double tc = corners[next_corner];
        if (!integ.SetStopTime(tc) || !advance(tc, y)) {
          result.status = SimulationStatus::kIntegratorFailure;
          result.message = integ.LastError();
          return result;
        }
        ++next_corner;
        if (watch && watch->HasInputTerms()) {
          // The signals' derivatives jump here (u' changes): a jump through zero is an extremum,
          // and the integration restarts so that root finding sees the new interval's derivatives.
          Eigen::VectorXd left(watch->size()), right(watch->size());
          const bool ok_left = watch->Derivatives(tc, y, left) == 0;
          watch->EnterInterval(tc, interval_end(tc));
          const bool ok_right = watch->Derivatives(tc, y, right) == 0;
          for (int k = 0; ok_left && ok_right && k < watch->size(); ++k) {
            const int kind = ExtremumKind(left[k], right[k]);
            if (kind != 0) watch->Add(k, tc, y, kind > 0, true, S_ptr);
          }
          integ.Restart(tc, y);
        }
      }
      if (t > integ.TimeReached() && !advance(t, y)) {
        result.status = SimulationStatus::kIntegratorFailure;
        result.message = integ.LastError();
        break;
      }
    }
    if (!y.allFinite()) {
      result.status = SimulationStatus::kIntegratorFailure;
      result.message =
          fmt::format("the simulation produced a non-finite state at t = {:.3f} s.", t);
      break;
    }
    result.time_s.push_back(t);
    record(result, i, t, y, S_ptr);
    if (!ReportProgress(options.progress, t, options.duration_s)) {
      result.status = SimulationStatus::kCancelled;
      result.message = "cancelled";
      break;
    }
  }
  const Eigen::Index n_rec = static_cast<Eigen::Index>(result.time_s.size());
  result.states.conservativeResize(n_rec, Eigen::NoChange);
  result.outputs.conservativeResize(n_rec, Eigen::NoChange);
  result.inputs.conservativeResize(n_rec, Eigen::NoChange);
  if (watch && result.ok() && n_rec > 0) {
    watch->End(result.time_s.back(), y, S_ptr);
    result.extrema = watch->Take();
  }
  const CvodeStats st = integ.Stats();
  result.steps = st.steps;
  result.rhs_evaluations = st.rhs_evaluations;
  result.sensitivity_rhs_evaluations = st.sensitivity_rhs_evaluations;
  return result;
}

}  // namespace

namespace {

// The seeds of a sensitivity run as jets J whose derivative c is the request's direction
// directions[c]: only the directions integrated are carried (a jet's cost grows with its width).
template <class J>
J Project(const DesignJet& a, const std::vector<int>& directions) {
  J j(a.value(), J::DerType::Zero());
  for (std::size_t c = 0; c < directions.size(); ++c)
    j.derivatives()(static_cast<Eigen::Index>(c)) = a.derivatives()(directions[c]);
  return j;
}

template <class J>
struct JetSeeds {
  DesignParametersT<J> design;
  TrimReferenceT<J> reference;
  JetSeeds(const SensitivityRequest& r) {
    auto project = [&r](const DesignJet& a) { return Project<J>(a, r.directions); };
    design = MapDesignParameters<J>(r.design, project);
    reference = MapReference<J>(r.reference, project);
  }
  // The state as jets whose derivative c is column c of S.
  static StateVectorT<J> State(const Eigen::Ref<const Eigen::VectorXd>& y,
                               const Eigen::Ref<const Eigen::MatrixXd>& S) {
    StateVectorT<J> x;
    for (int k = 0; k < kNumStates; ++k) {
      x[k] = J(y[k], J::DerType::Zero());
      x[k].derivatives().head(S.cols()) = S.row(k).transpose();
    }
    return x;
  }
  // dS/dt = (df/dx) S + df/dp, every column at once.
  void Rhs(const ModelParameters& m, const Eigen::Ref<const Eigen::VectorXd>& y,
           const Eigen::Ref<const Eigen::MatrixXd>& S, const PilotInputs& pilot, double azimuth,
           Eigen::Ref<Eigen::MatrixXd> Sdot) const {
    const StateVectorT<J> f =
        ClosedLoopDerivativesT<J>(m, design, reference, State(y, S), CastPilot<J>(pilot), azimuth);
    for (int k = 0; k < kNumStates; ++k) Sdot.row(k) = f[k].derivatives().head(S.cols()).transpose();
  }
  // d (theta0, theta1c, theta1s, theta_tr) / d p at (y, S).
  Eigen::MatrixXd Controls(const ModelParameters& m, const Eigen::VectorXd& y,
                           const Eigen::MatrixXd& S, const PilotInputs& pilot) const {
    const FcsOutputT<J> f = EvaluateFcsT<J>(m, design, reference, State(y, S), CastPilot<J>(pilot));
    Eigen::MatrixXd du(kNumControls, S.cols());
    du.row(0) = f.controls.theta0.derivatives().head(S.cols()).transpose();
    du.row(1) = f.controls.theta1c.derivatives().head(S.cols()).transpose();
    du.row(2) = f.controls.theta1s.derivatives().head(S.cols()).transpose();
    du.row(3) = f.controls.theta_tr.derivatives().head(S.cols()).transpose();
    return du;
  }
};

// The seeds in the narrowest jet that holds the request's directions.
struct SensitivitySeeds {
  std::optional<JetSeeds<HalfJet>> half;
  std::optional<JetSeeds<DesignJet>> full;
  explicit SensitivitySeeds(const SensitivityRequest& r) {
    if (r.directions.size() <= static_cast<std::size_t>(kHalfDirections))
      half.emplace(r);
    else
      full.emplace(r);
  }
  void Rhs(const ModelParameters& m, const Eigen::Ref<const Eigen::VectorXd>& y,
           const Eigen::Ref<const Eigen::MatrixXd>& S, const PilotInputs& pilot, double azimuth,
           Eigen::Ref<Eigen::MatrixXd> Sdot) const {
    if (half)
      half->Rhs(m, y, S, pilot, azimuth, Sdot);
    else
      full->Rhs(m, y, S, pilot, azimuth, Sdot);
  }
  Eigen::MatrixXd Controls(const ModelParameters& m, const Eigen::VectorXd& y,
                           const Eigen::MatrixXd& S, const PilotInputs& pilot) const {
    return half ? half->Controls(m, y, S, pilot) : full->Controls(m, y, S, pilot);
  }
};

}  // namespace

Eigen::MatrixXd ClosedLoopJacobian(const ModelParameters& m, const TrimReference& ref,
                                   const StateVector& x, const PilotInputs& pilot,
                                   double azimuth_rad) {
  static_assert(kNumStates <= kWideDirections, "a wide jet holds every state");
  StateVectorT<WideJet> xj;
  for (int k = 0; k < kNumStates; ++k) xj[k] = WideJet(x[k], kWideDirections, k);
  const StateVectorT<WideJet> f = ClosedLoopDerivativesT<WideJet>(
      m, CastDesign<WideJet>(m.design), CastReference<WideJet>(ref), xj, CastPilot<WideJet>(pilot),
      azimuth_rad);
  Eigen::MatrixXd J(kNumStates, kNumStates);
  for (int k = 0; k < kNumStates; ++k)
    J.row(k) = f[k].derivatives().head<kNumStates>().transpose();
  return J;
}

SimulationResult SimulateNonlinear(const ModelParameters& m, const TrimResult& trim,
                                   const std::vector<StepInput>& inputs,
                                   const SimulationOptions& options,
                                   const Eigen::MatrixXd* trim_jacobian,
                                   const SensitivityRequest* sensitivities) {
  options.Validate();
  for (const auto& in : inputs) {
    if (in.channel < 0 || in.channel >= kNumPilotInputs || !std::isfinite(in.amplitude) ||
        in.ramp_s < 0) {
      SimulationResult bad;
      bad.status = SimulationStatus::kInvalidInput;
      bad.message =
          "a pilot input has an unknown channel, a non-finite amplitude or a negative ramp time.";
      return bad;
    }
  }
  const TrimReference ref = trim.Reference();
  const double om = m.omega_rad_s, psi0 = options.initial_azimuth_rad;
  auto pilot_at = [&inputs](double t) {
    std::array<double, kNumPilotInputs> u{};
    for (const auto& in : inputs) u[static_cast<std::size_t>(in.channel)] += in.Value(t);
    return PilotInputs{u[0], u[1], u[2], u[3]};
  };
  CvodeIntegrator::Rhs rhs = [&](double t, const Eigen::Ref<const Eigen::VectorXd>& y,
                                 Eigen::Ref<Eigen::VectorXd> ydot) {
    const StateVector x = y;
    ydot = ClosedLoopDerivatives(m, ref, x, pilot_at(t), psi0 + om * t);
    return 0;
  };
  CvodeOptions cv;
  cv.relative_tolerance = options.relative_tolerance;
  cv.absolute_tolerance.resize(kNumStates);
  for (int i = 0; i < kNumStates; ++i) {
    const auto& s = StateTable()[static_cast<std::size_t>(i)];
    cv.absolute_tolerance[i] =
        AbsoluteToleranceFor(s.unit, s.group) * options.absolute_tolerance_scale;
  }
  if (options.exact_jacobian) {
    cv.jacobian = [&](double t, const Eigen::Ref<const Eigen::VectorXd>& y,
                      Eigen::Ref<Eigen::MatrixXd> J) {
      J = ClosedLoopJacobian(m, ref, y, pilot_at(t), psi0 + om * t);
      return 0;
    };
  } else if (options.use_trim_jacobian && trim_jacobian) {
    cv.constant_jacobian = *trim_jacobian;
  }
  std::optional<SensitivityHooks> hooks;
  std::optional<SensitivitySeeds> seeds;
  if (sensitivities) {
    if (sensitivities->directions.empty() ||
        sensitivities->directions.size() > static_cast<std::size_t>(kDesignDirections)) {
      SimulationResult bad;
      bad.status = SimulationStatus::kInvalidInput;
      bad.message = "a sensitivity run needs between 1 and 10 directions.";
      return bad;
    }
    const SensitivityRequest& req = *sensitivities;
    const auto ns = static_cast<Eigen::Index>(req.directions.size());
    hooks.emplace();
    hooks->error_control = req.error_control;
    hooks->initial.resize(kNumStates, ns);
    hooks->absolute_tolerance.resize(kNumStates, ns);
    for (Eigen::Index c = 0; c < ns; ++c) {
      const int dir = req.directions[static_cast<std::size_t>(c)];
      hooks->initial.col(c) = req.initial.col(dir);
      // A sensitivity's error is judged as its state's, per unit of relative change of the
      // parameter (CVODES's own scaling, with |p| from the caller).
      const double scale = req.direction_scales.size() == req.directions.size()
                               ? std::max(std::abs(req.direction_scales[static_cast<std::size_t>(c)]),
                                          1e-12)
                               : 1.0;
      hooks->absolute_tolerance.col(c) = cv.absolute_tolerance / scale;
    }
    seeds.emplace(req);
    hooks->rhs = [&m, &seeds, &pilot_at, om, psi0](
                     double t, const Eigen::Ref<const Eigen::VectorXd>& y,
                     const Eigen::Ref<const Eigen::VectorXd>&,
                     const Eigen::Ref<const Eigen::MatrixXd>& S, Eigen::Ref<Eigen::MatrixXd> Sdot) {
      seeds->Rhs(m, y, S, pilot_at(t), psi0 + om * t, Sdot);
      return 0;
    };
  }
  SimulationResult r;
  const int samples =
      static_cast<int>(std::floor(options.duration_s * options.sample_rate_hz + 1e-9)) + 1;
  try {
    auto record = [&](SimulationResult& res, int i, double t, const Eigen::VectorXd& y,
                      const Eigen::MatrixXd* S) {
      if (i == 0) {
        res.states.resize(samples, kNumStates);
        res.outputs.resize(samples, kNumControls);
        res.inputs.resize(samples, kNumPilotInputs);
      }
      res.states.row(i) = y.transpose();
      const PilotInputs p = pilot_at(t);
      const FcsOutput f = EvaluateFcs(m, ref, y, p);
      res.outputs.row(i) << f.controls.theta0, f.controls.theta1c, f.controls.theta1s,
          f.controls.theta_tr;
      res.inputs.row(i) << p.lateral, p.longitudinal, p.collective, p.pedal;
      if (S != nullptr && seeds) res.output_sensitivities.push_back(seeds->Controls(m, y, *S, p));
    };
    auto u_at = [&](double t) {
      const PilotInputs p = pilot_at(t);
      return Eigen::Vector4d(p.lateral, p.longitudinal, p.collective, p.pedal).eval();
    };
    r = Drive(rhs, trim.state, cv, inputs, options, u_at, kNumPilotInputs, record,
              hooks ? &*hooks : nullptr);
  } catch (const std::runtime_error& e) {
    r.status = SimulationStatus::kIntegratorFailure;
    r.message = e.what();
  }
  return r;
}

SimulationResult SimulateLinear(const LinearModel& model, const std::vector<StepInput>& inputs,
                                const SimulationOptions& options, const Eigen::VectorXd& x0) {
  options.Validate();
  ValidateLinearModel(model);
  const int n = model.NumStates(), nu = model.NumInputs();
  for (const auto& in : inputs) {
    if (in.channel < 0 || in.channel >= nu || !std::isfinite(in.amplitude) || in.ramp_s < 0) {
      SimulationResult bad;
      bad.status = SimulationStatus::kInvalidInput;
      bad.message =
          fmt::format("an input refers to channel {} but the model has {} inputs.", in.channel, nu);
      return bad;
    }
  }
  auto u_at = [&](double t) {
    Eigen::VectorXd u = Eigen::VectorXd::Zero(nu);
    for (const auto& in : inputs) u[in.channel] += in.Value(t);
    return u;
  };
  CvodeIntegrator::Rhs rhs = [&](double t, const Eigen::Ref<const Eigen::VectorXd>& y,
                                 Eigen::Ref<Eigen::VectorXd> ydot) {
    ydot.noalias() = model.A * y + model.B * u_at(t);
    return 0;
  };
  CvodeOptions cv;
  cv.relative_tolerance = options.relative_tolerance;
  cv.absolute_tolerance = Eigen::VectorXd::Constant(n, 1e-9 * options.absolute_tolerance_scale);
  cv.constant_jacobian = model.A;
  const int samples =
      static_cast<int>(std::floor(options.duration_s * options.sample_rate_hz + 1e-9)) + 1;
  const Eigen::VectorXd y0 = x0.size() == n ? x0 : Eigen::VectorXd::Zero(n);
  SimulationResult r;
  try {
    auto record = [&](SimulationResult& res, int i, double t, const Eigen::VectorXd& y,
                      const Eigen::MatrixXd*) {
      if (i == 0) {
        res.states.resize(samples, n);
        res.outputs.resize(samples, model.NumOutputs());
        res.inputs.resize(samples, nu);
      }
      const Eigen::VectorXd u = u_at(t);
      res.states.row(i) = y.transpose();
      res.outputs.row(i) = (model.C * y + model.D * u).transpose();
      res.inputs.row(i) = u.transpose();
    };
    r = Drive(rhs, y0, cv, inputs, options, u_at, nu, record);
  } catch (const std::runtime_error& e) {
    r.status = SimulationStatus::kIntegratorFailure;
    r.message = e.what();
  }
  return r;
}

}  // namespace rotorhq
