#pragma once
/// \file
/// Small helpers shared by the command-line reports: JSON of core types and of history records,
/// safe file output.

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>

#include "core/analysis/linear_model.hpp"
#include "core/analysis/modes.hpp"
#include "core/analysis/trim.hpp"
#include "core/design/design.hpp"
#include "core/design/problem.hpp"
#include "core/model/units.hpp"
#include "core/optimize/settings.hpp"

namespace rotorhq::cli {

/// Output JSON keeps keys in insertion order (the order documented in the README).
using Json = nlohmann::ordered_json;

Json ToJson(const Eigen::MatrixXd& m);
Json ToJson(const LinearModel& model);
Json TrimToJson(const TrimResult& trim);
Json ModeToJson(const Mode& mode);
/// The identification of the eight rotor groups: own mode, share, coupled modes, or why not
/// identified.
Json RotorGroupsToJson(const ModeSet& modes);
/// A design as a flat object of variable name -> value (the layout users' scripts read).
Json DesignToJson(const Design& d);
/// The value of constraint `id` in a history record, if the record holds it.
std::optional<double> RecordConstraint(const IterationRecord& r, std::string_view id);

/// The whole evaluation as `eval --json` prints it (eval_command.cpp).
Json EvaluationToJson(const Problem& p, const Evaluation& ev);

/// Writes `text` to `path` atomically (temporary file in the same folder, fsync, rename). Refuses
/// to replace an existing file unless `overwrite` (throws UsageError with one sentence).
void WriteFileAtomically(const std::string& path, const std::string& text, bool overwrite);

}  // namespace rotorhq::cli
