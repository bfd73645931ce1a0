// Exact gradients of the linearization-based constraints (see exact_gradient.hpp).
#include <fmt/format.h>

#include <cmath>
#include <thread>

#include "core/design/design_model.hpp"
#include "core/design/exact_gradient.hpp"
#include "core/design/gradient.hpp"
#include "core/hq/bandwidth_derivative.hpp"

namespace rotorhq {

namespace {

// The baseline's closed loop moved along one direction's derivative: L + h dL.
LinearModel Along(const LinearModel& l, const LinearModel& d, double h) {
  LinearModel out = l;
  out.A += h * d.A;
  out.B += h * d.B;
  out.C += h * d.C;
  out.D += h * d.D;
  return out;
}

// The step of the directional differences for variable i: small beside the variable's size (the
// criteria are smooth in the linear model; their own truncation error is then ~1e-8).
double DirectionalStep(const Design& design, int i) {
  return 1e-4 * std::max(std::abs(design[i]), 1e-3);
}

}  // namespace

LinearizationGradients ExactLinearizationGradients(
    const Problem& problem, const Evaluation& base,
    const std::array<bool, kNumDesignVariables>& skip, const TrimSensitivity* trim_sensitivity,
    int threads) {
  const double t0 = ThreadCpuSeconds();
  LinearizationGradients out;
  const std::size_t nc = problem.constraints.size();
  out.exact.assign(nc, false);
  out.rows.assign(nc, {});
  out.method.assign(nc, {});
  out.failure.assign(nc, {});
  for (int i = 0; i < kNumDesignVariables; ++i)
    if (!skip[static_cast<std::size_t>(i)]) out.variables.push_back(i);
  const ModelParameters m = BuildModelParameters(problem.aircraft, base.design);
  const DesignParametersT<DesignJet> seeded = SeededDesignParameters(base.design);
  TrimSensitivity own;
  if (!trim_sensitivity) {
    own = TrimSensitivities(m, seeded, base.trim);
    trim_sensitivity = &own;
  }
  const double ls0 = ThreadCpuSeconds();
  const LinearizationSensitivity ls = ClosedLoopLinearizationSensitivity(
      m, seeded, base.trim, *trim_sensitivity, out.variables, 0, threads);
  // What of ls.cpu_seconds this thread spent (the rest is the other threads').
  const double ls_caller_cpu = std::min(ThreadCpuSeconds() - ls0, ls.cpu_seconds);
  if (!ls.ok) {
    out.message = ls.message;
    out.seconds = ThreadCpuSeconds() - t0;
    return out;
  }
  const LinearModel& cl = base.linearization.closed_loop;
  const std::size_t nv = out.variables.size();

  // Eigenvalue derivatives of every mode, once.
  std::vector<Eigen::MatrixXd> dA;
  for (const LinearModel& d : ls.derivatives) dA.push_back(d.A);
  const std::vector<Mode>& modes = base.closed_loop_modes.modes;
  const EigenvalueDerivatives ed = DifferentiateEigenvalues(cl.A, modes, dA);

  // The constraint on modes moved by h d lambda along direction c (modes without a derivative
  // stay, or with `probe_undefined` move by a finite amount, to see whether they decide it).
  const double omega = m.omega_rad_s;
  auto on_moved_modes = [&](const ConstraintDefinition& d, std::size_t c, double h,
                            bool probe_undefined) {
    Evaluation probe;
    probe.design = base.design;
    probe.closed_loop_modes = base.closed_loop_modes;
    for (std::size_t k = 0; k < modes.size(); ++k) {
      Mode& md = probe.closed_loop_modes.modes[k];
      const std::complex<double> dl =
          c < nv ? ed.d_lambda(static_cast<Eigen::Index>(k), static_cast<Eigen::Index>(c)) : 0.0;
      if (!ed.reason[k].empty()) {
        if (probe_undefined)
          SetEigenvalue(md, md.eigenvalue + 1e-3 * (1.0 + std::abs(md.eigenvalue)), omega);
        continue;
      }
      SetEigenvalue(md, md.eigenvalue + h * dl, omega);
    }
    return EvaluateConstraint(d, problem, probe);
  };

  // Probes of the baseline's closed loop moved by +-h along each direction: the attitude holds
  // (what the holds read), and with `with_modes` the modes too (for any other criterion of the
  // linearization), made on first use, the directions over the threads.
  std::vector<Evaluation> probes;
  bool probes_have_modes = false;
  double probe_worker_cpu = 0.0;
  auto directional_probes = [&](bool with_modes) -> const std::vector<Evaluation>& {
    if (!probes.empty() && (probes_have_modes || !with_modes)) return probes;
    probes.assign(2 * nv, Evaluation{});
    probes_have_modes = with_modes;
    std::vector<double> cpu(2 * nv, 0.0);
    const std::thread::id caller = std::this_thread::get_id();
    ParallelFor(static_cast<int>(2 * nv), threads, [&](int k) {
      const double c0 = ThreadCpuSeconds();
      const auto kk = static_cast<std::size_t>(k);
      const std::size_t c = kk / 2;
      const double h = DirectionalStep(base.design, out.variables[c]) * (kk % 2 == 0 ? 1.0 : -1.0);
      Evaluation& probe = probes[kk];
      probe.design = base.design;
      probe.trim = base.trim;
      probe.linearization = base.linearization;
      probe.linearization.closed_loop = Along(cl, ls.derivatives[c], h);
      if (with_modes) {
        ModeOptions mo;
        mo.reference = &base.closed_loop_modes;
        probe.closed_loop_modes = ComputeModes(probe.linearization.closed_loop, omega, mo);
      }
      const auto holds = AttitudeHolds(probe.linearization.closed_loop);
      probe.roll_hold = holds[0];
      probe.pitch_hold = holds[1];
      if (std::this_thread::get_id() != caller) cpu[kk] = ThreadCpuSeconds() - c0;
    });
    for (double c : cpu) probe_worker_cpu += c;
    return probes;
  };

  for (std::size_t j = 0; j < nc; ++j) {
    const ConstraintDefinition& d = problem.constraints[j];
    if (d.gradient != ConstraintGradientPath::kLinearization &&
        d.gradient != ConstraintGradientPath::kBandwidthChart)
      continue;
    const ConstraintValue& b = base.constraints[j];
    auto& row = out.rows[j];
    auto fail = [&](std::string why) { out.failure[j] = std::move(why); };
    if (!b.known) {
      fail(fmt::format("{} is unknown at the baseline: {}", b.name, b.detail));
      continue;
    }
    if (d.kind == ConstraintKind::kRotorStability ||
        d.kind == ConstraintKind::kClosedLoopStability) {
      // Does a mode without a derivative decide the value?
      if (EvaluateConstraint(d, problem, [&] {
            Evaluation probe;
            probe.closed_loop_modes = base.closed_loop_modes;
            return probe;
          }()).value != on_moved_modes(d, 0, 0.0, true).value) {
        fail(fmt::format("{}: the mode that decides it is a repeated root, whose eigenvalue has "
                         "no derivative",
                         b.name));
        continue;
      }
      bool finite = true;
      for (std::size_t c = 0; c < nv; ++c) {
        const int i = out.variables[c];
        const double h = 1e-6 * std::max(std::abs(base.design[i]), 1e-3);
        const double g =
            (on_moved_modes(d, c, h, false).value - on_moved_modes(d, c, -h, false).value) /
            (2 * h);
        finite = finite && std::isfinite(g);
        row[static_cast<std::size_t>(i)] = g;
      }
      if (!finite) {
        fail(fmt::format("{}: an eigenvalue derivative is not finite", b.name));
        continue;
      }
      out.method[j] = "exact (eigenvalue derivatives w^H dA v / w^H v)";
    } else if (d.kind == ConstraintKind::kBandwidth && d.chart_evaluation) {
      const ChartEvaluation& ce = base.*(d.chart_evaluation);
      out.method[j] = "exact (implicit crossings of the exact frequency response)";
      if (!ce.defined) {
        out.exact[j] = true;  // undefined bandwidth: no gradient, as the differences give
        continue;
      }
      const BandwidthLeg leg = BandwidthLegOf(d.axis);
      const hq::BandwidthDerivative bd = hq::DifferentiateBandwidth(
          cl, leg.input, leg.output, leg.type, base.*(leg.result), ls.derivatives);
      if (!bd.ok) {
        out.method[j].clear();
        fail(fmt::format("{}: {}", b.name, bd.message));
        continue;
      }
      for (std::size_t c = 0; c < nv; ++c) {
        row[static_cast<std::size_t>(out.variables[c])] =
            ce.distance.dg_dx * bd.d_omega_bw[c] + ce.distance.dg_dy * bd.d_tau_p[c];
      }
    } else {
      // The criterion differenced along the exact linearization (attitude holds and any other
      // criterion of the linearization), on probes made once for all such constraints.
      const std::vector<Evaluation>& probes = directional_probes(d.kind != ConstraintKind::kAttitudeHold);
      bool known = true;
      for (std::size_t c = 0; c < nv && known; ++c) {
        const int i = out.variables[c];
        const ConstraintValue vp = EvaluateConstraint(d, problem, probes[2 * c]);
        const ConstraintValue vm = EvaluateConstraint(d, problem, probes[2 * c + 1]);
        known = vp.known && vm.known;
        row[static_cast<std::size_t>(i)] = (vp.value - vm.value) / (2 * DirectionalStep(base.design, i));
      }
      if (!known) {
        fail(fmt::format("{} is unknown along the linearization's derivative", b.name));
        continue;
      }
      out.method[j] = "exact linearization (the criterion differenced along dA, dB, dC, dD)";
    }
    out.exact[j] = true;
  }
  out.ok = true;
  // The caller's CPU time, plus the other threads' share of the jets.
  out.seconds = ThreadCpuSeconds() - t0 + ls.cpu_seconds - ls_caller_cpu + probe_worker_cpu;
  return out;
}

}  // namespace rotorhq
