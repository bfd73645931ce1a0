#include "core/design/exact_gradient.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <thread>

#include "core/design/design_model.hpp"
#include "core/design/gradient.hpp"
#include "core/hq/metrics.hpp"
#include "core/model/parallel_for.hpp"

namespace rotorhq {
namespace {

// The extremum of `e` at time t (the one ComputeQuickness picked), or nullptr.
const Extremum* ExtremumAt(const SignalExtrema& e, double t) {
  for (const Extremum& x : e.extrema)
    if (x.t_s == t) return &x;
  return nullptr;
}

// d value / dX of signal `e` at time t, which ComputeQuickness took from an extremum, the start or
// the end of the record.
bool SensitivityAt(const SignalExtrema& e, double t, Eigen::RowVectorXd& out) {
  if (const Extremum* x = ExtremumAt(e, t)) {
    out = x->value_sensitivity;
  } else if (t == e.t_end_s) {
    out = e.final_value_sensitivity;
  } else if (t == 0.0) {
    out = e.initial_value_sensitivity;
  } else {
    return false;
  }
  return out.size() > 0;
}

}  // namespace

namespace {

// Appends the columns of `b` to `a` (row vectors or matrices of sensitivities).
template <class M>
void AppendColumns(M& a, const M& b) {
  M c(b.rows(), a.cols() + b.cols());
  c << a, b;
  a = std::move(c);
}

// Whether two runs over different directions followed the same trajectory (the steps are the
// state's alone, so they should have): the same extrema at the same instants.
bool SameTrajectory(const SimulationResult& a, const SimulationResult& b) {
  if (a.time_s.size() != b.time_s.size() || a.extrema.size() != b.extrema.size()) return false;
  for (std::size_t i = 0; i < a.extrema.size(); ++i) {
    if (a.extrema[i].extrema.size() != b.extrema[i].extrema.size()) return false;
    for (std::size_t e = 0; e < a.extrema[i].extrema.size(); ++e)
      if (a.extrema[i].extrema[e].t_s != b.extrema[i].extrema[e].t_s) return false;
  }
  return true;
}

// Merges group runs (each over some of the directions, in order) into one result.
SimulationResult MergeGroups(std::vector<SimulationResult> groups) {
  SimulationResult out = std::move(groups.front());
  for (std::size_t g = 1; g < groups.size(); ++g) {
    const SimulationResult& r = groups[g];
    for (std::size_t i = 0; i < out.extrema.size(); ++i) {
      SignalExtrema& e = out.extrema[i];
      const SignalExtrema& f = r.extrema[i];
      AppendColumns(e.initial_value_sensitivity, f.initial_value_sensitivity);
      AppendColumns(e.final_value_sensitivity, f.final_value_sensitivity);
      for (std::size_t k = 0; k < e.extrema.size(); ++k)
        AppendColumns(e.extrema[k].value_sensitivity, f.extrema[k].value_sensitivity);
    }
    for (std::size_t k = 0; k < out.output_sensitivities.size(); ++k)
      AppendColumns(out.output_sensitivities[k], r.output_sensitivities[k]);
    out.sensitivity_rhs_evaluations += r.sensitivity_rhs_evaluations;
  }
  return out;
}

}  // namespace

ManeuverSensitivity SimulateManeuverSensitivity(const Problem& problem, const Evaluation& base,
                                                int input,
                                                const std::array<bool, kNumDesignVariables>& skip,
                                                int threads) {
  const double t0 = ThreadCpuSeconds();
  ManeuverSensitivity run;
  run.input = input;
  for (int i = 0; i < kNumDesignVariables; ++i)
    if (!skip[static_cast<std::size_t>(i)]) run.variables.push_back(i);
  const ModelParameters m = BuildModelParameters(problem.aircraft, base.design);
  SensitivityRequest req;
  req.design = SeededDesignParameters(base.design);
  run.trim = TrimSensitivities(m, req.design, base.trim);
  if (!run.trim.ok) {
    run.message = run.trim.message;
    run.seconds = ThreadCpuSeconds() - t0;
    return run;
  }
  req.reference = run.trim.Reference(base.trim);
  req.initial = run.trim.state;
  SimulationOptions so = ManeuverSimulationOptions(problem.settings.maneuvers);
  so.watch = QuicknessSignals(input);
  // The exact Jacobian makes the sensitivities' corrector converge in fewer iterations than the
  // constant trim Jacobian does (measured: bench/core_bench, README "Exact gradients").
  so.exact_jacobian = true;
  const std::vector<StepInput> inputs =
      QuicknessManeuverInputs(problem.settings.maneuvers, input);
  // The directions in contiguous groups, one integration per group on its own thread: each also
  // integrates the state (cheap beside ten sensitivities), and since the steps are the state's the
  // groups follow one trajectory and their columns merge (checked; else one run does them all).
  const int n_groups =
      std::max(1, std::min<int>(threads, static_cast<int>(run.variables.size())));
  auto group_request = [&](int g, int n) {
    SensitivityRequest r = req;
    const std::size_t nv = run.variables.size();
    const std::size_t lo = nv * static_cast<std::size_t>(g) / static_cast<std::size_t>(n);
    const std::size_t hi = nv * static_cast<std::size_t>(g + 1) / static_cast<std::size_t>(n);
    for (std::size_t c = lo; c < hi; ++c) {
      r.directions.push_back(run.variables[c]);
      r.direction_scales.push_back(base.design[run.variables[c]]);
    }
    return r;
  };
  std::vector<SimulationResult> groups(static_cast<std::size_t>(n_groups));
  std::vector<double> cpu(static_cast<std::size_t>(n_groups), 0.0);
  ParallelFor(n_groups, n_groups, [&](int g) {
    const double c0 = ThreadCpuSeconds();
    const SensitivityRequest r = group_request(g, n_groups);
    groups[static_cast<std::size_t>(g)] = SimulateNonlinear(
        m, base.trim, inputs, so, &base.linearization.closed_loop.A, &r);
    cpu[static_cast<std::size_t>(g)] = ThreadCpuSeconds() - c0;
  });
  double worker_cpu = 0.0;
  for (std::size_t g = 1; g < cpu.size(); ++g) worker_cpu += cpu[g];
  bool ok = true;
  for (const auto& g : groups) ok = ok && g.ok();
  for (std::size_t g = 1; ok && g < groups.size(); ++g) ok = SameTrajectory(groups[0], groups[g]);
  if (ok) {
    run.simulation = MergeGroups(std::move(groups));
  } else {
    // A failure, or groups that parted ways: one run over every direction says which.
    worker_cpu = 0.0;
    const SensitivityRequest r = group_request(0, 1);
    run.simulation = SimulateNonlinear(m, base.trim, inputs, so, &base.linearization.closed_loop.A, &r);
  }
  if (!run.simulation.ok()) {
    run.message = "sensitivity simulation: " + run.simulation.message;
  } else {
    run.ok = true;
  }
  run.seconds = ThreadCpuSeconds() - t0 + worker_cpu;
  run.worker_seconds = worker_cpu;
  return run;
}

QuicknessSensitivity QuicknessDerivatives(const ManeuverSensitivity& run) {
  QuicknessSensitivity out;
  if (!run.ok) {
    out.message = run.message;
    return out;
  }
  const int att = BandwidthLegOf(run.input).output;  // the axis's attitude (phi, theta, psi)
  const SimulationResult& sim = run.simulation;
  const double initial = sim.states(0, att);
  const hq::QuicknessResult q = hq::ComputeQuickness(sim.extrema[0], sim.extrema[1], initial);
  if (!q.quickness_per_s) {
    out.message = "no attitude change in the manoeuvre";
    return out;
  }
  out.point = {q.delta_min_rad, *q.quickness_per_s};
  // The attitude change is measured from the trim attitude, which moves with the design too.
  Eigen::RowVectorXd d_initial(static_cast<Eigen::Index>(run.variables.size()));
  for (std::size_t c = 0; c < run.variables.size(); ++c)
    d_initial[static_cast<Eigen::Index>(c)] = run.trim.state(att, run.variables[c]);
  Eigen::RowVectorXd d_pk, d_min, d_rate;
  if (!SensitivityAt(sim.extrema[0], q.t_pk_s, d_pk) ||
      !SensitivityAt(sim.extrema[0], q.t_min_s, d_min) ||
      !SensitivityAt(sim.extrema[1], q.t_rate_pk_s, d_rate)) {
    out.message = "the quickness terms' instants are not among the located extrema";
    return out;
  }
  const double s = q.direction;
  const Eigen::RowVectorXd d_delta_pk = s * (d_pk - d_initial);
  const Eigen::RowVectorXd d_delta_min = s * (d_min - d_initial);
  const Eigen::RowVectorXd d_rate_pk = s * d_rate;
  out.dx = d_delta_min;
  out.dy = (d_rate_pk - *q.quickness_per_s * d_delta_pk) / q.delta_pk_rad;
  out.ok = out.dx.allFinite() && out.dy.allFinite();
  if (!out.ok) out.message = "the quickness sensitivities are not finite";
  return out;
}

Eigen::RowVectorXd ControlEffortDerivative(const ManeuverSensitivity& run, const TrimResult& trim,
                                           const ObjectiveSettings& settings) {
  const auto nv = static_cast<Eigen::Index>(run.variables.size());
  const SimulationResult& sim = run.simulation;
  const auto n = static_cast<Eigen::Index>(sim.time_s.size());
  if (!run.ok || static_cast<Eigen::Index>(sim.output_sensitivities.size()) != n)
    return Eigen::RowVectorXd::Zero(nv);
  // The swashplate perturbations from trim as jets: column c of the run is jet direction c.
  const double trim_controls[3] = {trim.controls.theta0, trim.controls.theta1c,
                                   trim.controls.theta1s};
  Eigen::Matrix<DesignJet, Eigen::Dynamic, Eigen::Dynamic> u(n, 3);
  for (Eigen::Index i = 0; i < n; ++i) {
    for (int k = 0; k < 3; ++k) {
      DesignJet v(sim.outputs(i, k) - trim_controls[k],
                  Eigen::Matrix<double, kDesignDirections, 1>::Zero());
      for (Eigen::Index c = 0; c < nv; ++c) {
        const int var = run.variables[static_cast<std::size_t>(c)];
        v.derivatives()(c) = sim.output_sensitivities[static_cast<std::size_t>(i)](k, c) -
                             run.trim.controls(k, var);
      }
      u(i, k) = v;
    }
  }
  const DesignJet j = ControlEffortT<DesignJet>(sim.time_s, u, settings);
  return j.derivatives().head(nv).transpose();
}

// ---------------------------------------------------------------------------------------------------
// The exact method in the gradients' perturbation set

const ManeuverSensitivity& PerturbationSet::SensitivityRun(int input) {
  auto& slot = sensitivity_runs_[input];
  if (!slot) {
    slot = std::make_unique<ManeuverSensitivity>(
        SimulateManeuverSensitivity(problem_, baseline_, input, options_.skip));
    worker_cpu_seconds_ += slot->worker_seconds;
  }
  return *slot;
}

void PerturbationSet::PrefetchSensitivityRuns(const std::vector<int>& inputs) {
  std::vector<int> missing;
  for (int input : inputs)
    if (!sensitivity_runs_[input]) missing.push_back(input);
  std::vector<std::unique_ptr<ManeuverSensitivity>> runs(missing.size());
  std::vector<char> on_caller(missing.size(), 0);
  const std::thread::id caller = std::this_thread::get_id();
  const int n = static_cast<int>(missing.size());
  ParallelFor(n, n, [&](int k) {
    const auto kk = static_cast<std::size_t>(k);
    runs[kk] = std::make_unique<ManeuverSensitivity>(
        SimulateManeuverSensitivity(problem_, baseline_, missing[kk], options_.skip, 1));
    on_caller[kk] = std::this_thread::get_id() == caller;
  });
  for (std::size_t k = 0; k < missing.size(); ++k) {
    worker_cpu_seconds_ += on_caller[k] ? runs[k]->worker_seconds : runs[k]->seconds;
    sensitivity_runs_[missing[k]] = std::move(runs[k]);
  }
}

const LinearizationGradients& PerturbationSet::ExactLinearization() {
  if (!exact_linearization_) {
    const TrimSensitivity* trim = nullptr;
    for (const auto& [input, run] : sensitivity_runs_)
      if (run && run->trim.ok) trim = &run->trim;
    const double c0 = ThreadCpuSeconds();
    exact_linearization_ = std::make_unique<LinearizationGradients>(
        ExactLinearizationGradients(problem_, baseline_, options_.skip, trim));
    worker_cpu_seconds_ +=
        std::max(0.0, exact_linearization_->seconds - (ThreadCpuSeconds() - c0));
  }
  return *exact_linearization_;
}

// The exact method: every component from one sensitivity run of the manoeuvre (its CPU time shared
// equally among them), composed with the baseline geometry like the other methods.
QuicknessGradient ExactQuicknessGradient(PerturbationSet& set, const QuicknessLeg& leg,
                                         QuicknessGradient g) {
  if (!ReportProgress(set.options().progress, 0, 1)) {
    g.message = "cancelled";
    return g;
  }
  const ManeuverSensitivity& run = set.SensitivityRun(leg.input);
  const QuicknessSensitivity qd = QuicknessDerivatives(run);
  if (!qd.ok) {
    g.message = "exact gradient: " + qd.message;
    return g;
  }
  const double share = run.seconds / std::max<std::size_t>(1, run.variables.size());
  for (std::size_t c = 0; c < run.variables.size(); ++c) {
    GradientComponent k;
    k.variable = run.variables[c];
    k.dx = qd.dx[static_cast<Eigen::Index>(c)];
    k.dy = qd.dy[static_cast<Eigen::Index>(c)];
    k.value = g.geometry.dg_dx * k.dx + g.geometry.dg_dy * k.dy;
    k.method_seconds = share;
    k.ok = true;
    g.components.push_back(k);
  }
  g.ok = true;
  return g;
}

bool ExactQuicknessChartRow(PerturbationSet& set, const ConstraintDefinition& d,
                            std::array<double, kNumDesignVariables>& row, std::string& message) {
  row = {};
  if (d.kind != ConstraintKind::kQuickness || !d.chart_evaluation) {
    message = fmt::format("{} is not a quickness chart constraint", d.id);
    return false;
  }
  const ChartEvaluation& ce = set.baseline().*(d.chart_evaluation);
  if (!ce.defined) return true;  // no point on the chart: no gradient, as the differences give
  const ManeuverSensitivity& run = set.SensitivityRun(d.axis);
  const QuicknessSensitivity qd = QuicknessDerivatives(run);
  if (!qd.ok) {
    message = fmt::format("{}: {}", d.id, qd.message);
    return false;
  }
  for (std::size_t c = 0; c < run.variables.size(); ++c) {
    const auto k = static_cast<Eigen::Index>(c);
    row[static_cast<std::size_t>(run.variables[c])] =
        ce.distance.dg_dx * qd.dx[k] + ce.distance.dg_dy * qd.dy[k];
  }
  return true;
}

}  // namespace rotorhq
