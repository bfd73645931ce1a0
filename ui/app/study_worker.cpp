#include "ui/app/study_worker.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <vector>

#include "core/model/parallel_for.hpp"
#include "core/optimize/study.hpp"
#include "sessions/study_file.hpp"

namespace rotorhq::ui {

StudyWorker::~StudyWorker() {
  Stop();
  Join();
}

void StudyWorker::Join() {
  if (thread_.joinable()) thread_.join();
}

std::optional<std::string> StudyWorker::Start(sessions::SessionStudy study, std::string csv_path,
                                              std::shared_ptr<const Problem> problem,
                                              Design design, DesignBounds bounds,
                                              OptimizerSettings settings, std::string basis,
                                              std::uint64_t tag) {
  if (running()) return std::string("a study is running; x stops it first");
  Join();
  std::shared_ptr<StudyPlan> plan;
  std::shared_ptr<sessions::StudyCsvWriter> writer;
  try {
    plan = std::make_shared<StudyPlan>(study.spec, bounds);
    writer = std::make_shared<sessions::StudyCsvWriter>(
        csv_path, StudyCsvHeader(study.spec, *problem), *plan, sessions::StudyCsvMode::kResume,
        std::move(basis));
  } catch (const std::exception& e) {
    return std::string(e.what());
  }
  std::vector<long long> todo;
  for (long long i = 0; i < plan->size(); ++i) {
    if (!writer->done().count(i)) todo.push_back(i);
  }
  stop_.store(false);
  done_.store(static_cast<long long>(writer->done().size()));
  total_ = plan->size();
  name_ = study.spec.name;
  start_ = std::chrono::steady_clock::now();
  {
    std::lock_guard<std::mutex> l(m_);
    finished_.reset();
  }
  running_.store(true);
  thread_ = std::thread([this, study = std::move(study), csv_path, problem, design, bounds,
                         settings, tag, plan, writer, todo = std::move(todo)]() mutable {
    Finished f;
    f.tag = tag;
    std::mutex write;
    const int threads = std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
    std::atomic<long long> computed{0};
    ParallelFor(static_cast<int>(todo.size()), threads, [&](int k) {
      if (stop_.load()) return;
      const long long i = todo[static_cast<std::size_t>(k)];
      const std::string line =
          StudyCsvLine(RunStudyPoint(*problem, design, bounds, settings, *plan, i));
      std::lock_guard<std::mutex> l(write);
      if (!f.error.empty()) return;
      try {
        writer->Append(i, line);
        ++done_;
        ++computed;
      } catch (const std::exception& e) {
        f.error = e.what();
        stop_.store(true);
      }
    });
    f.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    f.computed = computed.load();
    f.study = std::move(study);
    try {
      const sessions::StudyCsvRows rows = writer->Finish();
      f.complete = static_cast<long long>(rows.lines.size()) == plan->size();
      sessions::StudyRunInfo info{f.seconds, 1, threads, f.study.spec.csv};
      f.study.summary = sessions::StudySummary(f.study.spec, plan->size(), rows, info);
    } catch (const std::exception& e) {
      if (f.error.empty()) f.error = e.what();
    }
    writer.reset();  // releases the CSV's lock
    {
      std::lock_guard<std::mutex> l(m_);
      finished_ = std::move(f);
    }
    running_.store(false);
  });
  return std::nullopt;
}

StudyWorker::Progress StudyWorker::progress() const {
  Progress p;
  p.name = name_;
  p.done = done_.load();
  p.total = total_;
  p.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  return p;
}

std::optional<StudyWorker::Finished> StudyWorker::TakeFinished() {
  std::lock_guard<std::mutex> l(m_);
  auto f = std::move(finished_);
  finished_.reset();
  return f;
}

}  // namespace rotorhq::ui
