#pragma once
/// \file
/// The journal beside a session: FILE.journal, JSON lines, one history record per line, each
/// written with one write() and fsync'ed before Append returns, so that a crash, a SIGKILL or a
/// power cut loses no completed iteration. Opening the session replays records newer than its
/// history; saving it folds them in (the journal is emptied once the saved history holds all of
/// them).
///
/// Two kinds of line:
///   {"seq": 12, "record": { ...a history record, as in the session's "history"... }}
///   {"kind": "state", "history_length": 12, "state": {"design": {...}, "optimizer": {...},
///    "view": {...}, "problem": {...}}}
/// A record line is written for every history record. A state line (session.hpp, SessionState;
/// the same layouts as the session's "design", "optimizer", "view" and "problem") is written by
/// the workbench after every change the user makes that is not a record: an edit, undo, a
/// restore, a change of algorithm or gradient method, of a constraint's class, of whether it is
/// on, of the design margin, of the selection or the layout. State lines written before the
/// problem was journaled lack "problem": the session's problem settings then stay as saved. `history_length` is
/// the length of the history when the state was written. Readers before state lines ignore them
/// with a warning (they lack "seq").
/// `seq` is the record's index in the session's history. Replay appends, in file order, every
/// record with seq >= the history's length; records with smaller seq are already saved and are
/// skipped. The last state line, if any, is then applied (ApplyJournalState): the state on screen
/// when the writer stopped, unless accepted records were journaled after it (then the design of the
/// last of those, as without state lines). A last line cut short by a crash (no newline, not a
/// whole record) is ignored with a warning, as is any other unreadable line (named by its line
/// number; at most 20 warnings and a count); a last line that lacks only its newline still holds a
/// whole record and is kept.
///
/// Use (the optimizer command, the workbench's worker):
///   sessions::Journal journal(session_path);             // creates FILE.journal if needed
///   for (...) {
///     if (sessions::StopRequested()) break;              // stop_signal.hpp
///     IterationRecord rec = ...;
///     sessions::AppendToHistory(session, journal, rec);  // on disk first, then in memory
///   }
///   sessions::SaveSession(session, session_path);        // folds the journal in
/// One process writes a session at a time; appends and the fold lock the journal (flock), so a save
/// on one thread never drops a record another thread is appending.

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "core/optimize/settings.hpp"
#include "sessions/session.hpp"

namespace rotorhq::sessions {

/// FILE.journal for the session file FILE.
std::string JournalPath(const std::string& session_path);

/// One record of the journal.
struct JournalEntry {
  std::size_t seq = 0;  ///< index of the record in the session's history
  IterationRecord record;
  int line = 0;  ///< 1-based line of the journal it was read from
};

/// One state line of the journal.
struct JournalState {
  std::size_t history_length = 0;  ///< the history's length when it was written
  SessionState state;
  int line = 0;  ///< 1-based line of the journal it was read from
};

/// What a journal holds.
struct JournalContents {
  std::vector<JournalEntry> entries;  ///< the readable records, in file order
  std::vector<JournalState> states;   ///< the readable state lines, in file order
  std::vector<std::string> warnings;  ///< one sentence per ignored line
  bool exists = false;                ///< the journal file exists
};

/// Parses journal text; `journal_name` names it in warnings ("Journal '<name>', line 7: ...").
/// Never throws for bad content: unreadable lines become warnings. A design in a line written
/// before session version 4 (nine variables, no a_r) gets `a_r_before_version_4`, rad/s: the
/// a_r of the session the journal belongs to, since its aircraft then held the yaw pole fixed.
JournalContents ParseJournal(std::string_view text, const std::string& journal_name,
                             double a_r_before_version_4 = kYawPoleBeforeVersion4RadS);

/// Reads a journal file; a missing file is an empty journal. Throws FileError when it exists but
/// cannot be read (a directory, no permission, over kMaxSessionFileBytes). `a_r_before_version_4`
/// as in ParseJournal.
JournalContents ReadJournal(const std::string& journal_path,
                            double a_r_before_version_4 = kYawPoleBeforeVersion4RadS);

/// Appends the records of `journal` newer than `session.history` to it (see the file comment); a
/// gap in the numbering adds a warning but loses nothing. Returns the number of records appended.
std::size_t ReplayJournal(Session& session, const JournalContents& journal,
                          std::vector<std::string>* warnings);

/// What ApplyJournalState changed.
struct AppliedState {
  bool applied = false;  ///< a state line was applied (design, settings and view)
  bool design_changed = false;
  /// The state line decides the design (no accepted records were journaled after it), whether or
  /// not it differs from the file's.
  bool decides_design = false;
  int line = 0;         ///< the journal line it came from
  std::string problem;  ///< why the last state line was not applied, if it was not
};

/// Applies the last state line of `journal` to `session` (after ReplayJournal): its design (if
/// within the session's bounds; otherwise the design stays and `problem` says why), optimizer
/// settings, problem settings (when the line has them) and view (merged key by key into the
/// session's view). A state line followed by
/// accepted, evaluated records is overtaken by them: only its settings and view are applied (the
/// caller adopts the records' design).
AppliedState ApplyJournalState(Session& session, const JournalContents& journal);

/// Empties the journal at `journal_path` if every record in it has seq < `saved_records` (they are
/// all in the session file just saved; state lines are always older than a save, whose document
/// holds the state). Returns true if it was emptied; false if there is no
/// journal or it holds newer records (they stay, and are replayed at the next load). Throws
/// FileError only when an existing journal cannot be opened or truncated (one that cannot be read
/// is left as it is).
bool FoldJournal(const std::string& journal_path, std::size_t saved_records);

/// An open journal, appending. Movable, not copyable; closes on destruction.
class Journal {
 public:
  /// A closed journal.
  Journal() = default;
  /// Opens (creating) the journal of the session file `session_path`. If a crash left a partial
  /// last line, a newline is added so that it stays one ignorable line. Throws FileError.
  explicit Journal(const std::string& session_path);
  ~Journal();
  Journal(Journal&& other) noexcept;
  Journal& operator=(Journal&& other) noexcept;
  Journal(const Journal&) = delete;
  Journal& operator=(const Journal&) = delete;

  /// Writes one line for `record` (number `seq`) and fsyncs it: the record is durable when this
  /// returns. Throws SessionError for a record that would not read back (e.g. a NaN objective), and
  /// FileError when the write fails (the record is then not in the journal).
  void Append(std::size_t seq, const IterationRecord& record);
  /// Writes one state line (see the file comment) and fsyncs it. Throws SessionError for a state
  /// that would not read back, FileError when the write fails.
  void AppendState(std::size_t history_length, const SessionState& state);
  /// Closes the journal (every record is already on disk).
  void Close() noexcept;
  /// True between a successful open and Close().
  bool is_open() const { return fd_ >= 0; }
  /// FILE.journal.
  const std::string& path() const { return path_; }

 private:
  int fd_ = -1;
  std::string path_;
};

/// Appends `record` to `journal` as entry session.history.size(), then to `session.history`: if the
/// write throws, the history is unchanged.
void AppendToHistory(Session& session, Journal& journal, IterationRecord record);

}  // namespace rotorhq::sessions
