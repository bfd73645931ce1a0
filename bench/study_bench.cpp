// Benchmarks of a trade study's parts (README "Trade studies"): the cost of one point (a full
// evaluation of the standard problem, what a study's throughput is made of), what the study layer
// adds to it (drawing a point, formatting its CSV row, writing it with the periodic fsync), and
// drawing a large Latin hypercube.
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <cstdlib>
#include <string>

#include "core/optimize/study.hpp"
#include "sessions/spec_file.hpp"
#include "sessions/study_file.hpp"

namespace rotorhq {
namespace {

// The 400-point grid of the README's scaling figures.
StudySpec Grid() {
  return {.name = "map",
          .kind = StudyKind::kGrid,
          .variables = {{"k_beta", 50000, 110000, 20}, {"k_zeta", 100000, 200000, 20}},
          .parameters = {},
          .csv = "map.csv"};
}

Problem StandardProblem() {
  Problem p;
  p.charts = sessions::LoadBuiltInSpec();
  p.constraints = StandardConstraints();
  return p;
}

void BM_StudyPoint(benchmark::State& state) {
  const Problem p = StandardProblem();
  const StudyPlan plan(Grid(), DesignBounds::Default());
  long long i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(
        RunStudyPoint(p, DefaultDesign(), DesignBounds::Default(), {}, plan, i++ % plan.size()));
  }
}
BENCHMARK(BM_StudyPoint)->Unit(benchmark::kMillisecond)->Iterations(20);

// What the study layer adds to a point besides its evaluation: the inputs, the row's text, and its
// write to the CSV (fsync at most once a second).
void BM_StudyRowOverhead(benchmark::State& state) {
  const Problem p = StandardProblem();
  const StudyPlan plan(Grid(), DesignBounds::Default());
  StudyRow row = RunStudyPoint(p, DefaultDesign(), DesignBounds::Default(), {}, plan, 7);
  char dir[] = "/tmp/rotorhq_study_bench_XXXXXX";
  if (!::mkdtemp(dir)) {
    state.SkipWithError("mkdtemp failed");
    return;
  }
  const std::string path = std::string(dir) + "/rows.csv";
  {
    sessions::StudyCsvWriter w(path, StudyCsvHeader(plan.spec(), p), plan,
                               sessions::StudyCsvMode::kNew, "bench");
    long long i = 0;
    for (auto _ : state) {
      row.index = i % plan.size();
      row.inputs = plan.Inputs(row.index);
      w.Append(row.index, StudyCsvLine(row));
      ++i;
    }
  }
  std::remove(path.c_str());
  std::remove((path + ".basis").c_str());
  ::rmdir(dir);
}
BENCHMARK(BM_StudyRowOverhead)->Unit(benchmark::kMicrosecond)->Iterations(5000);

void BM_LatinHypercubePlan(benchmark::State& state) {
  StudySpec s = Grid();
  s.kind = StudyKind::kLhs;
  s.points = static_cast<int>(state.range(0));
  for (auto& v : s.variables) v.count = 0;
  for (auto _ : state) benchmark::DoNotOptimize(StudyPlan(s, DesignBounds::Default()).size());
}
BENCHMARK(BM_LatinHypercubePlan)->Arg(100000)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace rotorhq

BENCHMARK_MAIN();
