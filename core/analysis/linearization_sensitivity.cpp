#include "core/analysis/linearization_sensitivity.hpp"

#include <fmt/format.h>

#include <cmath>
#include <numbers>

#include "core/analysis/azimuth_average.hpp"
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

// The inputs of one direction's pass as jets of jets: the design and the trim reference moving
// along direction `direction` (-1: none), the states seeded (values) and moving with the trim,
// the pilot's inputs seeded after them.
struct TangentInputs {
  DesignParametersT<TangentJet> design;
  TrimReferenceT<TangentJet> reference;
  StateVectorT<TangentJet> x;
  PilotInputsT<TangentJet> pilot;
  TangentInputs(const DesignParametersT<DesignJet>& d, const TrimResult& trim,
                const TrimSensitivity& sensitivity, int direction) {
    auto along = [direction](const DesignJet& a) {
      return Tangent(a.value(), direction >= 0 ? a.derivatives()(direction) : 0.0);
    };
    design = MapDesignParameters<TangentJet>(d, along);
    reference = MapReference<TangentJet>(sensitivity.Reference(trim), along);
    for (int k = 0; k < kNumStates; ++k) {
      x[k] = SeededTangent(trim.state[k],
                           direction >= 0 ? sensitivity.state(k, direction) : 0.0, k);
    }
    auto seed = [](int axis) { return SeededTangent(0.0, 0.0, int{kNumStates} + axis); };
    pilot = {seed(kLateral), seed(kLongitudinal), seed(kCollective), seed(kPedal)};
  }
};

// One direction's pass: the averaged closed-loop derivatives and control outputs as jets of
// jets, read into the matrices (value parts) and their derivatives (derivative parts).
void DifferentiateAlong(const ModelParameters& m, const DesignParametersT<DesignJet>& design,
                        const TrimResult& trim, const TrimSensitivity& sensitivity, int direction,
                        int samples, LinearModel& value, LinearModel& derivative) {
  const TangentInputs in(design, trim, sensitivity, direction);
  const auto& [d, ref, x, pilot] = in;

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

// Whether direction `dir` moves only the FCS: no rotor parameter and not the trim (the FCS does
// not act in trim). Along it the airframe's Jacobians at trim stay, and the closed loop moves only
// through the FCS's gains: dA = F_u dU_x, exact from first derivatives.
bool MovesOnlyTheFcs(const DesignParametersT<DesignJet>& d, const TrimSensitivity& ts, int dir) {
  return d.k_beta.derivatives()(dir) == 0.0 && d.k_zeta.derivatives()(dir) == 0.0 &&
         d.coupling_r.derivatives()(dir) == 0.0 && ts.state.col(dir).isZero(0.0) &&
         ts.controls.col(dir).isZero(0.0);
}

// The closed loop as the airframe's averaged Jacobians F_x, F_u at trim composed with the FCS
// (linear in the states and inputs): A = [F_x + F_u U_x; S_x], B = [F_u U_p; S_p], C = [I; U_x],
// D = [0; U_p]. With `directions`, also the derivatives along each (FCS-only) direction, from the
// FCS's jets of jets: dA = [F_u dU_x; dS_x], and so on.
void ComposeWithFcs(const ModelParameters& m, const DesignParametersT<DesignJet>& design,
                    const TrimResult& trim, const TrimSensitivity& sensitivity, int samples,
                    const std::vector<int>& directions, LinearModel& value,
                    std::vector<LinearModel*> derivatives) {
  constexpr int n = kNumStates, na = kNumAirframeStates;
  // F_x, F_u: one wide-jet pass, the states and the four controls seeded.
  const DesignParameters dv = MapDesignParameters<double>(design, [](const DesignJet& a) {
    return a.value();
  });
  const TrimReference ref0 = trim.Reference();
  const FcsOutput fcs0 = EvaluateFcs(m, ref0, trim.state, PilotInputs{});
  StateVectorT<WideJet> xw;
  for (int k = 0; k < n; ++k) xw[k] = WideJet(trim.state[k], kWideDirections, k);
  auto control = [](double v, int k) { return WideJet(v, kWideDirections, kNumStates + k); };
  const ControlsT<WideJet> uw = {control(fcs0.controls.theta0, 0), control(fcs0.controls.theta1c, 1),
                                 control(fcs0.controls.theta1s, 2),
                                 control(fcs0.controls.theta_tr, 3)};
  const StateVectorT<WideJet> fw =
      AveragedAirframeDerivativesT<WideJet>(m, CastDesign<WideJet>(dv), xw, uw, samples);
  Eigen::MatrixXd Fx(na, n), Fu(na, kNumControls);
  for (int r = 0; r < na; ++r) {
    Fx.row(r) = fw[r].derivatives().head<n>().transpose();
    Fu.row(r) = fw[r].derivatives().segment<kNumControls>(n).transpose();
  }
  // The FCS along each direction (or none): U_x, U_p, S_x, S_p and their derivatives.
  const std::size_t passes = std::max<std::size_t>(directions.size(), 1);
  for (std::size_t k = 0; k < passes; ++k) {
    // (An FCS-only direction does not move the trim: the states' derivatives are zero.)
    const TangentInputs in(design, trim, sensitivity, directions.empty() ? -1 : directions[k]);
    const FcsOutputT<TangentJet> fcs =
        EvaluateFcsT<TangentJet>(m, in.design, in.reference, in.x, in.pilot);
    const std::array<const TangentJet*, kNumControls> u = {
        &fcs.controls.theta0, &fcs.controls.theta1c, &fcs.controls.theta1s, &fcs.controls.theta_tr};
    Eigen::MatrixXd Ux(kNumControls, n), Up(kNumControls, kNumPilotInputs), dUx = Ux, dUp = Up;
    for (int r = 0; r < kNumControls; ++r) {
      const TangentJet& y = *u[static_cast<std::size_t>(r)];
      Ux.row(r) = y.value().derivatives().head<n>().transpose();
      Up.row(r) = y.value().derivatives().segment<kNumPilotInputs>(n).transpose();
      dUx.row(r) = y.derivatives()(0).derivatives().head<n>().transpose();
      dUp.row(r) = y.derivatives()(0).derivatives().segment<kNumPilotInputs>(n).transpose();
    }
    auto fill = [&](LinearModel& lm, const Eigen::MatrixXd& Fx_part, const Eigen::MatrixXd& ux,
                    const Eigen::MatrixXd& up, bool derivative) {
      lm.A.setZero(n, n);
      lm.B.setZero(n, kNumPilotInputs);
      lm.C.setZero(n + kNumControls, n);
      lm.D.setZero(n + kNumControls, kNumPilotInputs);
      lm.A.topRows(na) = Fx_part + Fu * ux;
      lm.B.topRows(na) = Fu * up;
      for (int i = 0; i < kNumFcsStates; ++i) {
        const WideJet& s = derivative ? fcs.state_dot[static_cast<std::size_t>(i)].derivatives()(0)
                                      : fcs.state_dot[static_cast<std::size_t>(i)].value();
        lm.A.row(na + i) = s.derivatives().head<n>().transpose();
        lm.B.row(na + i) = s.derivatives().segment<kNumPilotInputs>(n).transpose();
      }
      if (!derivative) lm.C.topRows(n).setIdentity();
      lm.C.bottomRows(kNumControls) = ux;
      lm.D.bottomRows(kNumControls) = up;
    };
    if (k == 0) fill(value, Fx, Ux, Up, false);
    if (!directions.empty()) fill(*derivatives[k], Eigen::MatrixXd::Zero(na, n), dUx, dUp, true);
  }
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
  out.derivatives.resize(nd);
  // The FCS-only directions (the gains and command-model poles) from first derivatives; the rest
  // (the rotor's springs and coupling, which move the trim) by jets of jets through the model.
  std::vector<int> fcs_dirs, model_dirs;
  std::vector<LinearModel*> fcs_out;
  std::vector<std::size_t> model_slot;
  for (std::size_t k = 0; k < nd; ++k) {
    if (MovesOnlyTheFcs(design, sensitivity, directions[k])) {
      fcs_dirs.push_back(directions[k]);
      fcs_out.push_back(&out.derivatives[k]);
    } else {
      model_dirs.push_back(directions[k]);
      model_slot.push_back(k);
    }
  }
  const double c0 = ThreadCpuSeconds();
  ComposeWithFcs(m, design, trim, sensitivity, samples, fcs_dirs, out.closed_loop, fcs_out);
  out.cpu_seconds += ThreadCpuSeconds() - c0;
  std::vector<double> cpu(model_dirs.size(), 0.0);
  ParallelFor(static_cast<int>(model_dirs.size()), threads, [&](int k) {
    const auto kk = static_cast<std::size_t>(k);
    const double t0 = ThreadCpuSeconds();
    LinearModel value_unused;
    DifferentiateAlong(m, design, trim, sensitivity, model_dirs[kk], samples, value_unused,
                       out.derivatives[model_slot[kk]]);
    cpu[kk] = ThreadCpuSeconds() - t0;
  });
  for (double c : cpu) out.cpu_seconds += c;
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
