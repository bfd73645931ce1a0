#include "sessions/session_lock.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <climits>
#include <cstring>
#include <ctime>
#include <nlohmann/json.hpp>

#include "sessions/json_document.hpp"
#include "sessions/safe_file.hpp"

namespace rotorhq::sessions {
namespace {

std::string HostName() {
  char buf[HOST_NAME_MAX + 1] = {};
  if (::gethostname(buf, sizeof buf - 1) != 0) return "unknown";
  return buf;
}

std::string LocalTime(std::time_t t) {
  std::tm tm{};
  ::localtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%d %H:%M:%S", &tm);
  return buf;
}

std::optional<LockHolder> ParseHolder(const std::string& text) {
  const auto j = nlohmann::json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (!j.is_object() || !j.contains("pid") || !j["pid"].is_number_integer()) return std::nullopt;
  LockHolder h;
  h.pid = j["pid"].get<long>();
  auto str = [&](const char* key) {
    return j.contains(key) && j[key].is_string() ? j[key].get<std::string>() : std::string();
  };
  h.host = str("host");
  h.since = str("since");
  h.program = str("program");
  if (j.contains("since_unix") && j["since_unix"].is_number_integer())
    h.since_unix = j["since_unix"].get<std::int64_t>();
  return h;
}

std::string ReadFd(int fd) {
  std::string text;
  char buf[1024];
  off_t at = 0;
  while (text.size() < 16384) {
    const ssize_t n = ::pread(fd, buf, sizeof buf, at);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    text.append(buf, static_cast<std::size_t>(n));
    at += n;
  }
  return text;
}

std::string CannotLock(const std::string& session_path, int err) {
  const std::string folder = FolderOf(session_path);
  if (err == ENOENT) {
    return fmt::format("Cannot use session file '{}': the folder '{}' does not exist.",
                       session_path, folder);
  }
  if (err == EACCES || err == EROFS || err == EPERM) {
    return fmt::format(
        "Cannot lock session file '{}': no permission to create '{}' in the folder '{}'.",
        session_path, LockPath(session_path), folder);
  }
  return fmt::format("Cannot lock session file '{}': {}.", session_path, std::strerror(err));
}

}  // namespace

std::string LockPath(const std::string& session_path) { return session_path + ".lock"; }

std::string LockHolder::Describe() const {
  std::string s = fmt::format("pid {}", pid);
  if (!host.empty()) s += fmt::format(" on host {}", host);
  if (!program.empty()) s += fmt::format(" ({})", program);
  if (!since.empty()) s += fmt::format(", since {}", since);
  return s;
}

SessionLock::~SessionLock() { Release(); }

SessionLock::SessionLock(SessionLock&& other) noexcept
    : fd_(other.fd_), session_path_(std::move(other.session_path_)) {
  other.fd_ = -1;
  other.session_path_.clear();
}

SessionLock& SessionLock::operator=(SessionLock&& other) noexcept {
  if (this != &other) {
    Release();
    fd_ = other.fd_;
    session_path_ = std::move(other.session_path_);
    other.fd_ = -1;
    other.session_path_.clear();
  }
  return *this;
}

void SessionLock::Release() noexcept {
  if (fd_ < 0) return;
  // Removed while still locked: a process that opened the old file and waits for it sees, once it
  // has the flock, that the path no longer names that file and starts again (TryAcquire).
  ::unlink(LockPath(session_path_).c_str());
  ::close(fd_);
  fd_ = -1;
  session_path_.clear();
}

LockAttempt SessionLock::TryAcquire(const std::string& session_path, std::string_view program) {
  const std::string path = LockPath(session_path);
  LockAttempt out;
  for (int attempt = 0; attempt < 8; ++attempt) {
    const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC | O_NOCTTY | O_NOFOLLOW, 0666);
    if (fd < 0) throw FileError(CannotLock(session_path, errno));
    int r;
    while ((r = ::flock(fd, LOCK_EX | LOCK_NB)) != 0 && errno == EINTR) {
    }
    if (r != 0) {
      const int err = errno;
      if (err == EWOULDBLOCK) {
        out.holder = ParseHolder(ReadFd(fd));
        if (!out.holder) out.holder = LockHolder{};
        ::close(fd);
        return out;
      }
      ::close(fd);
      throw FileError(CannotLock(session_path, err));
    }
    // The file may have been removed (released) between our open and our flock: then the lock is
    // on a file no one else will look at. Start again on the file the path names now.
    struct stat by_fd {
    }, by_path{};
    if (::fstat(fd, &by_fd) != 0 || ::stat(path.c_str(), &by_path) != 0 ||
        by_fd.st_ino != by_path.st_ino || by_fd.st_dev != by_path.st_dev) {
      ::close(fd);
      continue;
    }
    if (auto previous = ParseHolder(ReadFd(fd))) out.stale = std::move(previous);
    LockHolder me;
    me.pid = static_cast<long>(::getpid());
    me.host = HostName();
    const std::time_t now = std::time(nullptr);
    me.since = LocalTime(now);
    me.since_unix = static_cast<std::int64_t>(now);
    me.program = std::string(program);
    const std::string line = nlohmann::json{{"pid", me.pid},
                                            {"host", me.host},
                                            {"since", me.since},
                                            {"since_unix", me.since_unix},
                                            {"program", me.program}}
                                 .dump() +
                             "\n";
    if (::ftruncate(fd, 0) != 0 ||
        ::pwrite(fd, line.data(), line.size(), 0) != static_cast<ssize_t>(line.size())) {
      const int err = errno;
      ::close(fd);
      throw FileError(CannotLock(session_path, err));
    }
    out.lock.fd_ = fd;
    out.lock.session_path_ = session_path;
    return out;
  }
  throw FileError(fmt::format(
      "Cannot lock session file '{}': its lock file '{}' keeps changing (other programs are "
      "opening and closing the session).",
      session_path, path));
}

std::optional<LockHolder> ReadLockHolder(const std::string& session_path) {
  const int fd = ::open(LockPath(session_path).c_str(), O_RDONLY | O_CLOEXEC | O_NOCTTY);
  if (fd < 0) return std::nullopt;
  const std::string text = ReadFd(fd);
  ::close(fd);
  return ParseHolder(text);
}

std::optional<LockHolder> RunningLockHolder(const std::string& session_path) {
  std::optional<LockHolder> h = ReadLockHolder(session_path);
  if (!h || h->pid <= 0) return std::nullopt;
  if (!h->host.empty() && h->host != HostName()) return h;  // cannot be checked from here
  // kill(pid, 0) delivers nothing: it only asks whether the process exists (EPERM: it does).
  if (::kill(static_cast<pid_t>(h->pid), 0) == 0 || errno == EPERM) return h;
  return std::nullopt;
}

std::string LockedMessage(const std::string& session_path,
                          const std::optional<LockHolder>& holder) {
  const std::string who = holder && holder->pid != 0 ? holder->Describe() : "another program";
  return fmt::format("Session file '{}' is in use by {}; close it there first (its lock is '{}').",
                     session_path, who, LockPath(session_path));
}

std::string StaleLockMessage(const std::string& session_path, const LockHolder& stale) {
  return fmt::format(
      "Session file '{}' was locked by {}, which is no longer running; the lock was taken over.",
      session_path, stale.Describe());
}

}  // namespace rotorhq::sessions
