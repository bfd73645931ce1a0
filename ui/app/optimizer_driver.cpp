#include "ui/app/optimizer_driver.hpp"

#include <algorithm>

namespace rotorhq::ui {

std::string_view ToString(OptimizerState s) {
  switch (s) {
    case OptimizerState::kUnavailable:
      return "unavailable";
    case OptimizerState::kIdle:
      return "idle";
    case OptimizerState::kRunning:
      return "running";
    case OptimizerState::kStepping:
      return "stepping";
    case OptimizerState::kPaused:
      return "paused";
    case OptimizerState::kStopped:
      return "stopped";
    case OptimizerState::kConverged:
      return "converged";
    case OptimizerState::kFailed:
      return "failed";
  }
  return "?";
}

namespace {

class UnavailableOptimizer final : public OptimizerDriver {
 public:
  explicit UnavailableOptimizer(std::string reason) : reason_(std::move(reason)) {}
  bool available() const override { return false; }
  std::string unavailable_reason() const override { return reason_; }
  void Prepare(std::shared_ptr<const Problem>, const Design&, const DesignBounds&,
               const OptimizerSettings&, const std::vector<IterationRecord>&) override {}
  bool prepared() const override { return false; }
  void Step() override {}
  void Run() override {}
  void Pause() override {}
  void Stop() override {}
  OptimizerState state() const override { return OptimizerState::kUnavailable; }
  std::vector<OptimizerEvent> TakeEvents() override { return {}; }
  void SetWakeup(std::function<void()>) override {}

 private:
  std::string reason_;
};

}  // namespace

SessionCounts CountsSoFar(const std::vector<IterationRecord>& history) {
  SessionCounts c;
  for (const auto& h : history) {
    if (h.accepted && h.kind == "iteration") c.k = std::max(c.k, h.k);
    if (h.kind == "iteration" || h.kind == "rejected") {
      c.function_evaluations = std::max(c.function_evaluations, h.function_evaluations);
      c.gradient_evaluations = std::max(c.gradient_evaluations, h.gradient_evaluations);
    }
  }
  return c;
}

std::unique_ptr<OptimizerDriver> MakeUnavailableOptimizer(std::string reason) {
  return std::make_unique<UnavailableOptimizer>(std::move(reason));
}

}  // namespace rotorhq::ui
