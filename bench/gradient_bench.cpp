// Benchmarks of the gradient methods: one gradient component of the roll quickness constraint
// per method (excluding the perturbed trim + linearization, which the paper assumes available), the
// perturbed trim + linearization itself, and a whole 9-variable gradient per method.
#include <benchmark/benchmark.h>
#include <fmt/format.h>

#include "core/design/design_model.hpp"
#include "core/design/gradient.hpp"
#include "sessions/spec_file.hpp"

namespace rotorhq {
namespace {

struct Setup {
  Problem problem;
  Evaluation base;
  Design perturbed;
  TrimResult perturbed_trim;
  Linearization perturbed_lin;
  Setup() : problem(MakeProblem(Aircraft{}, ProblemSettings{}, sessions::LoadBuiltInSpec())) {
    base = Evaluate(problem, DefaultDesign());
    perturbed = base.design;
    perturbed[kRollPole] *= 1.001;
    const ModelParameters m = BuildModelParameters(problem.aircraft, perturbed);
    perturbed_trim = Trim(m, problem.condition);
    perturbed_lin = Linearize(m, perturbed_trim);
  }
};
const Setup& S() {
  static const Setup s;
  return s;
}

// Full: perturbed trim + nonlinear roll manoeuvre.
void BM_ComponentFull(benchmark::State& state) {
  const auto& s = S();
  const ManeuverSettings& ms = s.problem.settings.maneuvers;
  SimulationOptions so = ManeuverSimulationOptions(ms);
  so.watch = QuicknessSignals(kLateral);
  for (auto _ : state) {
    const ModelParameters m = BuildModelParameters(s.problem.aircraft, s.perturbed);
    const TrimResult t = Trim(m, s.problem.condition);
    const SimulationResult r = SimulateNonlinear(m, t, {ManeuverInput(ms, kLateral)}, so,
                                                 &s.base.linearization.closed_loop.A);
    benchmark::DoNotOptimize(hq::ComputeQuickness(r.extrema[0], r.extrema[1], t.state[kPhi]));
  }
}
BENCHMARK(BM_ComponentFull)->Unit(benchmark::kMillisecond);

// Low-order: the perturbed low-order model and its manoeuvre, warm-started like the gradient does.
void BM_ComponentLowOrder(benchmark::State& state) {
  const auto& s = S();
  const auto method = static_cast<GradientMethod>(state.range(0));
  state.SetLabel(std::string(ToString(method)));
  GradientOptions o;
  const QuicknessLeg leg = LegOf(kRollQuickness);
  const LowOrderPoint base =
      LowOrderChartPoint(s.base.linearization.closed_loop, method, leg, s.problem, o, nullptr);
  for (auto _ : state) {
    benchmark::DoNotOptimize(
        LowOrderChartPoint(s.perturbed_lin.closed_loop, method, leg, s.problem, o, &base));
  }
}
BENCHMARK(BM_ComponentLowOrder)
    ->Arg(static_cast<int>(GradientMethod::kTf3))
    ->Arg(static_cast<int>(GradientMethod::kTf21))
    ->Arg(static_cast<int>(GradientMethod::kTf31))
    ->Arg(static_cast<int>(GradientMethod::kSs4))
    ->Arg(static_cast<int>(GradientMethod::kSs10))
    ->Unit(benchmark::kMicrosecond);

void BM_PerturbedTrimAndLinearization(benchmark::State& state) {
  const auto& s = S();
  for (auto _ : state) {
    const ModelParameters m = BuildModelParameters(s.problem.aircraft, s.perturbed);
    const TrimResult t = Trim(m, s.problem.condition);
    benchmark::DoNotOptimize(Linearize(m, t));
  }
}
BENCHMARK(BM_PerturbedTrimAndLinearization)->Unit(benchmark::kMillisecond);

// A whole 10-variable gradient of the roll quickness constraint (second argument 0), or every
// gradient the optimizer needs, all constraints and the objective (1); perturbed trims and
// linearizations included, since the set starts empty.
void BM_WholeGradient(benchmark::State& state) {
  const auto& s = S();
  const auto method = static_cast<GradientMethod>(state.range(0));
  const bool all = state.range(1) != 0;
  state.SetLabel(fmt::format("{}{}", ToString(method), all ? ", all gradients" : ""));
  for (auto _ : state) {
    PerturbationSet set(s.problem, s.base, GradientOptions{});
    if (all)
      benchmark::DoNotOptimize(ComputeProblemGradient(set, method, method));
    else
      benchmark::DoNotOptimize(QuicknessConstraintGradient(set, kRollQuickness, method));
  }
}
BENCHMARK(BM_WholeGradient)
    ->ArgsProduct({{static_cast<int>(GradientMethod::kExact), static_cast<int>(GradientMethod::kFull),
                    static_cast<int>(GradientMethod::kTf3)},
                   {0, 1}})
    ->Args({static_cast<int>(GradientMethod::kTf31), 0})
    ->Args({static_cast<int>(GradientMethod::kSs10), 0})
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3);

// One full evaluation of the default design (trim, linearization, modes, both manoeuvres, every
// constraint): the unit the exact gradient's cost is compared with. Arg: EvaluateOptions::threads
// (1: the manoeuvres one after another; 2: over two threads, as the optimizer's candidates).
void BM_FullEvaluation(benchmark::State& state) {
  const auto& s = S();
  EvaluateOptions eo;
  eo.threads = static_cast<int>(state.range(0));
  for (auto _ : state) benchmark::DoNotOptimize(Evaluate(s.problem, s.base.design, eo));
}
BENCHMARK(BM_FullEvaluation)
    ->Arg(1)
    ->Arg(2)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond)
    ->Iterations(5);

// The exact gradients of every linearization constraint (bandwidth, phase delay, stability,
// attitude hold) for all 10 variables: the trim sensitivities (argument 1) or not (0, as the
// optimizer has them from its sensitivity runs), the jets of jets on 2 threads, the eigenvalue and
// bandwidth derivatives and the holds' directional differences.
void BM_ExactLinearization(benchmark::State& state) {
  const auto& s = S();
  const ModelParameters m = BuildModelParameters(s.problem.aircraft, s.base.design);
  const TrimSensitivity ts = TrimSensitivities(m, SeededDesignParameters(s.base.design), s.base.trim);
  for (auto _ : state) {
    benchmark::DoNotOptimize(
        ExactLinearizationGradients(s.problem, s.base, {}, state.range(0) ? nullptr : &ts));
  }
}
BENCHMARK(BM_ExactLinearization)->Arg(0)->Arg(1)->UseRealTime()->Unit(benchmark::kMillisecond);

// The jets of jets alone: the closed loop and its derivatives along the 10 design variables.
void BM_LinearizationSensitivity(benchmark::State& state) {
  const auto& s = S();
  const ModelParameters m = BuildModelParameters(s.problem.aircraft, s.base.design);
  const auto seeded = SeededDesignParameters(s.base.design);
  const TrimSensitivity ts = TrimSensitivities(m, seeded, s.base.trim);
  const std::vector<int> all = {0, 1, 2, 3, 4, 5, 6, 7, 8, 9};
  for (auto _ : state) {
    benchmark::DoNotOptimize(ClosedLoopLinearizationSensitivity(
        m, seeded, s.base.trim, ts, all, 0, static_cast<int>(state.range(0))));
  }
}
BENCHMARK(BM_LinearizationSensitivity)->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);


}  // namespace
}  // namespace rotorhq

BENCHMARK_MAIN();
