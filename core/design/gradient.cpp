#include "core/design/gradient.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <thread>

#include "core/analysis/frequency_response.hpp"
#include "core/analysis/linear_response.hpp"
#include "core/analysis/reduce.hpp"
#include "core/design/design_model.hpp"
#include "core/model/parallel_for.hpp"

namespace rotorhq {

double FiniteDifferenceStep(const Design& d, int i, const GradientOptions& o) {
  const auto k = static_cast<std::size_t>(i);
  const double range = o.bounds.upper[k] - o.bounds.lower[k];
  return std::max(o.relative_step * std::abs(d[i]), o.step_floor_fraction * range);
}

QuicknessLeg ManeuverLeg(int input) {
  if (input == kLateral) return {kLateral, kPhi, kP};
  if (input == kLongitudinal) return {kLongitudinal, kTheta, kQ};
  throw std::invalid_argument("a quickness manoeuvre is lateral (roll) or longitudinal (pitch).");
}

QuicknessLeg LegOf(std::string_view id) {
  static const ConstraintRegistry defaults = DefaultConstraints();
  const ConstraintDefinition* d = defaults.Find(id);
  if (!d || d->gradient != ConstraintGradientPath::kQuickness) {
    throw std::invalid_argument(fmt::format("'{}' is not a quickness constraint.", id));
  }
  return ManeuverLeg(d->axis);
}

// ---------------------------------------------------------------------------------------------------
// PerturbationSet

PerturbationSet::PerturbationSet(const Problem& problem, const Evaluation& baseline,
                                 const GradientOptions& options)
    : problem_(problem), baseline_(baseline), options_(options) {
  if (!baseline.ok())
    throw std::invalid_argument("gradients need a successful baseline evaluation.");
}

PerturbedDesign& PerturbationSet::Slot(int variable, int sign) {
  auto& slot = cache_[{variable, sign}];
  if (!slot) {
    slot = std::make_unique<PerturbedDesign>();
    PerturbedDesign& p = *slot;
    p.variable = variable;
    const double h = FiniteDifferenceStep(baseline_.design, variable, options_);
    p.step = sign * h;
    p.design = baseline_.design;
    p.design[variable] += p.step;
  }
  return *slot;
}

void PerturbationSet::EnsureTrim(PerturbedDesign& p) const {
  if (p.trimmed) return;
  p.trimmed = true;
  const double t0 = ThreadCpuSeconds();
  try {
    p.trim = Trim(BuildModelParameters(problem_.aircraft, p.design), problem_.condition);
  } catch (const std::invalid_argument& e) {
    p.trim.status = TrimStatus::kNonFinite;
    p.trim.message = e.what();
  }
  p.trim_seconds = ThreadCpuSeconds() - t0;
}

void PerturbationSet::EnsureLinearization(PerturbedDesign& p) const {
  if (p.linearization || !p.trim.converged()) return;
  const double t0 = ThreadCpuSeconds();
  p.linearization = Linearize(BuildModelParameters(problem_.aircraft, p.design), p.trim);
  p.linearization_seconds = ThreadCpuSeconds() - t0;
}

PerturbedDesign& PerturbationSet::Get(int variable, int sign, bool need_linearization) {
  PerturbedDesign& p = Slot(variable, sign);
  EnsureTrim(p);
  if (need_linearization) EnsureLinearization(p);
  return p;
}

void PerturbationSet::Prefetch(const std::vector<PerturbationNeed>& needs) {
  if (needs.empty()) return;
  std::vector<PerturbedDesign*> slots;
  for (const PerturbationNeed& n : needs) slots.push_back(&Slot(n.variable, n.sign));
  // One design per task: the tasks share nothing but the problem and the baseline, read-only.
  std::vector<double> cpu(needs.size(), 0.0);
  std::vector<char> on_worker(needs.size(), 0);
  const std::thread::id caller = std::this_thread::get_id();
  ParallelFor(static_cast<int>(needs.size()), 2, [&](int k) {
    const auto kk = static_cast<std::size_t>(k);
    const double t0 = ThreadCpuSeconds();
    PerturbedDesign& p = *slots[kk];
    const PerturbationNeed& n = needs[kk];
    EnsureTrim(p);
    if (n.linearization) EnsureLinearization(p);
    for (int input : n.nonlinear_inputs) NonlinearRun(p, input);
    if (n.full_evaluation) EvaluateFully(p, false);
    cpu[kk] = ThreadCpuSeconds() - t0;
    on_worker[kk] = std::this_thread::get_id() != caller;
  });
  for (std::size_t k = 0; k < needs.size(); ++k) {
    if (on_worker[k]) worker_cpu_seconds_ += cpu[k];
  }
}

const PerturbedDesign::Nonlinear& PerturbationSet::NonlinearRun(PerturbedDesign& p, int input) {
  auto it = p.nonlinear.find(input);
  if (it != p.nonlinear.end()) return it->second;
  PerturbedDesign::Nonlinear r;
  const double t0 = ThreadCpuSeconds();
  if (!p.trim.converged()) {
    r.message = "perturbed trim failed: " + p.trim.message;
  } else {
    const ManeuverSettings& ms = problem_.settings.maneuvers;
    SimulationOptions so = ManeuverSimulationOptions(ms);
    so.watch = QuicknessSignals(input);
    const ModelParameters m = BuildModelParameters(problem_.aircraft, p.design);
    // The baseline closed-loop A is a fine Newton matrix for the perturbed design.
    const SimulationResult sim = SimulateNonlinear(m, p.trim, {ManeuverInput(ms, input)}, so,
                                                   &baseline_.linearization.closed_loop.A);
    if (!sim.ok()) {
      r.message = sim.message;
    } else {
      const int att = input == kLateral ? kPhi : kTheta;
      const hq::QuicknessResult q =
          hq::ComputeQuickness(sim.extrema[0], sim.extrema[1], p.trim.state[att]);
      r.effort = ManeuverControlEffort(sim, p.trim, problem_.settings.objective);
      if (q.quickness_per_s) {
        r.ok = true;
        r.point = {q.delta_min_rad, *q.quickness_per_s};
      } else {
        r.message = "no attitude change in the perturbed manoeuvre";
      }
    }
  }
  r.seconds = ThreadCpuSeconds() - t0;
  return p.nonlinear.emplace(input, r).first->second;
}

const Evaluation& PerturbationSet::FullEvaluation(PerturbedDesign& p) { return EvaluateFully(p, true); }

const Evaluation& PerturbationSet::EvaluateFully(PerturbedDesign& p, bool report) {
  if (!p.evaluation) {
    EvaluateOptions eo;
    // The evaluation's own stages are not the gradient's units: only its cancellation passes.
    if (report) eo.progress = [this](double, double) { return ReportProgress(options_.progress, 0, 0); };
    eo.reference_modes = &baseline_.closed_loop_modes;
    p.evaluation = Evaluate(problem_, p.design, eo);
  }
  return *p.evaluation;
}

double PerturbationSet::LinearEffort(const LinearModel& cl) const {
  // Keep only the swashplate outputs (theta0, theta1c, theta1s follow the 34 states).
  LinearModel m;
  m.A = cl.A;
  m.B = cl.B;
  m.C = cl.C.middleRows(kNumStates, 3);
  m.D = cl.D.middleRows(kNumStates, 3);
  const double dt = options_.low_order_dt_s;
  const DiscreteLinearModel disc = DiscretizeFirstOrderHold(m, dt);
  const ManeuverSettings& ms = problem_.settings.maneuvers;
  double total = 0.0;
  for (int input : {kLateral, kLongitudinal}) {
    const double amp = input == kLateral ? ms.roll_amplitude_rad : ms.pitch_amplitude_rad;
    const Eigen::MatrixXd u =
        RampHoldInput(kNumPilotInputs, input, amp, ms.ramp_s, dt, ms.duration_s);
    const LinearResponse r = SimulateLinearResponse(disc, u);
    total += ControlEffort(r.time_s, r.outputs, problem_.settings.objective);
  }
  return total;
}

double PerturbationSet::BaselineLinearEffort() {
  if (!baseline_linear_effort_)
    baseline_linear_effort_ = LinearEffort(baseline_.linearization.closed_loop);
  return *baseline_linear_effort_;
}

// ---------------------------------------------------------------------------------------------------
// Low-order models

std::vector<int> CondensationStates(GradientMethod method) {
  std::vector<int> keep = {kP, kQ, kPhi, kTheta};
  if (method == GradientMethod::kSs4) return keep;
  for (int i = kPhiCmd; i <= kRCmd; ++i) keep.push_back(i);
  if (method == GradientMethod::kSs10) return keep;
  if (method == GradientMethod::kSs14) {
    for (int i : {kBeta1cDot, kBeta1sDot, kBeta1c, kBeta1s}) keep.push_back(i);
    return keep;
  }
  throw std::invalid_argument("CondensationStates: not a condensation method.");
}

std::pair<LinearModel, std::vector<int>> HeadingFreeModel(const LinearModel& cl) {
  const int n = cl.NumStates();
  if (n != kNumStates)
    throw std::invalid_argument("HeadingFreeModel needs the 34-state closed loop.");
  // z = T x with z(psi_m) = psi_m - psi; then drop psi, whose column in T A T^-1 is zero.
  Eigen::MatrixXd T = Eigen::MatrixXd::Identity(n, n), Ti = Eigen::MatrixXd::Identity(n, n);
  T(kPsiCmd, kPsi) = -1.0;
  Ti(kPsiCmd, kPsi) = 1.0;
  const Eigen::MatrixXd A = T * cl.A * Ti, B = T * cl.B, C = cl.C * Ti;
  std::vector<int> keep;
  for (int i = 0; i < n; ++i) {
    if (i != kPsi) keep.push_back(i);
  }
  LinearModel out;
  const auto m = static_cast<Eigen::Index>(keep.size());
  out.A.resize(m, m);
  out.B.resize(m, B.cols());
  out.C.resize(C.rows(), m);
  for (Eigen::Index r = 0; r < m; ++r) {
    out.B.row(r) = B.row(keep[static_cast<std::size_t>(r)]);
    for (Eigen::Index c = 0; c < m; ++c)
      out.A(r, c) = A(keep[static_cast<std::size_t>(r)], keep[static_cast<std::size_t>(c)]);
  }
  for (Eigen::Index c = 0; c < m; ++c) out.C.col(c) = C.col(keep[static_cast<std::size_t>(c)]);
  out.D = cl.D;
  out.inputs = cl.inputs;
  out.outputs = cl.outputs;
  for (int i : keep) {
    Signal s = cl.states.empty()
                   ? Signal{std::string(StateTable()[static_cast<std::size_t>(i)].name), ""}
                   : cl.states[static_cast<std::size_t>(i)];
    if (i == kPsiCmd) s = {"psi_m-psi", "rad"};
    out.states.push_back(s);
  }
  return {out, keep};
}

LinearModel ReachableFrom(const LinearModel& model, int input, int output) {
  // States reachable from the input in the graph of A (edge j -> i where A(i, j) != 0); the others
  // stay at zero for this input and can be dropped exactly.
  const Eigen::Index n = model.NumStates();
  std::vector<char> reached(static_cast<std::size_t>(n), 0);
  std::vector<Eigen::Index> stack;
  for (Eigen::Index i = 0; i < n; ++i) {
    if (model.B(i, input) != 0.0) {
      reached[static_cast<std::size_t>(i)] = 1;
      stack.push_back(i);
    }
  }
  while (!stack.empty()) {
    const Eigen::Index j = stack.back();
    stack.pop_back();
    for (Eigen::Index i = 0; i < n; ++i) {
      if (!reached[static_cast<std::size_t>(i)] && model.A(i, j) != 0.0) {
        reached[static_cast<std::size_t>(i)] = 1;
        stack.push_back(i);
      }
    }
  }
  std::vector<Eigen::Index> keep;
  for (Eigen::Index i = 0; i < n; ++i) {
    if (reached[static_cast<std::size_t>(i)]) keep.push_back(i);
  }
  const auto m = static_cast<Eigen::Index>(keep.size());
  LinearModel out;
  out.A.resize(m, m);
  out.B.resize(m, 1);
  out.C.resize(1, m);
  out.D = Eigen::MatrixXd::Constant(1, 1, model.D(output, input));
  for (Eigen::Index r = 0; r < m; ++r) {
    out.B(r, 0) = model.B(keep[static_cast<std::size_t>(r)], input);
    out.C(0, r) = model.C(output, keep[static_cast<std::size_t>(r)]);
    for (Eigen::Index c = 0; c < m; ++c)
      out.A(r, c) = model.A(keep[static_cast<std::size_t>(r)], keep[static_cast<std::size_t>(c)]);
  }
  return out;
}

namespace {

hq::ChartPoint PointFromExtrema(const std::vector<SignalExtrema>& e, bool* ok, std::string* msg) {
  const hq::QuicknessResult q = hq::ComputeQuickness(e[0], e[1], 0.0);
  if (!q.quickness_per_s) {
    *ok = false;
    *msg = q.notes.empty() ? "the low-order model does not respond" : q.notes.front();
    return {};
  }
  *ok = true;
  return {q.delta_min_rad, *q.quickness_per_s};
}

}  // namespace

namespace {

// The heading-free model's indices of the closed-loop states `states`.
std::vector<int> HeadingFreeIndices(const std::vector<int>& map, const std::vector<int>& states) {
  std::vector<int> out;
  for (int s : states) {
    for (std::size_t j = 0; j < map.size(); ++j) {
      if (map[j] == s) out.push_back(static_cast<int>(j));
    }
  }
  return out;
}

// The states kept by `method` in the heading-free model: those of Eq. (11), and for ss4 the
// command-model states that only the pilot drives. These are found as the largest set of command
// states whose rows of A involve no state outside the set (the heading error psi_m - psi, driven by
// r, is not one of them).
std::vector<int> KeptStates(const LinearModel& hf, const std::vector<int>& map,
                            GradientMethod method, int* command_states) {
  std::vector<int> keep = HeadingFreeIndices(map, CondensationStates(method));
  *command_states = 0;
  if (method != GradientMethod::kSs4) return keep;
  std::vector<int> cmd =
      HeadingFreeIndices(map, {kPhiCmd, kPCmd, kThetaCmd, kQCmd, kPsiCmd, kRCmd});
  for (bool changed = true; changed;) {
    changed = false;
    for (std::size_t a = 0; a < cmd.size(); ++a) {
      const int i = cmd[a];
      for (Eigen::Index j = 0; j < hf.A.cols(); ++j) {
        if (hf.A(i, j) != 0.0 &&
            std::find(cmd.begin(), cmd.end(), static_cast<int>(j)) == cmd.end()) {
          cmd.erase(cmd.begin() + static_cast<std::ptrdiff_t>(a));
          changed = true;
          break;
        }
      }
      if (changed) break;
    }
  }
  keep.insert(keep.end(), cmd.begin(), cmd.end());
  *command_states = static_cast<int>(cmd.size());
  return keep;
}

}  // namespace

double CondensationSplitRadius(const LinearModel& cl, GradientMethod method,
                               double slow_below_rad_s) {
  const auto [hf, map] = HeadingFreeModel(cl);
  int command_states = 0;
  return SlowModeSplitRadius(hf, KeptStates(hf, map, method, &command_states), slow_below_rad_s);
}

CondensedClosedLoop CondenseClosedLoop(const LinearModel& cl, GradientMethod method,
                                       const std::vector<int>& outputs, double split_radius_rad_s) {
  const auto [hf, map] = HeadingFreeModel(cl);
  CondensedClosedLoop out;
  const std::vector<int> keep = KeptStates(hf, map, method, &out.command_model_states);
  out.aircraft_states = static_cast<int>(keep.size()) - out.command_model_states;
  LinearModel sub = hf;
  sub.C.resize(static_cast<Eigen::Index>(outputs.size()), hf.NumStates());
  sub.D.resize(static_cast<Eigen::Index>(outputs.size()), hf.NumInputs());
  for (std::size_t k = 0; k < outputs.size(); ++k) {
    sub.C.row(static_cast<Eigen::Index>(k)) = hf.C.row(outputs[k]);
    sub.D.row(static_cast<Eigen::Index>(k)) = hf.D.row(outputs[k]);
  }
  sub.outputs.clear();
  out.condensation = CondenseTwoTimeScale(sub, keep, split_radius_rad_s);
  out.model = out.condensation.model;
  const auto& c = out.condensation;
  std::string kept = out.command_model_states > 0
                         ? fmt::format("{} aircraft states + the {}-state command model (exact)",
                                       out.aircraft_states, out.command_model_states)
                         : fmt::format("{} states", out.aircraft_states);
  std::string slow;
  if (!c.slow_eigenvalues.empty()) {
    std::vector<std::string> ev;
    for (const auto& l : c.slow_eigenvalues) {
      if (l.imag() < 0) continue;  // one of each pair
      ev.push_back(l.imag() > 0 ? fmt::format("{:.3g}±{:.3g}j", l.real(), l.imag())
                                : fmt::format("{:.3g}", l.real()));
    }
    slow = fmt::format("; {} slow mode(s) held at trim (|λ| < {:.3g} 1/s: {})",
                       c.slow_eigenvalues.size(), c.split_radius_rad_s, fmt::join(ev, ", "));
  }
  out.description = fmt::format("{} of {} kept{}, {} residualized (Eq. 9)", kept, hf.NumStates(),
                                slow, c.residualized_modes);
  return out;
}

LowOrderModel BuildLowOrderModel(const LinearModel& cl, GradientMethod method,
                                 const QuicknessLeg& leg, const GradientOptions& o,
                                 const LowOrderPoint* baseline,
                                 const std::vector<int>& extra_outputs) {
  LowOrderModel out;
  out.input = leg.input;
  try {
    if (IsTransferFunctionFit(method)) {
      const FrequencyResponseEvaluator ev(ReachableFrom(cl, leg.input, leg.attitude), 0, 0);
      // The fit works on the complex values; no phase-unwrapping refinement is needed.
      PhaseUnwrapOptions unwrap;
      unwrap.refine_above_deg = 0.0;
      const FrequencyResponse fr = ComputeFrequencyResponse(
          ev, LogFrequencyGrid(o.fit.omega_min_rad_s, o.fit.omega_max_rad_s, o.fit_points), unwrap);
      const TransferFunctionForm form =
          method == GradientMethod::kTf3    ? TransferFunctionForm::kThreePoles
          : method == GradientMethod::kTf21 ? TransferFunctionForm::kTwoPolesOneZero
                                            : TransferFunctionForm::kThreePolesOneZero;
      const std::optional<LowOrderTransferFunction> warm =
          baseline ? baseline->transfer_function : std::nullopt;
      const TransferFunctionFitResult fit =
          warm ? FitTransferFunction(fr, *warm, o.fit) : FitTransferFunction(fr, form, o.fit);
      out.fit = FitQuality{fit.status,
                           fit.epsilon,
                           fit.worst_magnitude_error_db,
                           fit.worst_phase_error_deg,
                           fit.worst_in_band_magnitude_error_db,
                           fit.worst_in_band_phase_error_deg,
                           fit.iterations};
      if (!fit.Usable()) {
        out.message = "transfer-function fit failed: " + fit.message;
        return out;
      }
      out.transfer_function = fit.model;
      const auto& tf = fit.model;
      out.description = fmt::format("k {:.4g}, z {:.4g}, p {:.4g}, zeta {:.4g}, wn {:.4g}", tf.gain,
                                    tf.zero_rad_s, tf.pole_rad_s, tf.zeta, tf.omega_n_rad_s);
      out.model = fit.model.ToStateSpace();
      out.input = 0;
    } else {
      // The baseline decides which modes are slow; its perturbed designs reuse the split.
      out.split_radius_rad_s =
          baseline ? baseline->split_radius_rad_s
                   : CondensationSplitRadius(cl, method, o.condensation_slow_below_rad_s);
      std::vector<int> outputs = {leg.attitude, leg.rate};
      outputs.insert(outputs.end(), extra_outputs.begin(), extra_outputs.end());
      const CondensedClosedLoop c = CondenseClosedLoop(cl, method, outputs, out.split_radius_rad_s);
      out.model = c.model;
      out.description = c.description;
    }
    // A low-order model that is unstable (condensing lightly damped states can make it so) has no
    // meaningful manoeuvre response: a reported failure, not a garbage gradient.
    const Eigen::VectorXcd eig = out.model.A.eigenvalues();
    for (Eigen::Index k = 0; k < eig.size(); ++k) {
      if (eig[k].real() > 1e-9 * std::max(1.0, std::abs(eig[k]))) {
        out.message = fmt::format("the {} model is unstable (eigenvalue {:.4g}{:+.4g}j 1/s)",
                                  ToString(method), eig[k].real(), eig[k].imag());
        return out;
      }
    }
  } catch (const std::invalid_argument& e) {
    out.message = e.what();  // what was made so far (the split, a fit) stays in `out`
    return out;
  }
  out.ok = true;
  return out;
}

LowOrderPoint LowOrderChartPoint(const LinearModel& cl, GradientMethod method,
                                 const QuicknessLeg& leg, const Problem& problem,
                                 const GradientOptions& o, const LowOrderPoint* baseline) {
  LowOrderPoint out;
  const ManeuverSettings& ms = problem.settings.maneuvers;
  const double amp = leg.input == kLateral ? ms.roll_amplitude_rad : ms.pitch_amplitude_rad;
  try {
    const LowOrderModel m = BuildLowOrderModel(cl, method, leg, o, baseline);
    out.fit = m.fit;
    out.transfer_function = m.transfer_function;
    out.split_radius_rad_s = m.split_radius_rad_s;
    out.description = m.description;
    out.message = m.message;
    if (!m.ok) return out;
    const auto extrema = ExtremaOfLinearRampResponse(m.model, m.input, amp, ms.ramp_s,
                                                     ms.duration_s, o.low_order_dt_s);
    out.point = PointFromExtrema(extrema, &out.ok, &out.message);
  } catch (const std::invalid_argument& e) {
    out.ok = false;
    out.message = e.what();
  }
  return out;
}

LowOrderAccuracy JudgeLowOrderAccuracy(const hq::ChartPoint& full, const LowOrderPoint& low,
                                       const std::vector<FitQuality>& fits,
                                       const GradientOptions& o) {
  LowOrderAccuracy a;
  a.full_point = full;
  a.low_order_point = low.point;
  a.fit = low.fit;
  auto rel = [](double lo, double fu) { return std::abs(lo - fu) / std::max(std::abs(fu), 1e-12); };
  a.x_relative_error = rel(low.point.x, full.x);
  a.y_relative_error = rel(low.point.y, full.y);
  for (const FitQuality& f : fits) {
    a.worst_fit_magnitude_error_db =
        std::max(a.worst_fit_magnitude_error_db, f.worst_in_band_magnitude_error_db);
    a.worst_fit_phase_error_deg =
        std::max(a.worst_fit_phase_error_deg, f.worst_in_band_phase_error_deg);
  }
  std::vector<std::string> why;
  if (!(a.x_relative_error <= o.max_chart_point_relative_error)) {
    why.push_back(fmt::format("its Δ_min {:.4g} rad is {:.0f} % from the full model's {:.4g} rad",
                              low.point.x, 100 * a.x_relative_error, full.x));
  }
  if (!(a.y_relative_error <= o.max_chart_point_relative_error)) {
    why.push_back(
        fmt::format("its quickness {:.4g} 1/s is {:.0f} % from the full model's {:.4g} 1/s",
                    low.point.y, 100 * a.y_relative_error, full.y));
  }
  if (!why.empty()) {
    why.back() += fmt::format(" (limit {:.0f} %)", 100 * o.max_chart_point_relative_error);
  }
  if (!(a.worst_fit_magnitude_error_db <= o.max_fit_magnitude_error_db)) {
    why.push_back(fmt::format(
        "a fit misses the magnitude by {:.1f} dB in {:.3g}-{:.3g} rad/s (limit {:.3g} dB)",
        a.worst_fit_magnitude_error_db, o.fit.omega_min_rad_s, o.fit.emphasis_max_rad_s,
        o.max_fit_magnitude_error_db));
  }
  if (!(a.worst_fit_phase_error_deg <= o.max_fit_phase_error_deg)) {
    why.push_back(fmt::format(
        "a fit misses the phase by {:.1f} deg in {:.3g}-{:.3g} rad/s (limit {:.3g} deg)",
        a.worst_fit_phase_error_deg, o.fit.omega_min_rad_s, o.fit.emphasis_max_rad_s,
        o.max_fit_phase_error_deg));
  }
  a.ok = why.empty();
  if (!a.ok)
    a.reason = fmt::format("the baseline low-order model fails the accuracy guard: {}",
                           fmt::join(why, "; "));
  return a;
}

// ---------------------------------------------------------------------------------------------------
// Quickness gradients

namespace {

bool IsLowOrder(GradientMethod m) { return !IsFullModelMethod(m); }

}  // namespace

int DifferencedVariables(const GradientOptions& o) {
  return static_cast<int>(std::count(o.skip.begin(), o.skip.end(), false));
}

int ForwardSign(const PerturbationSet& set, int i) {
  const auto& o = set.options();
  const double h = FiniteDifferenceStep(set.baseline().design, i, o);
  return set.baseline().design[i] + h > o.bounds.upper[static_cast<std::size_t>(i)] ? -1 : +1;
}

QuicknessGradient QuicknessConstraintGradient(PerturbationSet& set, std::string_view id,
                                              GradientMethod method) {
  const ConstraintDefinition* d = set.problem().constraints.Find(id);
  if (!d || d->gradient != ConstraintGradientPath::kQuickness) {
    throw std::invalid_argument(
        fmt::format("'{}' is not a quickness constraint of the problem.", id));
  }
  const QuicknessLeg leg = ManeuverLeg(d->axis);
  const Evaluation& base = set.baseline();
  const ChartEvaluation& ce = base.*(d->chart_evaluation);
  QuicknessGradient g;
  g.method = method;
  g.constraint = d->id;
  if (!ce.defined) {
    g.message = "the baseline quickness is undefined: " + ce.note;
    return g;
  }
  g.g = ce.distance.g;
  g.point = ce.point;
  g.geometry = ce.distance;
  const GradientOptions& o = set.options();

  LowOrderPoint low_base;
  if (IsLowOrder(method)) {
    const double t0 = ThreadCpuSeconds();
    low_base =
        LowOrderChartPoint(base.linearization.closed_loop, method, leg, set.problem(), o, nullptr);
    g.baseline_seconds = ThreadCpuSeconds() - t0;
    g.baseline_fit = low_base.fit;
    g.low_order_description = low_base.description;
    if (!low_base.ok) {
      g.message = "baseline low-order model: " + low_base.message;
      g.low_order_failed = true;
      return g;
    }
    g.low_order_point = low_base.point;
    // The guard on the chart point first: a model that misses the baseline response is not worth
    // differencing. The full model's point is the baseline evaluation's, already computed.
    std::vector<FitQuality> fits;
    if (low_base.fit) fits.push_back(*low_base.fit);
    g.accuracy = JudgeLowOrderAccuracy(g.point, low_base, fits, o);
    if (!g.accuracy->ok) {
      g.message = g.accuracy->reason;
      g.low_order_failed = true;
      return g;
    }
  }

  if (method == GradientMethod::kExact) return ExactQuicknessGradient(set, leg, std::move(g));

  const int to_difference = DifferencedVariables(o);
  int differenced = 0;
  for (int i = 0; i < kNumDesignVariables; ++i) {
    if (o.skip[static_cast<std::size_t>(i)]) continue;
    if (!ReportProgress(o.progress, differenced++, to_difference)) {
      g.message = "cancelled";
      return g;
    }
    GradientComponent c;
    c.variable = i;
    if (method == GradientMethod::kFull || method == GradientMethod::kFullCentral) {
      const bool central = method == GradientMethod::kFullCentral;
      PerturbedDesign& plus = set.Get(i, central ? +1 : ForwardSign(set, i), false);
      const auto& rp = set.NonlinearRun(plus, leg.input);
      c.method_seconds = plus.trim_seconds + rp.seconds;
      c.step = plus.step;
      if (!rp.ok) {
        c.note = rp.message;
      } else if (central) {
        PerturbedDesign& minus = set.Get(i, -1, false);
        const auto& rm = set.NonlinearRun(minus, leg.input);
        c.method_seconds += minus.trim_seconds + rm.seconds;
        if (!rm.ok) {
          c.note = rm.message;
        } else {
          c.dx = (rp.point.x - rm.point.x) / (plus.step - minus.step);
          c.dy = (rp.point.y - rm.point.y) / (plus.step - minus.step);
          c.ok = true;
        }
      } else {
        c.dx = (rp.point.x - g.point.x) / plus.step;
        c.dy = (rp.point.y - g.point.y) / plus.step;
        c.ok = true;
      }
    } else {
      PerturbedDesign& p = set.Get(i, ForwardSign(set, i), true);
      c.step = p.step;
      c.linearization_seconds = p.trim_seconds + p.linearization_seconds;
      if (!p.linearization) {
        c.note = "perturbed trim failed: " + p.trim.message;
      } else {
        const double t0 = ThreadCpuSeconds();
        const LowOrderPoint lp = LowOrderChartPoint(p.linearization->closed_loop, method, leg,
                                                    set.problem(), o, &low_base);
        c.method_seconds = ThreadCpuSeconds() - t0;
        c.fit = lp.fit;
        if (!lp.ok) {
          c.note = lp.message;
        } else {
          c.dx = (lp.point.x - low_base.point.x) / p.step;
          c.dy = (lp.point.y - low_base.point.y) / p.step;
          c.ok = true;
        }
      }
    }
    if (c.ok) c.value = g.geometry.dg_dx * c.dx + g.geometry.dg_dy * c.dy;
    g.components.push_back(c);
  }
  g.ok = true;
  for (const auto& c : g.components) {
    if (!c.ok) {
      g.ok = false;
      g.low_order_failed = IsLowOrder(method);
      g.message = fmt::format("component {} failed: {}",
                              DesignTable()[static_cast<std::size_t>(c.variable)].name, c.note);
      break;
    }
  }
  if (g.ok && g.accuracy && low_base.fit) {
    // The perturbed fits are judged as the baseline's: a poor one would make its component garbage.
    std::vector<FitQuality> fits = {*low_base.fit};
    for (const auto& c : g.components) {
      if (c.fit) fits.push_back(*c.fit);
    }
    g.accuracy = JudgeLowOrderAccuracy(g.point, low_base, fits, o);
    if (!g.accuracy->ok) {
      g.ok = false;
      g.low_order_failed = true;
      g.message = g.accuracy->reason;
    }
  }
  return g;
}

}  // namespace rotorhq
