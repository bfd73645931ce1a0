// Benchmarks of the flight-dynamics core (targets on a 2-core machine: one RHS < 20 us, trim <
// 30 ms, linearization < 10 ms, a 6 s nonlinear roll-step manoeuvre < 50 ms), the cost of locating
// the quickness extrema exactly, and the attitude-hold check.
#include <benchmark/benchmark.h>

#include <numbers>

#include "core/analysis/linearize.hpp"
#include "core/analysis/modes.hpp"
#include "core/analysis/simulate.hpp"
#include "core/analysis/trim.hpp"
#include "core/design/design_model.hpp"
#include "core/hq/response_type.hpp"
#include "core/model/helicopter.hpp"

namespace rotorhq {
namespace {

struct Setup {
  ModelParameters m = BuildModelParameters(Aircraft{}, DefaultDesign());
  TrimResult trim = Trim(m, FlightCondition::Hover());
  Linearization lin = Linearize(m, trim);
};
const Setup& S() {
  static const Setup s;
  return s;
}

void BM_RightHandSide(benchmark::State& state) {
  const auto& s = S();
  StateVector x = s.trim.state;
  double psi = 0.0;
  for (auto _ : state) {
    psi += 0.01;
    benchmark::DoNotOptimize(ClosedLoopDerivatives(s.m, s.trim.Reference(), x, PilotInputs{}, psi));
  }
}
BENCHMARK(BM_RightHandSide)->Unit(benchmark::kMicrosecond);

void BM_Trim(benchmark::State& state) {
  const auto& s = S();
  for (auto _ : state) benchmark::DoNotOptimize(Trim(s.m, FlightCondition::Hover()));
}
BENCHMARK(BM_Trim)->Unit(benchmark::kMillisecond);

void BM_Linearize(benchmark::State& state) {
  const auto& s = S();
  for (auto _ : state) benchmark::DoNotOptimize(Linearize(s.m, s.trim));
}
BENCHMARK(BM_Linearize)->Unit(benchmark::kMillisecond);

// Eigen-decomposition of the 34-state closed loop and identification of the rotor groups, on its
// own and with continuation from the same design's modes (as every perturbed linearization of a
// gradient).
void BM_ClosedLoopModes(benchmark::State& state) {
  const auto& s = S();
  const ModeSet ref = ComputeModes(s.lin.closed_loop, s.m.omega_rad_s);
  ModeOptions o;
  if (state.range(0)) o.reference = &ref;
  for (auto _ : state)
    benchmark::DoNotOptimize(ComputeModes(s.lin.closed_loop, s.m.omega_rad_s, o));
}
BENCHMARK(BM_ClosedLoopModes)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

void BM_RollStep6s(benchmark::State& state) {
  const auto& s = S();
  SimulationOptions o;
  o.duration_s = 6.0;
  const std::vector<StepInput> in = {{kLateral, 20.0 * std::numbers::pi / 180, 0.0, 0.2}};
  for (auto _ : state)
    benchmark::DoNotOptimize(SimulateNonlinear(s.m, s.trim, in, o, &s.lin.closed_loop.A));
}
BENCHMARK(BM_RollStep6s)->Unit(benchmark::kMillisecond);

// The problem's roll manoeuvre (4 s, 200 Hz, relative tolerance 1e-8) without (0) and with (1) the
// exact location of the quickness extrema by CVODE's root finding: the price of exact extrema; and
// (2) with root finding and CVODE's Newton matrix from the exact Jacobian of the nonlinear model
// (automatic differentiation) instead of the constant trim Jacobian.
void BM_RollManeuver(benchmark::State& state) {
  const auto& s = S();
  SimulationOptions o;
  o.duration_s = 4.0;
  o.sample_rate_hz = 200.0;
  o.relative_tolerance = 1e-8;
  if (state.range(0)) {
    o.watch = {WatchedSignal::State(kPhi, kNumStates), WatchedSignal::State(kP, kNumStates)};
  }
  o.exact_jacobian = state.range(0) == 2;
  state.SetLabel(state.range(0) == 2   ? "with root finding, exact Jacobian (AD)"
                 : state.range(0) == 1 ? "with root finding"
                                       : "samples only");
  const std::vector<StepInput> in = {{kLateral, 20.0 * std::numbers::pi / 180, 0.0, 0.2}};
  for (auto _ : state)
    benchmark::DoNotOptimize(SimulateNonlinear(s.m, s.trim, in, o, &s.lin.closed_loop.A));
}
BENCHMARK(BM_RollManeuver)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);


// The response-type check of one axis on the 34-state closed loop.
void BM_AttitudeHold(benchmark::State& state) {
  const auto& s = S();
  for (auto _ : state) {
    benchmark::DoNotOptimize(hq::CheckAttitudeHold(s.lin.closed_loop, kLateral, kPhi, kPhiCmd));
  }
}
BENCHMARK(BM_AttitudeHold)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace rotorhq

BENCHMARK_MAIN();
