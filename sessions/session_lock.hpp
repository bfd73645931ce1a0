#pragma once
/// \file
/// The advisory lock of a session file: FILE.lock beside it, held (flock) by the one program that
/// writes the session and its journal (a workbench, `optimize --session`, `session new --force`,
/// `session upgrade`). The lock file names its holder in one JSON line:
///   {"pid": 4711, "host": "lab-3", "since": "2024-05-02 14:03:11", "since_unix": 1714651391,
///    "program": "rotorhq tui"}
/// so that a second opener can be told who holds the session. The kernel releases a flock when its
/// process ends, however it ends (SIGKILL, a crash): a lock file whose flock is free is stale (its
/// holder is gone) and is taken over, and the attempt says whose it was.
///
/// Use:
///   sessions::LockAttempt attempt = sessions::SessionLock::TryAcquire(path, "rotorhq optimize");
///   if (!attempt.lock.held()) throw FileError(sessions::LockedMessage(path, *attempt.holder));
///   if (attempt.stale) warn(sessions::StaleLockMessage(path, *attempt.stale));
///   ... write the session and its journal ...   // attempt.lock releases (and removes FILE.lock)
///                                                // when it goes out of scope

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace rotorhq::sessions {

/// FILE.lock for the session file FILE.
std::string LockPath(const std::string& session_path);

/// Who holds (or held) a lock.
struct LockHolder {
  long pid = 0;
  std::string host;
  std::string since;            ///< local time the lock was taken, "YYYY-MM-DD HH:MM:SS"
  std::int64_t since_unix = 0;  ///< the same, seconds since the epoch
  std::string program;          ///< e.g. "rotorhq tui"
  /// "pid 4711 on host lab-3 (rotorhq tui), since 2024-05-02 14:03:11"
  std::string Describe() const;
};

struct LockAttempt;

/// A held lock (movable, not copyable); releases it and removes FILE.lock on destruction.
class SessionLock {
 public:
  SessionLock() = default;
  ~SessionLock();
  SessionLock(SessionLock&& other) noexcept;
  SessionLock& operator=(SessionLock&& other) noexcept;
  SessionLock(const SessionLock&) = delete;
  SessionLock& operator=(const SessionLock&) = delete;

  /// Tries once, without waiting, to lock the session file `session_path` for `program`. The file
  /// itself need not exist, its folder must. Throws FileError (one sentence) when the lock file
  /// cannot be created or written (a missing folder, no permission).
  static LockAttempt TryAcquire(const std::string& session_path, std::string_view program);

  bool held() const { return fd_ >= 0; }
  /// The session file this lock is for ("" when not held).
  const std::string& session_path() const { return session_path_; }
  /// Releases the lock and removes FILE.lock (nothing when not held).
  void Release() noexcept;

 private:
  int fd_ = -1;
  std::string session_path_;
};

/// The result of SessionLock::TryAcquire.
struct LockAttempt {
  SessionLock lock;                  ///< held() when acquired
  std::optional<LockHolder> holder;  ///< who holds it, when not acquired (if the file says)
  std::optional<LockHolder> stale;   ///< the gone holder whose lock was taken over, if any
};

/// Reads the holder named in FILE.lock (nullopt when there is none or it cannot be read).
std::optional<LockHolder> ReadLockHolder(const std::string& session_path);

/// The holder named in FILE.lock while that process still runs (a program that has the session open
/// now, whose journal holds its unsaved work): nullopt when there is no lock file, or its process
/// on this host has ended (a crash's lock). A holder on another host cannot be checked and is
/// returned. Only reads: the lock is neither taken nor removed.
std::optional<LockHolder> RunningLockHolder(const std::string& session_path);

/// "Session file 's.json' is in use by pid 4711 on host lab-3 (rotorhq tui), since ...; ..."
std::string LockedMessage(const std::string& session_path, const std::optional<LockHolder>& holder);
/// "Session file 's.json' was locked by pid 4711 ... which is no longer running; the lock was taken
/// over."
std::string StaleLockMessage(const std::string& session_path, const LockHolder& stale);

}  // namespace rotorhq::sessions
