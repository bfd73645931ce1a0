#pragma once
/// \file
/// A session's study as the workbench shows it: its CSV read into columns once (StudyTable), and
/// the study view of one of its constraints (MakeStudyView, ui/render/snapshot.hpp's StudyView).

#include <string>
#include <vector>

#include "core/design/design.hpp"
#include "sessions/session.hpp"
#include "ui/render/snapshot.hpp"

namespace rotorhq::ui {

struct StudyTable {
  std::vector<long long> index;          ///< per row, the point's index
  std::vector<std::string> inputs;       ///< the CSV's input columns
  std::vector<std::string> constraints;  ///< the ids of its g: columns
  std::vector<std::vector<double>> x;    ///< per row, the inputs
  std::vector<std::vector<double>> g;    ///< per row, per constraint (NaN: none)
  std::vector<std::vector<int>> level;   ///< per row, per constraint (0: none)
  std::vector<double> objective;         ///< per row (NaN: not evaluated)
  std::vector<std::string> status;       ///< per row
  std::string error;                     ///< why there is no table (no CSV yet, unreadable, ...)
  nlohmann::json summary;                ///< sessions::StudySummary of these rows (with `spec`)
};

/// Reads `csv_path` (the study's CSV on disk); with `spec`, checks that the CSV is that study's
/// (its inputs) and summarizes its rows as a run would. Never throws: a missing, unreadable or
/// foreign file is `error`.
StudyTable LoadStudyTable(const std::string& csv_path, const StudySpec* spec = nullptr);

/// The CSV of `study` on disk: its csv relative to the folder of the session file `session_path`.
std::string StudyCsvPath(const sessions::SessionStudy& study, const std::string& session_path);

/// The view of `study` (number `index` of `count`) showing constraint `constraint` of the table
/// (-1: the objective), with `current` the design now.
StudyView MakeStudyView(const StudyTable& table, const sessions::SessionStudy& study, int index,
                        int count, int constraint, const Design& current);

}  // namespace rotorhq::ui
