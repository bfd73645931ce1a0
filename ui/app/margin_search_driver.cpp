#include "ui/app/margin_search_driver.hpp"

#include <mutex>

namespace rotorhq::ui {
namespace {

// Core's MarginSearchWorker behind the interface; only the wake-up is held here (the worker takes
// it with each Start).
class CoreMarginSearchDriver final : public MarginSearchDriver {
 public:
  void Start(std::shared_ptr<const Problem> problem, const Design& start,
             const OptimizerSettings& settings, const DesignBounds& bounds,
             const MarginSearchOptions& options) override {
    worker_.Start(std::move(problem), start, settings, bounds, options, [this] {
      std::function<void()> wake;
      {
        std::lock_guard lock(mutex_);
        wake = wakeup_;
      }
      if (wake) wake();
    });
  }
  void Cancel() override { worker_.Cancel(); }
  bool running() const override { return worker_.running(); }
  std::vector<MarginTrial> progress() const override { return worker_.progress(); }
  std::optional<MarginSearchResult> result() const override { return worker_.result(); }
  void SetWakeup(std::function<void()> wakeup) override {
    std::lock_guard lock(mutex_);
    wakeup_ = std::move(wakeup);
  }

 private:
  std::mutex mutex_;
  std::function<void()> wakeup_;
  MarginSearchWorker worker_;  // last: joined (in its destructor) before the wake-up goes
};

}  // namespace

std::unique_ptr<MarginSearchDriver> MakeCoreMarginSearchDriver() {
  return std::make_unique<CoreMarginSearchDriver>();
}

}  // namespace rotorhq::ui
