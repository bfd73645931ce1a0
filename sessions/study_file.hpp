#pragma once
/// \file
/// A study's CSV (one row per point, core/optimize/study.hpp's StudyCsvLine) as a run writes it,
/// and the summary a session keeps of it.
///
/// Nothing is lost: each row is written to the file as soon as it is computed (one write of the
/// whole line, so a killed process leaves at most a torn last line), and the file is fsync'ed
/// with a row when a second has passed since the last sync, and at the end: a power cut loses at
/// most the rows written since the last sync. A run
/// resumed with --resume reads the rows already there (a torn last line is dropped), checks that
/// they belong to this study (the same header; each row's inputs those the study draws for its
/// index) and skips their points. At the end the rows are sorted by index and the file is replaced
/// atomically, so the finished CSV does not depend on the order the points finished in (threads,
/// MPI ranks) and two runs of a study give the same bytes.

#include <functional>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "core/optimize/study.hpp"
#include "sessions/session.hpp"

namespace rotorhq::sessions {

/// What to do with a CSV that already has rows.
enum class StudyCsvMode {
  kNew,        ///< refuse (FileError: "... has N rows; --resume continues it, --overwrite ...")
  kResume,     ///< keep its rows and skip their points
  kOverwrite,  ///< start again (the file is emptied)
};

/// The rows of a CSV, its header first.
struct StudyCsvRows {
  std::string header;
  std::vector<std::string> lines;  ///< without the newline; a torn last line is not among them
  bool torn_last_line = false;
};

/// What a study's rows depend on besides the study's own description: the session's aircraft,
/// design, bounds, problem settings and (for multi-start) optimizer settings, and the text of its
/// custom spec file (`session_path` locates it), as a 64-bit hash in hex.
std::string StudyBasis(const Session& session, const StudySpec& spec,
                       const std::string& session_path);

/// Reads the study CSV `path` (FileError if it cannot be read).
StudyCsvRows ReadStudyCsv(const std::string& path);

/// Appends a run's rows to its CSV. Not thread-safe: one writer (the thread or rank that gathers).
class StudyCsvWriter {
 public:
  /// Opens `path` for the study whose header is `header`, `plan` its points. Throws FileError with
  /// one sentence: a CSV with rows and kNew; a header that is not this study's; a row whose index
  /// is out of range or given twice, or whose inputs are not the ones the study draws for it (line
  /// number given); a file that cannot be created, or that another process is writing (an advisory
  /// lock is held while the writer lives).
  /// `basis` says what the rows are computed for (StudyBasis): kept beside the CSV as
  /// CSV.basis; resuming rows computed for another basis is refused.
  StudyCsvWriter(std::string path, std::string header, const StudyPlan& plan, StudyCsvMode mode,
                 std::string basis);
  ~StudyCsvWriter();
  StudyCsvWriter(const StudyCsvWriter&) = delete;
  StudyCsvWriter& operator=(const StudyCsvWriter&) = delete;

  /// The points the file already has (resume).
  const std::set<long long>& done() const { return done_; }
  /// Rows kept from an earlier run, and whether its torn last line was dropped.
  std::size_t resumed_rows() const { return resumed_; }
  bool dropped_torn_line() const { return dropped_torn_; }

  /// Writes one row (a StudyCsvLine) and, when a second has passed since the last one, fsyncs.
  /// Throws FileError when the write fails (disk full).
  void Append(long long index, const std::string& line);
  /// Sorts the rows by index and replaces the file atomically (fsync'ed). Returns the rows.
  StudyCsvRows Finish();

 private:
  void Load(const StudyPlan& plan, StudyCsvMode mode);
  void OpenForAppend(bool truncate);
  void Sync();
  std::string path_;
  std::string header_;
  std::string basis_;
  std::string failure_;  // a write failed: no further row is written
  int fd_ = -1;
  int lock_fd_ = -1;
  std::set<long long> done_;
  std::size_t resumed_ = 0;
  bool dropped_torn_ = false;
  double last_sync_ = 0;
};

/// What a finished (or stopped) run found, for the session's "studies" entry: points planned and
/// done, rows by status, feasible and Level 1 rows, the best feasible objective (index and
/// inputs), per constraint the range of g and the share of rows outside Level 1 (Monte Carlo: the
/// probability of leaving Level 1), for grid and lhs a sensitivity ranking of the objective and of
/// every constraint (standardized regression coefficients of g on the inputs), for multistart the
/// number of feasible optima and the best final design, and the run's wall time and processes.
struct StudyRunInfo {
  double wall_s = 0;
  int processes = 1;
  int threads = 1;
  std::string csv_path;  ///< as the session names it
};
nlohmann::json StudySummary(const StudySpec& spec, long long planned, const StudyCsvRows& rows,
                            const StudyRunInfo& info);

}  // namespace rotorhq::sessions
