#include "sessions/journal.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <climits>
#include <cstring>
#include <optional>

#include "sessions/safe_file.hpp"

namespace rotorhq::sessions {
namespace {

constexpr std::size_t kMaxJournalWarnings = 20;

// Holds flock(LOCK_EX) on a descriptor for a scope. flock locks belong to the open file
// description, so two Journal objects in one process exclude each other just as two processes do.
class ExclusiveLock {
 public:
  explicit ExclusiveLock(int fd) : fd_(fd) {
    while (::flock(fd_, LOCK_EX) != 0 && errno == EINTR) {
    }
  }
  ~ExclusiveLock() { ::flock(fd_, LOCK_UN); }
  ExclusiveLock(const ExclusiveLock&) = delete;
  ExclusiveLock& operator=(const ExclusiveLock&) = delete;

 private:
  int fd_;
};

std::string ReadAll(int fd, std::uintmax_t max_bytes, const std::string& path) {
  std::string data;
  char buf[65536];
  while (true) {
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw FileError(fmt::format("Cannot read journal '{}': {}.", path, std::strerror(errno)));
    }
    if (n == 0) break;
    data.append(buf, static_cast<std::size_t>(n));
    if (data.size() > max_bytes) {
      throw FileError(fmt::format("Journal '{}' is over the {} MiB limit; it was not read.", path,
                                  max_bytes >> 20));
    }
  }
  return data;
}

struct ParsedLine {
  std::optional<JournalEntry> entry;
  std::optional<JournalState> state;
};

// The count at `key` of a line's root object (a record number, a history length): a non-negative
// integer of sane size; `what` names it in the message.
std::size_t Count(const JsonDocument& doc, const std::string& key, std::string_view what) {
  const auto& n = doc.root().at(key);
  const nlohmann::json::json_pointer p("/" + key);
  if (!n.is_number_unsigned() && !(n.is_number_integer() && n.get<long long>() >= 0)) {
    doc.Fail(p, fmt::format("{} must be a non-negative integer", what));
  }
  if (n.get<std::uint64_t>() > static_cast<std::uint64_t>(INT_MAX)) {
    doc.Fail(p, fmt::format("{} is absurdly large", what));
  }
  return static_cast<std::size_t>(n.get<std::uint64_t>());
}

// {"kind": "state", "history_length": N, "state": {...}}.
JournalState ParseStateLine(const JsonDocument& doc, double a_r_before_version_4) {
  const auto& root = doc.root();
  if (!root.contains("history_length") || !root.contains("state")) {
    doc.Fail(nlohmann::json::json_pointer(),
             "a state line must be an object with \"history_length\" and \"state\"");
  }
  JournalState st;
  st.history_length = Count(doc, "history_length", "the history length");
  st.state = StateFromJson(doc, nlohmann::json::json_pointer("/state"), a_r_before_version_4);
  return st;
}

// One line: {"seq": N, "record": {...}} or a state line. Throws FileError naming the line.
ParsedLine ParseLineOf(std::string_view line, const std::string& what,
                       double a_r_before_version_4) {
  const JsonDocument doc(line, what);
  const auto& root = doc.root();
  if (root.is_object() && root.contains("kind") && root["kind"] == "state") {
    return {std::nullopt, ParseStateLine(doc, a_r_before_version_4)};
  }
  if (!root.is_object() || !root.contains("seq") || !root.contains("record")) {
    doc.Fail(nlohmann::json::json_pointer(),
             "a journal line must be an object with \"seq\" and \"record\"");
  }
  JournalEntry e;
  e.seq = Count(doc, "seq", "the record number");
  e.record = RecordFromJson(doc, nlohmann::json::json_pointer("/record"), a_r_before_version_4);
  return {e, std::nullopt};
}

// Each line is parsed on its own, so its positions say "line 1": they are put back on the journal's
// line.
ParsedLine ParseLine(std::string_view line, const std::string& name, int number,
                     double a_r_before_version_4) {
  const std::string what = fmt::format("Journal '{}'", name);
  try {
    ParsedLine e = ParseLineOf(line, what, a_r_before_version_4);
    if (e.entry) e.entry->line = number;
    if (e.state) e.state->line = number;
    return e;
  } catch (const FileError& error) {
    std::string msg = error.what();
    const std::size_t at = msg.find("line 1:", what.size());
    if (at != std::string::npos) msg.replace(at, 7, fmt::format("line {}:", number));
    throw FileError(msg);
  }
}

void Add(JournalContents& out, ParsedLine parsed) {
  if (parsed.entry) out.entries.push_back(std::move(*parsed.entry));
  if (parsed.state) out.states.push_back(std::move(*parsed.state));
}

}  // namespace

std::string JournalPath(const std::string& session_path) { return session_path + ".journal"; }

JournalContents ParseJournal(std::string_view text, const std::string& journal_name,
                             double a_r_before_version_4) {
  JournalContents out;
  std::size_t ignored = 0;  // lines beyond the first kMaxJournalWarnings ignored ones
  auto warn = [&](std::string sentence) {
    if (out.warnings.size() < kMaxJournalWarnings) {
      out.warnings.push_back(std::move(sentence));
    } else {
      ++ignored;
    }
  };
  std::size_t start = 0;
  int number = 0;
  while (start < text.size()) {
    ++number;
    const std::size_t nl = text.find('\n', start);
    const bool complete = nl != std::string_view::npos;
    const std::string_view line =
        text.substr(start, complete ? nl - start : std::string_view::npos);
    start = complete ? nl + 1 : text.size();
    const std::size_t first = line.find_first_not_of(" \t\r");
    if (first == std::string_view::npos) continue;
    if (!complete) {
      // The last line has no newline: the record was being written when the program stopped. If it
      // nevertheless holds a whole record, nothing is lost by taking it.
      try {
        if (!FirstInvalidUtf8(line))
          Add(out, ParseLine(line, journal_name, number, a_r_before_version_4));
        continue;
      } catch (const FileError&) {
      }
      warn(fmt::format(
          "Journal '{}': its last line ({}) was cut short while it was being written (the "
          "program stopped) and was ignored.",
          journal_name, number));
      continue;
    }
    // Cheap refusals first: a record line is a UTF-8 JSON object.
    if (line[first] != '{') {
      warn(fmt::format("Journal '{}', line {} is not a journal record; the line was ignored.",
                       journal_name, number));
      continue;
    }
    if (FirstInvalidUtf8(line)) {
      warn(fmt::format("Journal '{}', line {} is not UTF-8 text; the line was ignored.",
                       journal_name, number));
      continue;
    }
    try {
      Add(out, ParseLine(line, journal_name, number, a_r_before_version_4));
    } catch (const FileError& e) {
      std::string why = e.what();
      while (!why.empty() && why.back() == '.') why.pop_back();
      warn(fmt::format("{}; the line was ignored.", why));
    }
  }
  if (ignored > 0) {
    out.warnings.push_back(
        fmt::format("Journal '{}': {} more unreadable lines were ignored.", journal_name, ignored));
  }
  return out;
}

JournalContents ReadJournal(const std::string& journal_path, double a_r_before_version_4) {
  const auto text = ReadFileIfExists(journal_path, "journal", kMaxSessionFileBytes);
  if (!text) return {};
  JournalContents out = ParseJournal(*text, journal_path, a_r_before_version_4);
  out.exists = true;
  return out;
}

std::size_t ReplayJournal(Session& session, const JournalContents& journal,
                          std::vector<std::string>* warnings) {
  std::size_t added = 0;
  for (const JournalEntry& e : journal.entries) {
    if (e.seq < session.history.size()) continue;  // saved already
    if (e.seq > session.history.size() && warnings) {
      warnings->push_back(
          fmt::format("The journal's record {} (line {}) follows record {} of the history: {} "
                      "record(s) are missing; it was "
                      "appended as record {}.",
                      e.seq, e.line, session.history.size() == 0 ? 0 : session.history.size() - 1,
                      e.seq - session.history.size(), session.history.size()));
    }
    session.history.push_back(e.record);
    ++added;
  }
  return added;
}

AppliedState ApplyJournalState(Session& session, const JournalContents& journal) {
  AppliedState out;
  if (journal.states.empty()) return out;
  const JournalState& last = journal.states.back();
  out.line = last.line;
  bool overtaken = false;  // accepted, evaluated records were journaled after the state line
  for (const JournalEntry& e : journal.entries) {
    const IterationRecord& r = e.record;
    if (e.line > last.line && r.accepted && (r.kind == "iteration" || r.kind == "evaluation") &&
        !r.constraints.empty() && !(r.design == last.state.design)) {
      overtaken = true;
    }
  }
  session.optimizer = last.state.optimizer;
  if (last.state.problem) session.problem = *last.state.problem;
  // Merged key by key: a state line need not repeat what only the file holds (the chart trail).
  if (!session.view.is_object()) session.view = nlohmann::json::object();
  for (const auto& [key, value] : last.state.view.items()) session.view[key] = value;
  out.applied = true;
  if (overtaken) return out;
  out.decides_design = true;
  if (last.state.design == session.design) return out;
  try {
    ValidateDesign(last.state.design, session.bounds);
  } catch (const std::invalid_argument& e) {
    out.problem = fmt::format(
        "the design of the journal's line {} lies outside the session's bounds ({}); the design "
        "was kept",
        last.line, e.what());
    return out;
  }
  session.design = last.state.design;
  out.design_changed = true;
  return out;
}

bool FoldJournal(const std::string& journal_path, std::size_t saved_records) {
  const int fd = ::open(journal_path.c_str(), O_RDWR | O_CLOEXEC | O_NOCTTY | O_NONBLOCK);
  if (fd < 0) {
    if (errno == ENOENT) return false;
    throw FileError(
        fmt::format("Cannot update journal '{}': {}.", journal_path, std::strerror(errno)));
  }
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) return false;
  const ExclusiveLock lock(fd);
  std::string text;
  try {
    text = ReadAll(fd, kMaxSessionFileBytes, journal_path);
  } catch (const FileError&) {
    return false;  // unreadable or too large: left as it is (LoadSession reports it)
  }
  const JournalContents contents = ParseJournal(text, journal_path);
  for (const JournalEntry& e : contents.entries) {
    if (e.seq >= saved_records) return false;
  }
  if (::ftruncate(fd, 0) != 0 || ::fdatasync(fd) != 0) {
    throw FileError(fmt::format("Cannot empty journal '{}' after saving: {}.", journal_path,
                                std::strerror(errno)));
  }
  return true;
}

Journal::Journal(const std::string& session_path) : path_(JournalPath(session_path)) {
  const int fd =
      ::open(path_.c_str(), O_RDWR | O_APPEND | O_CREAT | O_CLOEXEC | O_NOCTTY | O_NONBLOCK, 0666);
  if (fd < 0) {
    const int err = errno;
    throw FileError(fmt::format("Cannot open journal '{}' for writing: {}.", path_,
                                err == EACCES ? "permission denied" : std::strerror(err)));
  }
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    ::close(fd);
    throw FileError(
        fmt::format("Cannot open journal '{}' for writing: it is not a regular file.", path_));
  }
  if (st.st_size > 0) {
    // A crash mid-line leaves no newline at the end: close that line so the next record starts its
    // own.
    const ExclusiveLock lock(fd);
    char last = '\n';
    if (::pread(fd, &last, 1, st.st_size - 1) == 1 && last != '\n') (void)WriteAll(fd, "\n");
  }
  fd_ = fd;
  SyncDirectory(FolderOf(path_));
}

Journal::~Journal() { Close(); }

Journal::Journal(Journal&& other) noexcept : fd_(other.fd_), path_(std::move(other.path_)) {
  other.fd_ = -1;
}

Journal& Journal::operator=(Journal&& other) noexcept {
  if (this != &other) {
    Close();
    fd_ = other.fd_;
    path_ = std::move(other.path_);
    other.fd_ = -1;
  }
  return *this;
}

void Journal::Close() noexcept {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

void Journal::Append(std::size_t seq, const IterationRecord& record) {
  if (fd_ < 0) throw FileError(fmt::format("The journal '{}' is not open.", path_));
  nlohmann::ordered_json line = nlohmann::ordered_json::object();
  line["seq"] = seq;
  line["record"] = RecordToJson(record);
  const std::string text = line.dump() + "\n";
  const ExclusiveLock lock(fd_);
  if (!WriteAll(fd_, text) || ::fdatasync(fd_) != 0) {
    throw FileError(fmt::format("Cannot write journal '{}': {}; record {} is only in memory.",
                                path_, std::strerror(errno), seq));
  }
}

void Journal::AppendState(std::size_t history_length, const SessionState& state) {
  if (fd_ < 0) throw FileError(fmt::format("The journal '{}' is not open.", path_));
  nlohmann::ordered_json line = nlohmann::ordered_json::object();
  line["kind"] = "state";
  line["history_length"] = history_length;
  line["state"] = StateToJson(state);
  const std::string text = line.dump() + "\n";
  const ExclusiveLock lock(fd_);
  if (!WriteAll(fd_, text) || ::fdatasync(fd_) != 0) {
    throw FileError(
        fmt::format("Cannot write journal '{}': {}; the state on screen is only in memory.", path_,
                    std::strerror(errno)));
  }
}

void AppendToHistory(Session& session, Journal& journal, IterationRecord record) {
  journal.Append(session.history.size(), record);
  session.history.push_back(std::move(record));
}

}  // namespace rotorhq::sessions
