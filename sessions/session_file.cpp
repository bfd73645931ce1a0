#include "sessions/session_file.hpp"

#include <fmt/format.h>
#include <sys/stat.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

#include "sessions/journal.hpp"
#include "sessions/safe_file.hpp"

namespace rotorhq::sessions {

std::string ReadSessionText(const std::string& path) {
  return ReadFileLimited(path, "session file", kMaxSessionFileBytes);
}

namespace {

// The design in use when the journal's writer died: that of the last recovered record that is an
// accepted iteration or a user evaluation and was evaluated (failed ones have no constraint
// values). Returns a clause for the notice ("" when the design stays).
std::string AdoptLastRecoveredDesign(Session& session, std::size_t recovered) {
  const std::size_t first = session.history.size() - recovered;
  for (std::size_t i = session.history.size(); i-- > first;) {
    const IterationRecord& r = session.history[i];
    const bool in_use = r.accepted && (r.kind == "iteration" || r.kind == "evaluation");
    if (!in_use || r.constraints.empty()) continue;
    if (r.design == session.design) return "";
    try {
      ValidateDesign(r.design, session.bounds);
    } catch (const std::invalid_argument&) {
      return "; the current design was kept: the last recovered one lies outside the bounds";
    }
    session.design = r.design;
    return fmt::format("; the current design is now that of record {} ({} k = {})", i, r.kind, r.k);
  }
  return "";
}

}  // namespace

LoadedSession LoadSession(const std::string& path, const LoadOptions& options) {
  LoadedSession out;
  ParsedSession parsed = ParseSession(ReadSessionText(path), path);
  out.session = std::move(parsed.session);
  out.file_version = parsed.file_version;
  out.warnings = std::move(parsed.warnings);
  if (out.file_version != kSessionVersion) {
    out.notices.push_back(
        fmt::format("Session file '{}' is version {}; it was upgraded to version {} in memory "
                    "(saving it writes version {}).",
                    path, out.file_version, kSessionVersion, kSessionVersion));
  }
  if (!options.replay_journal) return out;
  const std::string journal_path = JournalPath(path);
  const JournalContents journal = ReadJournal(journal_path, out.session.design.a_r());
  out.warnings.insert(out.warnings.end(), journal.warnings.begin(), journal.warnings.end());
  out.replayed_records = ReplayJournal(out.session, journal, &out.warnings);
  const Session before_state = out.session;
  const AppliedState state = ApplyJournalState(out.session, journal);
  if (!state.problem.empty()) {
    out.warnings.push_back(fmt::format("Journal '{}': {}.", journal_path, state.problem));
  }
  // A state line that only repeats what the file holds recovers nothing.
  out.state_recovered =
      state.applied && !(StateToJson(StateOf(out.session)) == StateToJson(StateOf(before_state)));
  if (!out.state_recovered) out.session = before_state;
  // The view alone is not unsaved work (a selection, a layout); the design and the optimizer and
  // problem settings are.
  const auto work = [](const Session& s) {
    return StateToJson({s.design, s.optimizer, {}, s.problem});
  };
  out.unsaved_work_recovered = out.state_recovered && work(out.session) != work(before_state);
  std::string design_note;
  if (out.replayed_records > 0 && !state.decides_design) {
    design_note = AdoptLastRecoveredDesign(out.session, out.replayed_records);
  }
  if (out.replayed_records > 0) {
    out.notices.push_back(fmt::format(
        "Recovered {} record{} from the journal '{}' that {} not yet saved in the "
        "session (history now {} record{}{}); the next save stores {} in the session file.",
        out.replayed_records, out.replayed_records == 1 ? "" : "s", journal_path,
        out.replayed_records == 1 ? "was" : "were", out.session.history.size(),
        out.session.history.size() == 1 ? "" : "s", design_note,
        out.replayed_records == 1 ? "it" : "them"));
  }
  if (out.state_recovered) {
    out.notices.push_back(fmt::format(
        "Recovered the unsaved state (design, optimizer and problem settings, view) from line {} "
        "of the journal '{}'{}; the next save stores it in the session file.",
        state.line, journal_path,
        state.decides_design ? "" : " (the design of the records journaled after it stays)"));
  }
  return out;
}

SaveResult SaveSession(const Session& session, const std::string& path,
                       const SaveOptions& options) {
  std::string text;
  try {
    text = SerializeSession(session);
  } catch (const SessionError& e) {
    throw FileError(fmt::format("Cannot save session file '{}': {} {}; nothing was written.", path,
                                e.json_path, e.problem));
  }
  SaveResult result;
  const AtomicWriteResult written = WriteFileAtomically(
      path, text, "session file", {.overwrite = options.overwrite, .keep_backup = true});
  result.replaced = written.replaced;
  result.backup_path = written.backup_path;
  // The file is saved at this point: a journal that cannot be emptied is reported, not thrown (its
  // records are all in the file, and replay skips them next time).
  try {
    result.journal_folded = FoldJournal(JournalPath(path), session.history.size());
    if (!result.journal_folded) {
      // Records newer than this save stay in the journal, and so would its state lines, which are
      // older than this save: a state line of what was just saved keeps the last one current.
      const JournalContents left = ReadJournal(JournalPath(path));
      if (!left.states.empty()) {
        Journal journal(path);
        journal.AppendState(session.history.size(), StateOf(session));
      }
    }
  } catch (const FileError& e) {
    result.journal_problem = e.what();
  }
  return result;
}

std::vector<std::string> CreateSessionFile(const Session& session, const std::string& path,
                                           bool overwrite) {
  std::vector<std::string> notices;
  // Serialize before anything is moved, so that a session that cannot be written changes nothing.
  try {
    (void)SerializeSession(session);
  } catch (const SessionError& e) {
    throw FileError(fmt::format("Cannot save session file '{}': {} {}; nothing was written.", path,
                                e.json_path, e.problem));
  }
  struct stat st {};
  // Refuse what the save would refuse before the old journal is moved aside for nothing.
  if (::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode)) {
    throw FileError(fmt::format("Cannot save session file '{}': it is a directory.", path));
  }
  if (!overwrite && ::lstat(path.c_str(), &st) == 0) {
    throw FileError(fmt::format("Session file '{}' already exists; it was not replaced.", path));
  }
  const std::string journal = JournalPath(path);
  if (::lstat(journal.c_str(), &st) == 0) {
    const std::string old = journal + ".bak";
    if (std::rename(journal.c_str(), old.c_str()) != 0) {
      throw FileError(fmt::format(
          "Cannot create session file '{}': the journal '{}' of an earlier session could "
          "not be moved aside ({}).",
          path, journal, std::strerror(errno)));
    }
    notices.push_back(
        fmt::format("The journal '{}' of an earlier session was moved to '{}' (it does not belong "
                    "to the new session).",
                    journal, old));
  }
  const SaveResult saved = SaveSession(session, path, {.overwrite = overwrite});
  if (!saved.backup_path.empty()) {
    notices.push_back(
        fmt::format("The previous session file was kept as '{}'.", saved.backup_path));
  }
  return notices;
}

}  // namespace rotorhq::sessions
