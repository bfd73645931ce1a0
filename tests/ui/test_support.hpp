#pragma once
// Helpers for the workbench tests: the built-in charts, a real evaluation of the default design
// (computed once per test program), and a synchronous Evaluator that runs the real Evaluate() when
// asked to.

#include <map>
#include <memory>
#include <set>

#include "core/design/problem.hpp"
#include "sessions/spec_file.hpp"
#include "ui/app/eval_worker.hpp"

namespace rotorhq::ui::testing {

inline const hq::ChartSet& BuiltInCharts() {
  static const hq::ChartSet charts = sessions::LoadBuiltInSpec();
  return charts;
}

inline std::shared_ptr<const Evaluation> EvaluateCached(const Problem& problem, const Design& d) {
  // Evaluations of the same design and constraint settings are reused across the tests of one
  // program (each takes ~0.1 s).
  struct Key {
    Design design;
    ConstraintClasses classes;
    std::set<std::string, std::less<>> off;
    double margin = 0;
    bool operator==(const Key&) const = default;
  };
  static std::vector<std::pair<Key, std::shared_ptr<const Evaluation>>> cache;
  const ConstraintSettings& cs = problem.settings.constraints;
  const Key key{d, cs.classes, cs.off, cs.design_margin};
  for (const auto& [k, ev] : cache)
    if (k == key) return ev;
  auto ev = std::make_shared<const Evaluation>(Evaluate(problem, d));
  cache.emplace_back(key, ev);
  return ev;
}

inline std::shared_ptr<const Evaluation> DefaultEvaluation() {
  Problem p;
  p.charts = BuiltInCharts();
  return EvaluateCached(p, DefaultDesign());
}

/// Requests are held until RunPending(), which evaluates the latest one for real (newest wins, like
/// the worker); `requests` counts what was asked.
class SyncEvaluator final : public Evaluator {
 public:
  void Request(EvaluationRequest r) override {
    ++requests;
    pending_ = std::move(r);
  }
  std::vector<EvaluationResult> TakeResults() override {
    std::vector<EvaluationResult> out;
    out.swap(results_);
    return out;
  }
  std::optional<Design> InFlight() const override {
    if (pending_) return pending_->design;
    return std::nullopt;
  }
  std::string Activity() const override { return pending_ ? "evaluating " + pending_->label : ""; }
  double BusySeconds() const override { return 0.0; }
  /// Evaluates the waiting request; false when there is none.
  bool RunPending() {
    if (!pending_) return false;
    EvaluationResult r;
    r.design = pending_->design;
    r.problem = pending_->problem;
    r.tag = pending_->tag;
    r.evaluation = EvaluateCached(*pending_->problem, pending_->design);
    results_.push_back(std::move(r));
    pending_.reset();
    return true;
  }
  int requests = 0;

 private:
  std::optional<EvaluationRequest> pending_;
  std::vector<EvaluationResult> results_;
};

}  // namespace rotorhq::ui::testing
