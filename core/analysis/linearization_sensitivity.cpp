#include "core/analysis/linearization_sensitivity.hpp"

#include <fmt/format.h>

#include <cmath>
#include <numbers>

#include "core/analysis/linearize.hpp"
#include "core/model/helicopter.hpp"
#include "core/model/parallel_for.hpp"

namespace rotorhq {

namespace {

constexpr int kInputs = kNumStates + kNumPilotInputs;  // what the wide jets' derivatives follow
static_assert(kInputs <= kWideDirections, "a wide jet holds every state and pilot input");

// A quantity with value v and derivative dv along the direction, neither depending on the states
// or inputs.
TangentJet Tangent(double v, double dv) {
  TangentJet t = TangentJet(WideJet(v));
  t.derivatives()(0) = WideJet(dv);
  return t;
}

// The same, its value seeded as wide-jet direction `seed` (a state or a pilot input).
TangentJet SeededTangent(double v, double dv, int seed) {
  TangentJet t = Tangent(v, dv);
  t.value().derivatives()(seed) = 1.0;
  return t;
}

// One direction's pass: the averaged closed-loop derivatives and control outputs as jets of
// jets, read into the matrices (value parts) and their derivatives (derivative parts).
void DifferentiateAlong(const ModelParameters& m, const DesignParametersT<DesignJet>& design,
                        const TrimResult& trim, const TrimSensitivity& sensitivity, int direction,
                        int samples, LinearModel& value, LinearModel& derivative) {
  auto along = [direction](const DesignJet& a) {
    return Tangent(a.value(), direction >= 0 ? a.derivatives()(direction) : 0.0);
  };
  const DesignParametersT<TangentJet> d = MapDesignParameters<TangentJet>(design, along);
  const TrimReferenceT<TangentJet> ref =
      MapReference<TangentJet>(sensitivity.Reference(trim), along);
  StateVectorT<TangentJet> x;
  for (int k = 0; k < kNumStates; ++k)
    x[k] = SeededTangent(trim.state[k], direction >= 0 ? sensitivity.state(k, direction) : 0.0, k);
  PilotInputsT<TangentJet> pilot;
  auto pilot_seed = [](int axis) { return SeededTangent(0.0, 0.0, int{kNumStates} + axis); };
  pilot.lateral = pilot_seed(kLateral);
  pilot.longitudinal = pilot_seed(kLongitudinal);
  pilot.collective = pilot_seed(kCollective);
  pilot.pedal = pilot_seed(kPedal);

  StateVectorT<TangentJet> f = StateVectorT<TangentJet>::Constant(Tangent(0.0, 0.0));
  for (int j = 0; j < samples; ++j) {
    f += ClosedLoopDerivativesT<TangentJet>(m, d, ref, x, pilot,
                                            2.0 * std::numbers::pi * j / samples);
  }
  const TangentJet inv = Tangent(1.0 / samples, 0.0);
  const FcsOutputT<TangentJet> fcs = EvaluateFcsT<TangentJet>(m, d, ref, x, pilot);
  const std::array<TangentJet, kNumControls> controls = {
      fcs.controls.theta0 - ref.controls.theta0, fcs.controls.theta1c - ref.controls.theta1c,
      fcs.controls.theta1s - ref.controls.theta1s, fcs.controls.theta_tr - ref.controls.theta_tr};

  constexpr int n = kNumStates;
  for (LinearModel* lm : {&value, &derivative}) {
    lm->A.setZero(n, n);
    lm->B.setZero(n, kNumPilotInputs);
    lm->C.setZero(n + kNumControls, n);
    lm->D.setZero(n + kNumControls, kNumPilotInputs);
  }
  value.C.topRows(n).setIdentity();
  // Row `row` of (state matrix, input matrix) of the value and of the derivative from y.
  auto read_row = [&](const TangentJet& y, Eigen::MatrixXd LinearModel::*state_matrix,
                      Eigen::MatrixXd LinearModel::*input_matrix, int row) {
    (value.*state_matrix).row(row) = y.value().derivatives().head<n>().transpose();
    (value.*input_matrix).row(row) =
        y.value().derivatives().segment<kNumPilotInputs>(n).transpose();
    (derivative.*state_matrix).row(row) = y.derivatives()(0).derivatives().head<n>().transpose();
    (derivative.*input_matrix).row(row) =
        y.derivatives()(0).derivatives().segment<kNumPilotInputs>(n).transpose();
  };
  for (int r = 0; r < n; ++r) read_row(f[r] * inv, &LinearModel::A, &LinearModel::B, r);
  for (int r = 0; r < kNumControls; ++r)
    read_row(controls[static_cast<std::size_t>(r)], &LinearModel::C, &LinearModel::D, n + r);
}

bool AllFinite(const LinearModel& lm) {
  return lm.A.allFinite() && lm.B.allFinite() && lm.C.allFinite() && lm.D.allFinite();
}

}  // namespace

LinearizationSensitivity ClosedLoopLinearizationSensitivity(
    const ModelParameters& m, const DesignParametersT<DesignJet>& design, const TrimResult& trim,
    const TrimSensitivity& sensitivity, const std::vector<int>& directions, int azimuth_samples,
    int threads) {
  LinearizationSensitivity out;
  out.directions = directions;
  if (!trim.converged() || !sensitivity.ok) {
    out.message = trim.converged() ? "the trim sensitivities failed: " + sensitivity.message
                                   : "the trim did not converge: " + trim.message;
    return out;
  }
  const int samples = azimuth_samples > 0 ? azimuth_samples : m.aircraft.azimuth_samples;
  for (int dir : directions) {
    if (dir < 0 || dir >= kDesignDirections) {
      out.message = fmt::format("design direction {} is not one of 0..{}.", dir,
                                kDesignDirections - 1);
      return out;
    }
  }
  const std::size_t nd = directions.size();
  std::vector<LinearModel> values(std::max<std::size_t>(nd, 1));
  out.derivatives.resize(nd);
  if (nd == 0) {
    LinearModel unused;
    DifferentiateAlong(m, design, trim, sensitivity, -1, samples, values[0], unused);
  } else {
    std::vector<double> cpu(nd, 0.0);
    ParallelFor(static_cast<int>(nd), threads, [&](int k) {
      const auto kk = static_cast<std::size_t>(k);
      const double c0 = ThreadCpuSeconds();
      DifferentiateAlong(m, design, trim, sensitivity, directions[kk], samples, values[kk],
                         out.derivatives[kk]);
      cpu[kk] = ThreadCpuSeconds() - c0;
    });
    for (double c : cpu) out.cpu_seconds += c;
  }
  out.closed_loop = std::move(values[0]);
  out.closed_loop.states = StateSignals(kNumStates);
  out.closed_loop.inputs = PilotInputSignals();
  out.closed_loop.outputs = StateSignals(kNumStates);
  for (const Signal& s : ControlSignals()) out.closed_loop.outputs.push_back(s);
  bool finite = AllFinite(out.closed_loop);
  for (const LinearModel& d : out.derivatives) finite = finite && AllFinite(d);
  if (!finite) {
    out.message = "the linearization's derivatives are not finite at this trim.";
    return out;
  }
  out.ok = true;
  return out;
}

}  // namespace rotorhq
