#include "src/reproduce/context.hpp"

#include <unistd.h>

#include <chrono>

#include "core/model/parallel_for.hpp"
#include "src/cli_common.hpp"

namespace rotorhq::cli::reproduce {

EffortGradient ParseEffortGradientOrThrow(const std::string& name) {
  const auto e = ParseEffortGradient(name);
  if (!e) {
    throw UsageError(
        fmt::format("unknown --effort-gradient '{}'; use nonlinear or linearized.", name));
  }
  return *e;
}

int OptimizationRun::AcceptedIterations() const {
  int n = 0;
  for (const auto& r : optimizer->history()) n += r.accepted ? 1 : 0;
  return n - 1;
}

std::vector<IterationRecord> OptimizationRun::Accepted() const {
  std::vector<IterationRecord> out;
  for (const auto& r : optimizer->history()) {
    if (r.accepted) out.push_back(r);
  }
  return out;
}

Context::Context(ReproduceOptions o, Case c, Problem p)
    : options(std::move(o)),
      the_case(std::move(c)),
      problem(std::move(p)),
      weighting(options.fit_weighting ? ParseFitWeightingOrThrow(*options.fit_weighting)
                                      : the_case.session.optimizer.fit_weighting),
      effort_gradient(options.effort_gradient ? ParseEffortGradientOrThrow(*options.effort_gradient)
                                              : the_case.session.optimizer.effort_gradient),
      tty_(isatty(STDERR_FILENO) != 0) {}

GradientOptions Context::MakeGradientOptions() const {
  return rotorhq::MakeGradientOptions(SettingsFor(GradientMethod::kFull), DesignBounds::Default());
}

OptimizerSettings Context::SettingsFor(GradientMethod m) const {
  OptimizerSettings s;
  s.algorithm = Algorithm::kSlsqp;
  s.roll_quickness_gradient = s.pitch_quickness_gradient = m;
  s.fit_weighting = weighting;
  s.effort_gradient = effort_gradient;
  s.max_iterations = options.quick ? 3 : 40;
  s.use_move_limits = true;
  s.move_limit_fraction = 0.4;
  return s;
}

void Context::Progress(const std::string& text) {
  if (!tty_) return;
  std::lock_guard<std::mutex> lock(progress_mutex_);
  fmt::print(stderr, "\r\033[K{}", text);
  std::fflush(stderr);
  progress_shown_ = true;
}

void Context::ClearProgress() {
  std::lock_guard<std::mutex> lock(progress_mutex_);
  if (progress_shown_) fmt::print(stderr, "\r\033[K");
  progress_shown_ = false;
}

const Evaluation& Context::Baseline() {
  if (!baseline_) {
    const double t0 = ThreadCpuSeconds();
    baseline_ = Evaluate(problem, the_case.design());
    baseline_cpu_s_ = ThreadCpuSeconds() - t0;
    if (!baseline_->ok()) {
      throw NumericalError("the default design cannot be evaluated: " + baseline_->message + ".");
    }
  }
  return *baseline_;
}

OptimizationRun& Context::Run(GradientMethod m, int iterations) {
  OptimizationRun* r = nullptr;
  {
    std::lock_guard<std::mutex> lock(runs_mutex_);
    auto& slot = runs_[m];
    if (!slot) {
      slot = std::make_unique<OptimizationRun>();
      slot->method = m;
    }
    r = slot.get();
  }
  Advance(*r, iterations);
  return *r;
}

void Context::FinishRuns(const std::vector<GradientMethod>& methods) {
  ParallelFor(static_cast<int>(methods.size()), options.threads,
              [&](int i) { Run(methods[static_cast<std::size_t>(i)], -1); });
}

std::vector<const OptimizationRun*> Context::Table2Runs() {
  FinishRuns({kTable2Methods.begin(), kTable2Methods.end()});
  std::vector<const OptimizationRun*> runs;
  for (GradientMethod m : kTable2Methods) runs.push_back(&Run(m, -1));
  return runs;
}

void Context::Write(const std::string& name, const std::string& text) {
  const std::string path = options.out + "/" + name;
  WriteFileAtomically(path, text, options.force);
  files.push_back(path);
}

void Context::Advance(OptimizationRun& r, int iterations) {
  const auto w0 = std::chrono::steady_clock::now();
  const double c0 = ThreadCpuSeconds();
  auto worker_cpu = [](const Optimizer& o) {
    return o.summary().gradient_worker_cpu_s + o.summary().evaluation_worker_cpu_s;
  };
  const double worker0 = r.optimizer ? worker_cpu(*r.optimizer) : 0.0;
  if (!r.optimizer) {
    r.optimizer = std::make_unique<Optimizer>(problem, the_case.design(), SettingsFor(r.method));
  }
  Optimizer& opt = *r.optimizer;
  while (!opt.done() && (iterations < 0 || r.AcceptedIterations() < iterations)) {
    const auto rec = opt.Step();
    if (!rec) break;
    Progress(fmt::format("optimization with {} gradients: iteration {}, objective {:.4f}, {}",
                         ToString(r.method), rec->k, rec->objective,
                         rec->feasible ? "feasible" : "infeasible"));
  }
  r.wall_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
  // The stepping thread's CPU time and that of the threads its gradients and evaluations started.
  r.cpu_s += ThreadCpuSeconds() - c0 + (worker_cpu(opt) - worker0);
}

}  // namespace rotorhq::cli::reproduce
