#include "core/design/problem.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <functional>
#include <future>
#include <numbers>
#include <stdexcept>
#include <utility>

#include "core/analysis/frequency_response.hpp"
#include "core/design/design_model.hpp"
#include "core/model/parallel_for.hpp"
#include "core/model/units.hpp"

namespace rotorhq {

void ManeuverSettings::Validate() const {
  auto bad = [](const char* what) { throw std::invalid_argument(what); };
  if (!(std::abs(roll_amplitude_rad) > 1e-4 && std::abs(roll_amplitude_rad) < 1.05))
    bad("roll manoeuvre amplitude must be between 0.006 and 60 deg in size.");
  if (!(std::abs(pitch_amplitude_rad) > 1e-4 && std::abs(pitch_amplitude_rad) < 0.8))
    bad("pitch manoeuvre amplitude must be between 0.006 and 45 deg in size.");
  if (!(ramp_s >= 0.0 && ramp_s < 2.0)) bad("manoeuvre ramp time must be in [0, 2) s.");
  if (!(duration_s >= 1.0 && duration_s <= 30.0))
    bad("manoeuvre duration must be between 1 and 30 s.");
  if (!(sample_rate_hz >= 20.0 && sample_rate_hz <= 2000.0))
    bad("manoeuvre sample rate must be between 20 and 2000 Hz.");
  if (!(relative_tolerance >= 1e-12 && relative_tolerance <= 1e-4))
    bad("manoeuvre relative tolerance must be between 1e-12 and 1e-4.");
  if (!(std::abs(yaw_rate_command_rad_s) > 1e-4 && std::abs(yaw_rate_command_rad_s) <= 3.15))
    bad("yaw pulse rate command must be between 0.006 and 180 deg/s in size.");
  if (!(yaw_pulse_s > 0.0 && yaw_pulse_s < duration_s))
    bad("yaw pulse duration must be positive and shorter than the manoeuvre.");
  if (!(std::abs(collective_step_rad) > 1e-5 && std::abs(collective_step_rad) <= 0.09))
    bad("collective step must be between 0.0006 and 5 deg in size.");
}

void ObjectiveSettings::Validate() const {
  if (!(rate_time_constant_s >= 0.0 && rate_time_constant_s <= 10.0)) {
    throw std::invalid_argument("objective rate time constant must be in [0, 10] s.");
  }
}

std::optional<ChartMismatch> FindChartMismatch(const ConstraintRegistry& constraints,
                                               const ConstraintSettings& settings,
                                               const hq::ChartSet& charts,
                                               std::string_view spec_name) {
  for (const ConstraintDefinition& d : constraints) {
    if (!d.chart_setting) continue;
    const std::string id = ChartIdOf(d, settings);
    const hq::Chart* chart = charts.Find(id);
    const std::string setting(d.chart_setting_key);
    if (!chart) {
      std::string known;
      for (const auto& c : charts.charts()) known += (known.empty() ? "" : ", ") + c.id;
      return ChartMismatch{
          setting, fmt::format("chart \"{}\" is not in {} (it has: {})", id, spec_name, known)};
    }
    const bool quickness = d.kind == ConstraintKind::kQuickness;
    if (!quickness && d.kind != ConstraintKind::kBandwidth) continue;
    const hq::ChartKind kind = quickness ? hq::ChartKind::kQuickness : hq::ChartKind::kBandwidth;
    const hq::Axis axis = d.axis == kLongitudinal ? hq::Axis::kPitch
                          : d.axis == kPedal      ? hq::Axis::kYaw
                                                  : hq::Axis::kRoll;
    if (chart->axis != axis || chart->kind != kind) {
      return ChartMismatch{
          setting,
          fmt::format("chart \"{}\" is a {} {} chart; the {} constraint needs a {} {} chart", id,
                      hq::ToString(chart->axis), hq::ToString(chart->kind), d.id,
                      hq::ToString(axis), hq::ToString(kind))};
    }
  }
  return std::nullopt;
}

Problem MakeProblem(const Aircraft& aircraft, const ProblemSettings& settings, hq::ChartSet charts,
                    std::string_view spec_name, ConstraintRegistry constraints) {
  settings.maneuvers.Validate();
  settings.objective.Validate();
  settings.constraints.Validate();
  if (const auto mismatch =
          FindChartMismatch(constraints, settings.constraints, charts, spec_name)) {
    throw std::invalid_argument(
        fmt::format("problem.constraints.{}: {}.", mismatch->setting, mismatch->problem));
  }
  if (const auto unknown = FindUnknownClass(constraints, settings.constraints)) {
    throw std::invalid_argument(fmt::format(
        "problem.constraints.classes: \"{}\" is not a constraint of the problem.", *unknown));
  }
  if (const auto unknown = FindUnknownOff(constraints, settings.constraints)) {
    throw std::invalid_argument(fmt::format(
        "problem.constraints.off: \"{}\" is not a constraint of the problem.", *unknown));
  }
  Problem p;
  p.aircraft = aircraft;
  p.settings = settings;
  p.charts = std::move(charts);
  p.constraints = std::move(constraints);
  return p;
}

std::array<hq::AttitudeHoldResult, 2> AttitudeHolds(const LinearModel& closed_loop) {
  return {hq::CheckAttitudeHold(closed_loop, kLateral, kPhi, kPhiCmd),
          hq::CheckAttitudeHold(closed_loop, kLongitudinal, kTheta, kThetaCmd)};
}

std::string_view ToString(EvaluationStatus status) {
  switch (status) {
    case EvaluationStatus::kOk:
      return "ok";
    case EvaluationStatus::kTrimFailed:
      return "trim failed";
    case EvaluationStatus::kSimulationFailed:
      return "simulation failed";
    case EvaluationStatus::kCancelled:
      return "cancelled";
  }
  return "?";
}

StepInput ManeuverInput(const ManeuverSettings& s, int axis) {
  return StepInput{axis, axis == kLateral ? s.roll_amplitude_rad : s.pitch_amplitude_rad, 0.0,
                   s.ramp_s};
}

std::vector<WatchedSignal> QuicknessSignals(int axis) {
  const int attitude = axis == kLateral ? kPhi : axis == kPedal ? kPsi : kTheta;
  const int rate = axis == kLateral ? kP : axis == kPedal ? kR : kQ;
  return {WatchedSignal::State(attitude, kNumStates), WatchedSignal::State(rate, kNumStates)};
}

std::vector<StepInput> QuicknessManeuverInputs(const ManeuverSettings& s, int axis) {
  if (axis == kPedal) return YawPulseInputs(s);
  return {ManeuverInput(s, axis)};
}

SimulationOptions ManeuverSimulationOptions(const ManeuverSettings& s) {
  SimulationOptions so;
  so.duration_s = s.duration_s;
  so.sample_rate_hz = s.sample_rate_hz;
  so.relative_tolerance = s.relative_tolerance;
  // The absolute tolerances follow the relative one (scale 1 at the default 1e-8), so that a tighter
  // tolerance tightens both: with the absolute ones fixed, a finite difference of two runs is
  // limited by them (about 3e-4 relative on the roll quickness gradient's k_p component).
  so.absolute_tolerance_scale = s.relative_tolerance / 1e-8;
  return so;
}

double ManeuverControlEffort(const SimulationResult& sim, const TrimResult& trim,
                             const ObjectiveSettings& s) {
  Eigen::MatrixXd swash = sim.outputs.leftCols(3);
  swash.col(0).array() -= trim.controls.theta0;
  swash.col(1).array() -= trim.controls.theta1c;
  swash.col(2).array() -= trim.controls.theta1s;
  return ControlEffort(sim.time_s, swash, s);
}

template <class S>
S ControlEffortT(const std::vector<double>& t, const Eigen::Matrix<S, Eigen::Dynamic, Eigen::Dynamic>& u,
                 const ObjectiveSettings& s) {
  const Eigen::Index n = u.rows();
  if (n < 2 || static_cast<Eigen::Index>(t.size()) != n) return S(0.0);
  const double tau2 = s.rate_time_constant_s * s.rate_time_constant_s;
  auto integrand = [&](Eigen::Index i) {
    const Eigen::Index a = std::max<Eigen::Index>(i - 1, 0),
                       b = std::min<Eigen::Index>(i + 1, n - 1);
    const double dt = t[static_cast<std::size_t>(b)] - t[static_cast<std::size_t>(a)];
    S sum = S(0.0);
    for (Eigen::Index c = 0; c < u.cols(); ++c) {
      const S d = u(i, c) * kRadToDeg;
      const S r = (u(b, c) - u(a, c)) * kRadToDeg / dt;
      sum += d * d + tau2 * r * r;
    }
    return sum;
  };
  S j = S(0.0);
  S prev = integrand(0);
  for (Eigen::Index i = 1; i < n; ++i) {
    const S cur = integrand(i);
    j += 0.5 * (prev + cur) * (t[static_cast<std::size_t>(i)] - t[static_cast<std::size_t>(i - 1)]);
    prev = cur;
  }
  return j;
}

template DesignJet ControlEffortT(const std::vector<double>&,
                                  const Eigen::Matrix<DesignJet, Eigen::Dynamic, Eigen::Dynamic>&,
                                  const ObjectiveSettings&);

double ControlEffort(const std::vector<double>& t, const Eigen::MatrixXd& u,
                     const ObjectiveSettings& s) {
  return ControlEffortT<double>(t, u, s);
}

ChartEvaluation PlaceOnChart(const hq::Chart& chart, hq::ChartPoint point) {
  ChartEvaluation e;
  e.chart_id = chart.id;
  e.point = point;
  e.level = hq::Level(chart, point);
  e.distance = hq::SignedDistance(chart, point, hq::BoundaryId::kLevel1);
  e.defined = true;
  return e;
}

std::string UnknownConstraintsText(const Evaluation& ev) {
  std::string text;
  for (const ConstraintValue& c : ev.constraints) {
    if (c.known || !c.enforced) continue;
    if (!text.empty()) text += "; ";
    text += c.name + " " + c.detail;
  }
  return text;
}

std::vector<StepInput> YawPulseInputs(const ManeuverSettings& s) {
  return {StepInput{kPedal, s.yaw_rate_command_rad_s, 0.0, s.ramp_s},
          StepInput{kPedal, -s.yaw_rate_command_rad_s, s.yaw_pulse_s, s.ramp_s}};
}

hq::BandwidthResult YawBandwidth(const LinearModel& closed_loop) {
  return ComputeBandwidth(closed_loop, BandwidthLegOf(kPedal));
}

BandwidthLeg BandwidthLegOf(int axis) {
  using hq::ResponseType;
  switch (axis) {
    case kLateral:
      return {kLateral, kPhi, ResponseType::kAttitudeCommand, &Evaluation::roll_bandwidth};
    case kLongitudinal:
      return {kLongitudinal, kTheta, ResponseType::kAttitudeCommand, &Evaluation::pitch_bandwidth};
    case kPedal:
      return {kPedal, kPsi, ResponseType::kRate, &Evaluation::yaw_bandwidth};
    default:
      throw std::invalid_argument(fmt::format("axis {} has no bandwidth chart.", axis));
  }
}

hq::BandwidthResult ComputeBandwidth(const LinearModel& closed_loop, const BandwidthLeg& leg) {
  return hq::ComputeBandwidth(FrequencyResponseEvaluator(closed_loop, leg.input, leg.output),
                              leg.type);
}

std::vector<double> HeightRate(const SimulationResult& sim, const TrimResult& trim) {
  auto hdot = [](const auto& x) {
    const double u = x[kU], v = x[kV], w = x[kW], phi = x[kPhi], theta = x[kTheta];
    // Up is minus the inertial z (down) velocity of the body velocities.
    return u * std::sin(theta) - v * std::sin(phi) * std::cos(theta) -
           w * std::cos(phi) * std::cos(theta);
  };
  const double trim_hdot = hdot(trim.state);
  std::vector<double> out(static_cast<std::size_t>(sim.states.rows()));
  for (Eigen::Index i = 0; i < sim.states.rows(); ++i)
    out[static_cast<std::size_t>(i)] = hdot(sim.states.row(i)) - trim_hdot;
  return out;
}

hq::CouplingResult ManeuverCoupling(const SimulationResult& sim, const TrimResult& trim,
                                    int on_axis_state, int off_axis_state) {
  hq::CouplingOptions o;
  if (sim.time_s.empty() || sim.time_s.back() < o.window_s - 1e-6) {
    hq::CouplingResult r;
    r.message = fmt::format("the manoeuvre lasts {:.2f} s; coupling needs {:g} s",
                            sim.time_s.empty() ? 0.0 : sim.time_s.back(), o.window_s);
    return r;
  }
  o.window_s = std::min(o.window_s, sim.time_s.back());
  std::vector<double> on = sim.StateColumn(on_axis_state), off = sim.StateColumn(off_axis_state);
  for (double& x : on) x -= trim.state[on_axis_state];
  for (double& x : off) x -= trim.state[off_axis_state];
  return hq::ComputeCoupling(sim.time_s, on, off, o);
}

ChartEvaluation BandwidthChartPoint(const hq::Chart& chart, const hq::BandwidthResult& bw) {
  if (!bw.omega_bw_rad_s) {
    ChartEvaluation e;
    e.chart_id = chart.id;
    e.defined = false;
    e.note = bw.notes.empty() ? "bandwidth undefined" : bw.notes.front();
    return e;
  }
  double tau = 0.0;
  std::string note;
  if (bw.tau_p_s) {
    tau = *bw.tau_p_s;
  } else {
    note = "no -180 deg crossing below 100 rad/s: phase delay taken as 0";
  }
  ChartEvaluation e = PlaceOnChart(chart, {*bw.omega_bw_rad_s, tau});
  e.note = note;
  return e;
}

ObjectivePhase ObjectivePhaseOf(const Evaluation& ev) {
  return !ev.feasible     ? ObjectivePhase::kFeasibility
         : !ev.soft_met() ? ObjectivePhase::kSoft
                          : ObjectivePhase::kObjective;
}

std::string_view ToString(ObjectivePhase phase) {
  static constexpr std::array<std::string_view, 3> kNames = {"feasibility", "soft", "objective"};
  const auto i = static_cast<std::size_t>(phase);
  return i < kNames.size() ? kNames[i] : "?";
}

double Evaluation::objective() const { return objective(ObjectivePhaseOf(*this)); }

double Evaluation::objective(ObjectivePhase phase) const {
  switch (phase) {
    case ObjectivePhase::kFeasibility:
      return violation;
    case ObjectivePhase::kSoft:
      return soft_violation;
    case ObjectivePhase::kObjective:
      return goal();
  }
  return violation;
}

void SumConstraints(Evaluation& ev, const ConstraintSettings& settings) {
  ev.violation = 0.0;
  ev.soft_violation = 0.0;
  ev.objective_terms = 0.0;
  ev.unknown_constraints = 0;
  ev.unknown_soft = 0;
  ev.feasible = true;
  for (const auto& c : ev.constraints) {
    if (!c.on) continue;
    switch (c.cls) {
      case ConstraintClass::kHard:
        if (!c.known) {
          ++ev.unknown_constraints;
          ev.feasible = false;
        } else if (c.value > 0.0) {
          ev.violation += c.value;
          ev.feasible = false;
        }
        break;
      case ConstraintClass::kSoft:
        if (!c.known) {
          ++ev.unknown_soft;
        } else {
          ev.soft_violation += std::max(c.value, 0.0);
        }
        break;
      case ConstraintClass::kObjective:
        if (c.known) ev.objective_terms += settings.objective_weight * c.value;
        break;
      case ConstraintClass::kCheckOnly:
        break;  // shown, not counted
    }
  }
}

ConstraintValue EvaluateConstraint(const ConstraintDefinition& d, const Problem& problem,
                                   const Evaluation& stages) {
  const ConstraintSettings& cs = problem.settings.constraints;
  ConstraintValue c;
  if (IsOn(d, cs)) {
    c = d.evaluate(problem, stages);
  } else {
    c.known = false;
    c.on = false;
    c.detail = "switched off: not evaluated";
  }
  c.name = d.id;
  c.kind = d.kind;
  if (c.known && !(std::isfinite(c.value) && std::isfinite(c.margin_unit))) {
    c.detail = fmt::format("unknown: the value is not a finite number ({}){}", c.value,
                           c.detail.empty() ? "" : "; " + c.detail);
    c.known = false;
    c.value = 0.0;
  }
  // The design margin moves the Level 1 boundary: `value` is g to the moved boundary.
  c.boundary_value = c.value;
  c.value += cs.design_margin * c.margin_unit;
  if (cs.design_margin > 0.0 && !c.margin_note.empty()) c.detail += "; " + c.margin_note;
  c.feasible = c.known && c.value <= 0.0;
  c.cls = ClassOf(d, cs);
  c.enforced = c.on && c.cls == ConstraintClass::kHard;
  return c;
}

namespace {

// How a manoeuvre of an evaluation ended.
struct LegOutcome {
  SimulationStatus status = SimulationStatus::kOk;
  std::string message;  ///< one sentence, naming the manoeuvre, when status != kOk
};

// One manoeuvre of an evaluation: `run` simulates it (calling the given progress with the
// manoeuvre's time and duration) and reads its results into the evaluation, `clear` takes them back
// out (a manoeuvre after a failed one counts as not simulated, as when they run one after another).
// `before` and `share`: its stages of the evaluation's progress.
struct Leg {
  Leg(double before_stages, double share_of_stages)
      : before(before_stages), share(share_of_stages) {}
  double before, share;
  std::function<LegOutcome(const Progress&)> run;
  std::function<void()> clear;
};

std::vector<Leg> ManeuverLegs(const Problem& problem, const ModelParameters& m, Evaluation& ev) {
  const ProblemSettings& s = problem.settings;
  auto simulate = [&m, &ev](const std::vector<StepInput>& inputs, SimulationOptions o,
                            const Progress& progress, std::string_view what,
                            SimulationResult& out) {
    o.progress = progress;
    out = SimulateNonlinear(m, ev.trim, inputs, o, &ev.linearization.closed_loop.A);
    LegOutcome r;
    r.status = out.status;
    if (!out.ok()) r.message = fmt::format("{}: {}", what, out.message);
    return r;
  };
  // Roll and pitch: the quickness manoeuvres (stages 3 and 4).
  auto quickness_leg = [&, simulate](int axis, int attitude, ManeuverEvaluation& out,
                                     ChartEvaluation& chart_out, const hq::Chart& chart) {
    Leg leg(axis == kLateral ? 2 : 3, 1);
    leg.run = [&, simulate, axis, attitude](const Progress& progress) {
      SimulationOptions o = ManeuverSimulationOptions(s.maneuvers);
      o.watch = QuicknessSignals(axis);
      LegOutcome r =
          simulate({ManeuverInput(s.maneuvers, axis)}, o, progress,
                   axis == kLateral ? "roll manoeuvre" : "pitch manoeuvre", out.simulation);
      if (r.status != SimulationStatus::kOk) return r;
      const SimulationResult& sim = out.simulation;
      out.quickness = hq::ComputeQuickness(sim.extrema[0], sim.extrema[1], ev.trim.state[attitude]);
      out.control_effort = ManeuverControlEffort(sim, ev.trim, s.objective);
      const auto& q = out.quickness;
      if (q.quickness_per_s) {
        chart_out = PlaceOnChart(chart, {q.delta_min_rad, *q.quickness_per_s});
      } else {
        chart_out = ChartEvaluation{};
        chart_out.chart_id = chart.id;
        chart_out.defined = false;
        chart_out.note = q.notes.empty() ? "no attitude change" : q.notes.front();
      }
      return r;
    };
    leg.clear = [&out, &chart_out] {
      out = ManeuverEvaluation{};
      chart_out = ChartEvaluation{};
    };
    return leg;
  };
  std::vector<Leg> legs;
  legs.push_back(quickness_leg(kLateral, kPhi, ev.roll, ev.roll_quickness,
                               problem.charts.Get(s.constraints.roll_quickness_chart)));
  legs.push_back(quickness_leg(kLongitudinal, kTheta, ev.pitch, ev.pitch_quickness,
                               problem.charts.Get(s.constraints.pitch_quickness_chart)));

  // Stage 5: the manoeuvres only some criteria read (the pedal pulse, the collective step).
  unsigned extra = 0;
  for (const ConstraintDefinition& d : problem.constraints) {
    if (IsOn(d, s.constraints)) extra |= d.manoeuvres;  // a switched-off criterion needs none
  }
  if (extra & kYawPulse) {
    Leg leg(4.0, 0.5);
    leg.run = [&, simulate](const Progress& progress) {
      SimulationOptions o = ManeuverSimulationOptions(s.maneuvers);
      o.watch = QuicknessSignals(kPedal);
      LegOutcome r =
          simulate(YawPulseInputs(s.maneuvers), o, progress, "yaw pedal pulse", ev.yaw.simulation);
      if (r.status != SimulationStatus::kOk) return r;
      const SimulationResult& sim = ev.yaw.simulation;
      ev.yaw.quickness = hq::ComputeQuickness(sim.extrema[0], sim.extrema[1], ev.trim.state[kPsi]);
      if (const hq::Chart* chart = problem.charts.Find(s.constraints.yaw_quickness_chart)) {
        const auto& q = ev.yaw.quickness;
        if (q.quickness_per_s) {
          ev.yaw_quickness = PlaceOnChart(*chart, {q.delta_min_rad, *q.quickness_per_s});
        } else {
          ev.yaw_quickness.chart_id = chart->id;
          ev.yaw_quickness.note = q.notes.empty() ? "no heading change" : q.notes.front();
        }
      }
      return r;
    };
    leg.clear = [&ev] {
      ev.yaw = ManeuverEvaluation{};
      ev.yaw_quickness = ChartEvaluation{};
    };
    legs.push_back(std::move(leg));
  }
  if (extra & kCollectiveStep) {
    Leg leg(4.5, 0.5);
    leg.run = [&, simulate](const Progress& progress) {
      SimulationOptions o = ManeuverSimulationOptions(s.maneuvers);
      o.duration_s = hq::HeaveFitOptions{}.fit_end_s;
      LegOutcome r = simulate({StepInput{kCollective, s.maneuvers.collective_step_rad, 0.0, 0.0}},
                              o, progress, "collective step", ev.heave_simulation);
      if (r.status != SimulationStatus::kOk) return r;
      try {
        hq::HeaveFitOptions fo;
        fo.delay_at_least_zero = true;
        ev.heave = hq::FitHeightResponse(ev.heave_simulation.time_s,
                                         HeightRate(ev.heave_simulation, ev.trim),
                                         s.maneuvers.collective_step_rad, fo);
      } catch (const std::invalid_argument& e) {
        ev.heave = {};
        ev.heave.status = hq::HeaveFitStatus::kInvalidData;
        ev.heave.message = e.what();
      }
      return r;
    };
    leg.clear = [&ev] {
      ev.heave_simulation = SimulationResult{};
      ev.heave = hq::HeaveFit{};
    };
    legs.push_back(std::move(leg));
  }
  return legs;
}

// Runs the evaluation's manoeuvres and reads their results into `ev`: one after another on the
// caller's thread, or, with options.threads >= 2, the 1st and 3rd on it and the 2nd and 4th on a
// second thread (each manoeuvre depends only on the trim and the linearization, so the results are
// the same bits). Progress is reported, and a cancellation noticed, on the caller's thread only.
// The first manoeuvre, in order, that failed or was cancelled gives the status, and the ones after
// it count as not simulated, as when they run one after another. False when the evaluation stops
// there.
bool RunManeuvers(const Problem& problem, const ModelParameters& m, const EvaluateOptions& options,
                  Evaluation& ev) {
  std::vector<Leg> legs = ManeuverLegs(problem, m, ev);
  std::vector<LegOutcome> outcomes(legs.size());
  std::vector<char> ran(legs.size(), 0);  // not vector<bool>: written from two threads
  auto stage_progress = [&options](const Leg& leg) -> Progress {
    return [&options, before = leg.before, share = leg.share](double t_s, double duration_s) {
      return ReportProgress(options.progress,
                            before + share * (duration_s > 0 ? t_s / duration_s : 0.0),
                            kEvaluationStages);
    };
  };
  if (options.threads <= 1 || legs.size() < 2) {
    for (std::size_t i = 0; i < legs.size(); ++i) {
      outcomes[i] = legs[i].run(stage_progress(legs[i]));
      ran[i] = 1;
      if (outcomes[i].status != SimulationStatus::kOk) break;
    }
  } else {
    // The second thread only asks whether to stop: a cancellation the caller's thread noticed.
    std::atomic<bool> stop{false};
    const Progress until_stopped = [&stop](double, double) { return !stop.load(); };
    std::future<void> second = std::async(std::launch::async, [&] {
      const double c0 = ThreadCpuSeconds();
      for (std::size_t i = 1; i < legs.size() && !stop.load(); i += 2) {
        outcomes[i] = legs[i].run(until_stopped);
        ran[i] = 1;
        if (outcomes[i].status != SimulationStatus::kOk) break;
      }
      ev.worker_cpu_seconds = ThreadCpuSeconds() - c0;  // read after second.get()
    });
    try {
      double done = 2.0;
      for (std::size_t i = 0; i < legs.size(); i += 2) {
        outcomes[i] = legs[i].run(stage_progress(legs[i]));
        ran[i] = 1;
        done = legs[i].before + legs[i].share;
        // (This thread reads only its own outcomes: the second thread writes the others.)
        if (outcomes[i].status == SimulationStatus::kCancelled) stop = true;
        if (outcomes[i].status != SimulationStatus::kOk) break;
      }
      // The caller's share is done: keep noticing a cancellation while the second thread works.
      while (second.wait_for(std::chrono::milliseconds(10)) != std::future_status::ready) {
        if (!ReportProgress(options.progress, done, kEvaluationStages)) stop = true;
      }
    } catch (...) {
      stop = true;
      second.wait();
      throw;
    }
    second.get();  // rethrows what the second thread threw
  }
  auto couplings = [&ev] {
    ev.pitch_due_to_roll = ManeuverCoupling(ev.roll.simulation, ev.trim, kPhi, kTheta);
    ev.roll_due_to_pitch = ManeuverCoupling(ev.pitch.simulation, ev.trim, kTheta, kPhi);
  };
  for (std::size_t i = 0; i < legs.size(); ++i) {
    const bool ok = ran[i] && outcomes[i].status == SimulationStatus::kOk;
    if (ok) continue;
    if (i >= 2) couplings();  // roll and pitch (legs 0 and 1) are in: their couplings, as before
    // Not run (the second thread stopped), cancelled or failed: the evaluation stops here.
    if (!ran[i] || outcomes[i].status == SimulationStatus::kCancelled) {
      ev.status = EvaluationStatus::kCancelled;
      ev.message = "evaluation cancelled";
    } else {
      ev.status = EvaluationStatus::kSimulationFailed;
      ev.message = outcomes[i].message;
    }
    for (std::size_t k = i + 1; k < legs.size(); ++k) legs[k].clear();
    return false;
  }
  couplings();
  return true;
}

}  // namespace

Evaluation Evaluate(const Problem& problem, const Design& design, const EvaluateOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  const ProblemSettings& s = problem.settings;
  s.maneuvers.Validate();
  s.objective.Validate();
  s.constraints.Validate();
  problem.condition.Validate();
  // Every chart a constraint names must exist before anything is computed.
  for (const ConstraintDefinition& d : problem.constraints) {
    if (d.chart_setting) problem.charts.Get(ChartIdOf(d, s.constraints));
  }
  const hq::Chart& roll_bw = problem.charts.Get(s.constraints.roll_bandwidth_chart);
  const hq::Chart& pitch_bw = problem.charts.Get(s.constraints.pitch_bandwidth_chart);

  Evaluation ev;
  ev.design = design;
  auto finish = [&]() -> Evaluation& {
    ev.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return ev;
  };
  auto cancelled = [&](double stages_done) {
    if (!ReportProgress(options.progress, stages_done, kEvaluationStages)) {
      ev.status = EvaluationStatus::kCancelled;
      ev.message = "evaluation cancelled";
      return true;
    }
    return false;
  };

  const ModelParameters m = BuildModelParameters(problem.aircraft, design);
  ev.trim = Trim(m, problem.condition);
  if (!ev.trim.converged()) {
    ev.status = EvaluationStatus::kTrimFailed;
    ev.message = ev.trim.message;
    return finish();
  }
  ev.frequencies = CoupledBladeFrequencies(m, ev.trim);
  ev.linearization = Linearize(m, ev.trim);
  ModeOptions mo;
  mo.reference = options.reference_modes;
  ev.closed_loop_modes = ComputeModes(ev.linearization.closed_loop, m.omega_rad_s, mo);
  if (cancelled(1)) return finish();

  // Small amplitude: attitude responses to the pilot's attitude commands, closed loop.
  const auto& cl = ev.linearization.closed_loop;
  ev.roll_bandwidth = ComputeBandwidth(cl, BandwidthLegOf(kLateral));
  ev.pitch_bandwidth = ComputeBandwidth(cl, BandwidthLegOf(kLongitudinal));
  {
    const auto holds = AttitudeHolds(cl);
    ev.roll_hold = holds[0];
    ev.pitch_hold = holds[1];
  }
  ev.roll_bandwidth_chart = BandwidthChartPoint(roll_bw, ev.roll_bandwidth);
  ev.pitch_bandwidth_chart = BandwidthChartPoint(pitch_bw, ev.pitch_bandwidth);
  ev.yaw_bandwidth = YawBandwidth(cl);
  if (const hq::Chart* yaw_bw = problem.charts.Find(s.constraints.yaw_bandwidth_chart))
    ev.yaw_bandwidth_chart = BandwidthChartPoint(*yaw_bw, ev.yaw_bandwidth);
  if (cancelled(2)) return finish();

  // Moderate amplitude: the nonlinear manoeuvres (RunManeuvers: one after another, or over two
  // threads; the same results either way).
  if (!RunManeuvers(problem, m, options, ev)) return finish();
  if (cancelled(5)) return finish();

  for (const ConstraintDefinition& d : problem.constraints)
    ev.constraints.push_back(EvaluateConstraint(d, problem, ev));

  ev.control_effort = ev.roll.control_effort + ev.pitch.control_effort;
  SumConstraints(ev, s.constraints);
  return finish();
}

}  // namespace rotorhq
