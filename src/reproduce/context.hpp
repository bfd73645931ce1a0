#pragma once
/// \file
/// The shared context of one `rotorhq reproduce` invocation: the options, the case and its problem,
/// the baseline evaluation, the optimization runs (made once, shared by every study that needs
/// them), the console and the output folder. Every study reads its inputs from here and writes its
/// results through it.

#include <fmt/format.h>

#include <array>
#include <cstdio>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/optimize/optimizer.hpp"
#include "src/case.hpp"
#include "src/report.hpp"

namespace rotorhq::cli::reproduce {

/// The studies a user can name, and `all`.
inline constexpr std::array<std::string_view, 9> kNames = {
    "table1", "fig2", "fig3", "table2", "fig4", "fig5", "fig6", "taylor", "all"};
/// The order of `all`: table2's runs serve figs 4-6, and the full run's first iterations give the
/// designs of fig2 and of the Taylor study, so every optimization runs once.
inline constexpr std::array<std::string_view, 8> kAllOrder = {"table1", "fig3", "table2", "fig4",
                                                              "fig5",   "fig6", "fig2",   "taylor"};

inline constexpr std::array<GradientMethod, 9> kAllMethods = {
    GradientMethod::kFull, GradientMethod::kFullCentral, GradientMethod::kTf3,
    GradientMethod::kTf21, GradientMethod::kTf31,        GradientMethod::kSs4,
    GradientMethod::kSs10, GradientMethod::kSs14,        GradientMethod::kExact};
inline constexpr std::array<GradientMethod, 5> kTable2Methods = {
    GradientMethod::kFull, GradientMethod::kTf3, GradientMethod::kTf21, GradientMethod::kTf31,
    GradientMethod::kExact};
inline constexpr std::array<GradientMethod, 6> kLowOrderMethods = {
    GradientMethod::kTf3, GradientMethod::kTf21, GradientMethod::kTf31,
    GradientMethod::kSs4, GradientMethod::kSs10, GradientMethod::kSs14};

struct ReproduceOptions {
  std::vector<std::string> names;
  std::string out = "reproduce-out";
  bool json = false;
  bool force = false;
  bool quick = false;
  int threads = 2;
  std::string session;  ///< the case to start from (default: the built-in bo105-hover)
  std::optional<std::string> fit_weighting;    ///< of the tf fits (default: the session's)
  std::optional<std::string> effort_gradient;  ///< of the optimizations (default: the session's)
};

/// The --effort-gradient value, or a UsageError naming the choices.
EffortGradient ParseEffortGradientOrThrow(const std::string& name);

/// One optimization run, advanced lazily and shared by every reproduction that needs it.
struct OptimizationRun {
  GradientMethod method = GradientMethod::kFull;
  std::unique_ptr<Optimizer> optimizer;
  double wall_s = 0;  ///< spent constructing and stepping this run
  double cpu_s = 0;   ///< CPU time of the thread(s) that stepped it and of those they started
  int AcceptedIterations() const;
  std::vector<IterationRecord> Accepted() const;
};

class Context {
 public:
  Context(ReproduceOptions o, Case c, Problem p);

  const ReproduceOptions options;
  const Case the_case;
  const Problem problem;
  const FitWeighting weighting;          ///< Eq. (7) weighting of every tf fit made here
  const EffortGradient effort_gradient;  ///< objective gradient of every optimization run here
  Json results = Json::object();
  std::vector<std::string> files;

  /// The gradient options of this run's optimizations (step, floor, fit weighting, default bounds).
  GradientOptions MakeGradientOptions() const;
  OptimizerSettings SettingsFor(GradientMethod m) const;

  /// Readable output (suppressed with --json).
  template <typename... Args>
  void Print(fmt::format_string<Args...> f, Args&&... args) {
    if (options.json) return;
    ClearProgress();
    fmt::print(f, std::forward<Args>(args)...);
    std::fflush(stdout);
  }
  /// A transient progress line on a terminal's stderr.
  void Progress(const std::string& text);
  void ClearProgress();

  /// The evaluation of the case's design (made once; a NumericalError if it fails).
  const Evaluation& Baseline();
  double baseline_cpu_s() const { return baseline_cpu_s_; }

  /// The run of method m with at least `iterations` accepted iterations (or ended); -1: to its end.
  OptimizationRun& Run(GradientMethod m, int iterations);
  /// Runs every method of `methods` to its end, `options.threads` at a time.
  void FinishRuns(const std::vector<GradientMethod>& methods);
  /// The table2 runs, each run to its end (in kTable2Methods order).
  std::vector<const OptimizationRun*> Table2Runs();

  /// Writes `name` in the output folder (atomically; refuses to replace unless --force).
  void Write(const std::string& name, const std::string& text);

 private:
  void Advance(OptimizationRun& r, int iterations);

  bool tty_;
  std::mutex progress_mutex_;
  bool progress_shown_ = false;
  std::optional<Evaluation> baseline_;
  double baseline_cpu_s_ = 0;
  mutable std::mutex runs_mutex_;
  std::map<GradientMethod, std::unique_ptr<OptimizationRun>> runs_;
};

}  // namespace rotorhq::cli::reproduce
