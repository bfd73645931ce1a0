#pragma once
/// \file
/// How the workbench reads and writes its document: rotorhq session files (sessions/), behind a small
/// interface so that the controller can be tested without the file system.

#include <memory>
#include <string>

#include "core/hq/chart_set.hpp"
#include "ui/model/document.hpp"

namespace rotorhq::ui {

class SessionStore {
 public:
  virtual ~SessionStore() = default;
  /// One line for the help and the status line, e.g. "rotorhq session file".
  virtual std::string Describe() const = 0;
  virtual bool Exists(const std::string& path) const = 0;
  /// Reads a session file (replaying its journal; WorkbenchDocument::load_message says so).
  virtual WorkbenchDocument Load(const std::string& path) const = 0;
  /// Writes a session file atomically (a crash leaves either the old or the new file; FILE.bak keeps
  /// the previous version) and folds the journal. A path this store has not read or written before
  /// is a new session: a journal left there by another session is moved aside first (it must not be
  /// replayed into this one). Returns what the user should know although the save succeeded (the
  /// journal moved aside, or one that could not be emptied), or "". Throws with one sentence when
  /// nothing was saved.
  virtual std::string Save(const std::string& path, const WorkbenchDocument& doc) const = 0;
  /// Writes what SIGHUP / SIGTERM must not lose and returns where: the history records not yet in the
  /// file appended to its journal, or the whole session when there is no file yet.
  virtual std::string SaveJournal(const std::string& path, const WorkbenchDocument& doc) const = 0;
  /// Appends the history records not yet on disk to the session's journal, each flushed (fsync) as it
  /// is written. Does nothing while the session has no file. Throws with one sentence on failure.
  virtual void JournalRecords(const std::string& path, const WorkbenchDocument& doc) const = 0;
  /// The ADS-33 charts of the document: the built-in spec with its custom spec file merged over it.
  virtual hq::ChartSet Charts(const std::string& path, const WorkbenchDocument& doc) const = 0;
};

/// rotorhq session files ("rotorhq-session", sessions/session.hpp) with their journal.
std::unique_ptr<SessionStore> MakeSessionFileStore();

}  // namespace rotorhq::ui
