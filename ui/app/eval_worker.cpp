#include "ui/app/eval_worker.hpp"

#include <exception>

namespace rotorhq::ui {

EvalWorker::EvalWorker(std::shared_ptr<const ResponseOverlay> overlay, std::function<void()> wakeup)
    : overlay_(std::move(overlay)), wakeup_(std::move(wakeup)), thread_([this] { Loop(); }) {}

EvalWorker::~EvalWorker() {
  {
    std::lock_guard lock(mu_);
    stop_ = true;
    cancel_ = true;
  }
  cv_.notify_all();
  thread_.join();
}

void EvalWorker::Request(EvaluationRequest r) {
  {
    std::lock_guard lock(mu_);
    if (running_ && running_->design == r.design && running_->problem == r.problem &&
        running_->tag == r.tag && !cancel_) {
      pending_.reset();  // what is running already is what is wanted
      return;
    }
    if (running_) cancel_ = true;
    pending_ = std::move(r);
    requested_ = std::chrono::steady_clock::now();
  }
  cv_.notify_all();
}

std::vector<EvaluationResult> EvalWorker::TakeResults() {
  std::lock_guard lock(mu_);
  std::vector<EvaluationResult> out;
  out.swap(results_);
  return out;
}

std::optional<Design> EvalWorker::InFlight() const {
  std::lock_guard lock(mu_);
  if (pending_) return pending_->design;
  if (running_ && !cancel_) return running_->design;
  return std::nullopt;
}

std::string EvalWorker::Activity() const {
  std::lock_guard lock(mu_);
  const auto& r = pending_ ? pending_ : running_;
  if (!r) return "";
  return r->label.empty() ? std::string("evaluating") : "evaluating " + r->label;
}

double EvalWorker::BusySeconds() const {
  std::lock_guard lock(mu_);
  if (!running_ && !pending_) return 0.0;
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - requested_).count();
}

void EvalWorker::Loop() {
  for (;;) {
    EvaluationRequest job;
    {
      std::unique_lock lock(mu_);
      running_.reset();
      cv_.wait(lock, [&] { return stop_ || pending_.has_value(); });
      if (stop_) return;
      job = std::move(*pending_);
      pending_.reset();
      running_ = job;
      cancel_ = false;
      started_ = std::chrono::steady_clock::now();
      ++started_count_;
    }
    EvaluationResult result;
    result.design = job.design;
    result.problem = job.problem;
    result.tag = job.tag;
    result.overlay_roll = job.settings.roll_quickness_gradient;
    result.overlay_pitch = job.settings.pitch_quickness_gradient;
    bool was_cancelled = false;
    try {
      EvaluateOptions opts;
      opts.progress = [this](double, double) { return !cancel_.load(std::memory_order_relaxed); };
      opts.threads = kEvaluationThreads;
      auto ev = std::make_shared<Evaluation>(Evaluate(*job.problem, job.design, opts));
      was_cancelled = ev->status == EvaluationStatus::kCancelled || cancel_;
      if (!was_cancelled && ev->ok() && overlay_) {
        result.overlay = overlay_->Compute(*job.problem, *ev, job.settings);
        result.overlay_done = true;
      }
      result.evaluation = std::move(ev);
    } catch (const std::exception& e) {
      // Never let an exception end the thread: it is reported as the result's error sentence.
      result.error = e.what();
    }
    {
      // The result and the end of the job are published together, so that no one sees a finished
      // result while the job still looks in flight.
      std::lock_guard lock(mu_);
      running_.reset();
      if (was_cancelled) {
        ++cancelled_;
      } else {
        results_.push_back(std::move(result));
        ++finished_;
      }
    }
    if (!was_cancelled && wakeup_) wakeup_();
  }
}

}  // namespace rotorhq::ui
