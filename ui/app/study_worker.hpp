#pragma once
/// \file
/// A session's study run from the workbench (T, then r) on a thread of its own, its points spread
/// over the machine's cores (core/model/parallel_for.hpp) and written to the study's CSV as they
/// finish (sessions/study_file.hpp: resumable, nothing lost when the workbench is closed or killed).

#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "core/design/problem.hpp"
#include "core/optimize/settings.hpp"
#include "sessions/session.hpp"

namespace rotorhq::ui {

class StudyWorker {
 public:
  StudyWorker() = default;
  /// Stops a run (the rows written so far stay in the CSV) and waits for its thread.
  ~StudyWorker();
  StudyWorker(const StudyWorker&) = delete;
  StudyWorker& operator=(const StudyWorker&) = delete;

  /// Starts `study` (continuing the rows its CSV `csv_path` already has, when they were computed
  /// for the same `basis`, sessions::StudyBasis) for `problem` around `design`; `tag` comes back
  /// with the result. An error sentence, and nothing started, when a run
  /// is in progress or the study or its CSV cannot be used (another study's rows, ...).
  std::optional<std::string> Start(sessions::SessionStudy study, std::string csv_path,
                                   std::shared_ptr<const Problem> problem, Design design,
                                   DesignBounds bounds, OptimizerSettings settings,
                                   std::string basis, std::uint64_t tag);
  bool running() const { return running_.load(); }
  /// Asks the run to stop after the points in progress.
  void Stop() { stop_.store(true); }

  struct Progress {
    std::string name;
    long long done = 0;   ///< points in the CSV
    long long total = 0;  ///< points of the study
    double seconds = 0;   ///< since the start
  };
  Progress progress() const;

  struct Finished {
    sessions::SessionStudy study;  ///< with its new summary
    std::string error;             ///< why the run ended early, if it did
    bool complete = false;
    long long computed = 0;
    double seconds = 0;
    std::uint64_t tag = 0;
  };
  /// The run that ended since the last call, if any.
  std::optional<Finished> TakeFinished();

 private:
  void Join();
  std::thread thread_;
  std::atomic<bool> running_{false};
  std::atomic<bool> stop_{false};
  std::atomic<long long> done_{0};
  long long total_ = 0;
  std::string name_;
  std::chrono::steady_clock::time_point start_;
  mutable std::mutex m_;
  std::optional<Finished> finished_;
};

}  // namespace rotorhq::ui
