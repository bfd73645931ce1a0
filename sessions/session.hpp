#pragma once
/// \file
/// The session document: everything needed to resume work on a design ("rotorhq-session",
/// version 4), its presets, and its text form (parse / serialize). Disk I/O is in session_file.hpp,
/// the journal of iterations in journal.hpp. The keys of every struct are described once, in
/// session_schema.hpp; the reader, the writer and equality all walk those descriptions.
///
/// Layout of version 4 (keys in this order; README "Session files" lists every key):
///   { "format": "rotorhq-session", "version": 4, "name": "...",
///     "aircraft": { "name": "...", "azimuth_samples": 8, "rotor": {...}, "tail_rotor": {...},
///                   "fuselage": {...}, "fcs": {...}, "environment": {...} },  // aircraft.hpp
///     "design": {"k_p": -0.1, ...},        // DesignTable() names, in its SI units
///     "initial_design": {...},             // the design the session started from
///     "bounds": {"k_p": {"lower": -0.3, "upper": -0.005}, ...},
///     "links": {"k_p": "k_p = k_φ", ...},  // informational
///     "spec_file": null | "path",          // relative to the session file's folder
///     "problem": {"maneuvers": {...}, "objective": {...}, "constraints": {...}},
///     "optimizer": {"algorithm": "slsqp", "roll_quickness_gradient": "tf3", ...,
///                   "fit_weighting": "per-point",    // optional (older files): per-point
///                   "effort_gradient": "nonlinear",  // optional (older files): nonlinear
///                   "frozen": ["k_beta"]},
///     "history": [{"k": 0, "kind": "iteration", ..., "design": {...},
///                  "control_effort_deg2_s": ...,
///                  "constraints": {"roll quickness": -0.23, ...}, ...}],
///     "notes": "...",
///     "studies": [{"name": "...", "kind": "grid", "variables": [...], "csv": "...",
///                  "summary": {...}}],   // optional; README "Trade studies"
///     "view": {...} }                      // opaque, owned by the workbench
/// A record's "constraints" maps each constraint's id (its name, ConstraintNames()) to its value g,
/// in evaluation order (the order is kept on reading); a design that could not be evaluated has an
/// empty object. An id this build does not evaluate (a file written by a build with more
/// constraints) is kept, saved again, and named in one warning.
/// Units are in the key names where they are not SI-obvious (angles in rad as "_rad", "_s",
/// "_per_s", "_deg2_s"); design values are in the SI units of DesignTable(). Doubles are written
/// in the shortest form that reads back to the same bits.
///
/// Reading is strict: every problem is one FileError sentence naming the file, the JSON path and
/// line:column. Unknown keys are the exception: each gives a warning and is dropped (not kept, not
/// saved again). The opaque "view" object is preserved as a JSON value (key order is normalised).
///
/// Older versions are upgraded in memory (session_upgrade.cpp); messages name the place in the
/// file as it is:
///   version 3: the yaw command pole was the aircraft's "fcs.yaw_command_pole_rad_s" (2.5 rad/s
///              when absent), not the design variable "a_r": every design (current,
///              initial, each record's) gets that value as "a_r", the bounds get a_r's table bounds
///              (widened to hold the old value), and the key leaves the aircraft. A version-4 file
///              that still has the key gets a warning and the key is dropped.
///   version 2: a record's "constraints" was an array of the 15 values in a fixed order (13 in
///              files written before the attitude-hold constraints; the order is frozen in the
///              upgrade, not taken from today's constraint list); any other length is an error.
///   version 1 (synthetic, kept so that the upgrade path is real and tested): "design" and each
///              history record's "design" were arrays of the nine values in X order, there were no
///              "bounds" (the table's), no "initial_design" (= "design"), no "links", and a
///              record's effort was "control_effort".

#include <array>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/design/design.hpp"
#include "core/design/problem.hpp"
#include "core/hq/chart_set.hpp"
#include "core/model/aircraft.hpp"
#include "core/optimize/settings.hpp"
#include "core/optimize/study.hpp"
#include "sessions/json_document.hpp"

namespace rotorhq::sessions {

/// The "format" of a session document.
inline constexpr std::string_view kSessionFormat = "rotorhq-session";
/// The version this build writes.
inline constexpr int kSessionVersion = 4;
/// The oldest version this build reads (and upgrades in memory).
inline constexpr int kOldestSessionVersion = 1;
/// The yaw command pole of a design written before version 4 whose file does not say it: the
/// built-in aircraft's fixed fcs.yaw_command_pole_rad_s of those versions, rad/s.
inline constexpr double kYawPoleBeforeVersion4RadS = 2.5;
/// Largest session (and journal) file read or written, bytes.
inline constexpr std::uintmax_t kMaxSessionFileBytes = std::uintmax_t{64} << 20;
/// Largest magnitude accepted for a model quantity (aircraft parameter, design value, bound,
/// setting): anything larger is absurd for a helicopter and only overflows the model.
inline constexpr double kMaxParameterMagnitude = 1e9;
/// Largest magnitude accepted for a recorded result (objective, effort, constraint value, time).
inline constexpr double kMaxResultMagnitude = 1e30;

/// A problem with a session value, before or after it is written: `json_path` is e.g.
/// "history[3].objective", `problem` a sentence fragment. what() is one sentence.
struct SessionError : FileError {
  SessionError(const std::string& message, std::string path, std::string problem_text)
      : FileError(message), json_path(std::move(path)), problem(std::move(problem_text)) {}
  std::string json_path;
  std::string problem;
};

/// A study the session describes (core/optimize/study.hpp): its description, and what its last run
/// found (a JSON object written by sessions/study_file.hpp's StudySummary; empty before any run).
/// The rows are in the study's CSV (spec.csv, relative to the session file's folder), not here.
struct SessionStudy {
  StudySpec spec;
  nlohmann::json summary = nlohmann::json::object();
  bool operator==(const SessionStudy&) const = default;
};

/// Everything needed to resume: a plain value type (copy it to snapshot; compare with ==). Start
/// from MakePreset(): a default-constructed Session has an all-zero design, which the model cannot
/// use. The document's "format" and "version" are not members: a Session in memory is always
/// kSessionFormat version kSessionVersion (ParsedSession::file_version says what the file was).
struct Session {
  std::string name;       ///< short title shown by the workbench (e.g. the preset's name)
  Aircraft aircraft;      ///< every parameter of the configuration
  Design design;          ///< the current design (SI)
  Design initial_design;  ///< the session's starting design ("change since the session's start")
  DesignBounds bounds = DesignBounds::Default();  ///< side constraints; `design` lies within them
  /// Informational text per variable (what it stands for when linked), DesignTable().link by
  /// default.
  std::array<std::string, kNumDesignVariables> links = DefaultLinks();
  /// Custom ADS-33 spec file merged over the built-in one (sessions::LoadSpecWithOverrides);
  /// relative paths are relative to the session file's folder. nullopt: the built-in spec only.
  std::optional<std::string> spec_file;
  ProblemSettings problem;      ///< manoeuvres, objective, constraints (chart ids, margins)
  OptimizerSettings optimizer;  ///< algorithm, quickness gradient methods, frozen set, ...
  /// Every recorded iteration and evaluation, oldest first; append-only (the journal numbers its
  /// records by their index here). Numbers must be finite and within kMaxResultMagnitude.
  std::vector<IterationRecord> history;
  std::string notes;  ///< the user's notes (UTF-8, any length)
  /// The trade studies (`rotorhq study`), in the order they were added; names are unique.
  std::vector<SessionStudy> studies;
  /// The workbench's view state, an object whose contents the workbench defines; kept as it is.
  nlohmann::json view = nlohmann::json::object();

  /// DesignTable()'s link texts.
  static std::array<std::string, kNumDesignVariables> DefaultLinks();
};

/// Field-by-field equality (doubles compared exactly, the view as a JSON value).
bool operator==(const Session& a, const Session& b);
/// Equality of two history records, field by field (doubles exactly).
bool SameRecord(const IterationRecord& a, const IterationRecord& b);

/// "bo105-hover" (the default) and "paper-table2-initial".
const std::vector<std::string>& PresetNames();
/// The preset's session: bo105-hover is Aircraft{} with DefaultDesign(); paper-table2-initial the
/// same aircraft with PaperTable2InitialDesign(). Both: table bounds, default settings, empty
/// history. Throws std::invalid_argument (one sentence listing the presets) for an unknown name.
Session MakePreset(std::string_view name);
/// The name of the default preset, "bo105-hover".
inline constexpr std::string_view kDefaultPreset = "bo105-hover";

/// A parsed document: the session (always the current version in memory), the version the text was
/// written in, and the warnings (unknown keys) to show the user.
struct ParsedSession {
  Session session;
  int file_version = kSessionVersion;
  std::vector<std::string> warnings;
};

/// Parses session text; `source_name` names it in messages ("Session file '<source_name>'").
/// Checks, in order: empty, not UTF-8 text / NUL bytes, JSON syntax and truncation, nesting,
/// duplicate keys, format, version (newer: refused; older: upgraded in memory), then every key's
/// type, presence and range, and the model's own validators (ValidateAircraft,
/// ValidateDesignPhysics, ValidateDesign against the bounds, DesignBounds::Validate, the settings'
/// Validate()). Constraint chart ids are checked against the built-in spec when the session names
/// no custom spec file (otherwise ResolveCharts does it). Throws FileError / SessionError; never
/// anything else for bad text.
ParsedSession ParseSession(std::string_view text, const std::string& source_name);

/// The document text of `session` (version kSessionVersion, 2-space indented, ending in a newline).
/// Nothing is returned that would not read back: non-finite numbers, invalid UTF-8, an over-deep or
/// non-object view, values the reader rejects, text over kMaxSessionFileBytes, or anything that
/// does not parse back equal throws SessionError ("The session cannot be written: <path>
/// <problem>.", with json_path and problem set; SaveSession words it for the file).
std::string SerializeSession(const Session& session);

/// A history record as one JSON object (the layout of "history" entries): the one JSON spelling of
/// an iteration record (session files, journal lines, `optimize --json`). Throws SessionError for a
/// record that would not read back as the same record (see SerializeSession).
nlohmann::ordered_json RecordToJson(const IterationRecord& record);
/// Reads a record from `doc` at `pointer` (the journal's reader); throws FileError. A version-2
/// record (constraint values as an array, journal lines of that release) is upgraded, and so is a
/// design of nine variables written before version 4: it gets `a_r_before_version_4` (rad/s; the
/// journal passes the a_r of the session it replays into, which its old aircraft held fixed).
IterationRecord RecordFromJson(const JsonDocument& doc, const nlohmann::json::json_pointer& pointer,
                               double a_r_before_version_4 = kYawPoleBeforeVersion4RadS);

/// What a user changes between saves besides the history: the current design, the optimizer
/// settings, the workbench's view (selection, steps, layout) and the problem's settings
/// (constraint classes, switched-off constraints, the design margin). The workbench journals it
/// after every change ("state" lines of journal.hpp), so that reopening after a crash or a signal
/// gives the state on screen, not only the history.
struct SessionState {
  Design design;
  OptimizerSettings optimizer;
  nlohmann::json view = nlohmann::json::object();  ///< as Session::view (no trail needed)
  /// As Session::problem; std::nullopt leaves the session's as it is (state lines written before
  /// the problem was journaled, and states that do not carry it).
  std::optional<ProblemSettings> problem;
};
/// The state part of `session` (with its problem settings).
SessionState StateOf(const Session& session);
/// {"design": {...}, "optimizer": {...}, "view": {...}, "problem": {...}}, with the layouts of the
/// session's "design", "optimizer", "view" and "problem" (one description of each, shared with the
/// session file; "problem" only when the state has it);
/// throws SessionError for a state that would not read back.
nlohmann::ordered_json StateToJson(const SessionState& state);
/// Reads a state written by StateToJson from `doc` at `pointer`; throws FileError. The design is
/// checked for the model's physics here; against the bounds by whoever applies it. A design written
/// before version 4 is upgraded as in RecordFromJson.
SessionState StateFromJson(const JsonDocument& doc, const nlohmann::json::json_pointer& pointer,
                           double a_r_before_version_4 = kYawPoleBeforeVersion4RadS);

/// The charts a session's problem uses: the built-in spec, plus its spec_file (resolved relative to
/// the folder of `session_path`) merged over it. Checks that the four constraint charts exist and
/// are of the right axis and kind. Throws FileError naming the session file and the key.
hq::ChartSet ResolveCharts(const Session& session, const std::string& session_path);

}  // namespace rotorhq::sessions
