// The advisory lock of a session: one holder at a time (across processes and within one), the
// holder named (pid, host, since when, program), a stale lock (its holder killed) taken over and
// reported, the lock file removed on release, and a clear sentence where no lock can be made.
#include "sessions/session_lock.hpp"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>

#include "sessions/json_document.hpp"
#include "tests/sessions/test_files.hpp"

namespace rotorhq::sessions {
namespace {

using testing::TempDir;

// A child process that takes the lock, says whether it got it, and waits to be killed.
struct Holder {
  pid_t pid = -1;
  explicit Holder(const std::string& path) {
    int fds[2];
    if (::pipe(fds) != 0) throw std::runtime_error("pipe");
    pid = ::fork();
    if (pid == 0) {
      ::close(fds[0]);
      LockAttempt a = SessionLock::TryAcquire(path, "rotorhq optimize");
      const char ok = a.lock.held() ? 'y' : 'n';
      (void)::write(fds[1], &ok, 1);
      ::pause();
      ::_exit(0);
    }
    ::close(fds[1]);
    char ok = 0;
    if (::read(fds[0], &ok, 1) != 1 || ok != 'y') throw std::runtime_error("the child has no lock");
    ::close(fds[0]);
  }
  void Kill() {
    if (pid > 0) {
      ::kill(pid, SIGKILL);
      ::waitpid(pid, nullptr, 0);
      pid = -1;
    }
  }
  ~Holder() { Kill(); }
};

TEST(SessionLock, ASecondOpenerIsToldWhoHoldsIt) {
  TempDir dir;
  const std::string path = dir / "s.json";
  Holder child(path);
  LockAttempt second = SessionLock::TryAcquire(path, "rotorhq tui");
  EXPECT_FALSE(second.lock.held());
  ASSERT_TRUE(second.holder);
  EXPECT_EQ(second.holder->pid, child.pid);
  EXPECT_EQ(second.holder->program, "rotorhq optimize");
  EXPECT_FALSE(second.holder->host.empty());
  EXPECT_GT(second.holder->since_unix, 0);
  const std::string msg = LockedMessage(path, second.holder);
  EXPECT_NE(msg.find("pid " + std::to_string(child.pid)), std::string::npos) << msg;
  EXPECT_NE(msg.find("since " + second.holder->since), std::string::npos) << msg;
  EXPECT_NE(msg.find(path), std::string::npos) << msg;
}

TEST(SessionLock, AStaleLockIsTakenOverAndReported) {
  TempDir dir;
  const std::string path = dir / "s.json";
  Holder child(path);
  const long dead = child.pid;
  child.Kill();  // SIGKILL: no chance to release; FILE.lock still names it
  ASSERT_TRUE(std::filesystem::exists(LockPath(path)));
  LockAttempt a = SessionLock::TryAcquire(path, "rotorhq tui");
  ASSERT_TRUE(a.lock.held());
  ASSERT_TRUE(a.stale);
  EXPECT_EQ(a.stale->pid, dead);
  const std::string msg = StaleLockMessage(path, *a.stale);
  EXPECT_NE(msg.find("no longer running"), std::string::npos) << msg;
  ASSERT_TRUE(ReadLockHolder(path));
  EXPECT_EQ(ReadLockHolder(path)->pid, static_cast<long>(::getpid()));
}

TEST(SessionLock, OneHolderWithinAProcessTooAndReleaseRemovesTheFile) {
  TempDir dir;
  const std::string path = dir / "s.json";
  {
    LockAttempt first = SessionLock::TryAcquire(path, "a");
    ASSERT_TRUE(first.lock.held());
    EXPECT_FALSE(first.stale);
    LockAttempt second = SessionLock::TryAcquire(path, "b");
    EXPECT_FALSE(second.lock.held());
    ASSERT_TRUE(second.holder);
    EXPECT_EQ(second.holder->program, "a");
    SessionLock moved = std::move(first.lock);
    EXPECT_TRUE(moved.held());
    EXPECT_FALSE(first.lock.held());
  }
  EXPECT_FALSE(std::filesystem::exists(LockPath(path)));  // released cleanly: no stale file
  LockAttempt again = SessionLock::TryAcquire(path, "c");
  EXPECT_TRUE(again.lock.held());
  EXPECT_FALSE(again.stale);
}

// RunningLockHolder tells a session another program has open now from a crash's lock, without
// taking or removing the lock.
TEST(SessionLock, ARunningHolderIsToldFromACrashedOne) {
  TempDir dir;
  const std::string path = dir / "s.json";
  EXPECT_FALSE(RunningLockHolder(path));  // no lock file
  Holder child(path);
  const auto running = RunningLockHolder(path);
  ASSERT_TRUE(running);
  EXPECT_EQ(running->pid, child.pid);
  EXPECT_EQ(running->program, "rotorhq optimize");
  EXPECT_FALSE(SessionLock::TryAcquire(path, "rotorhq tui").lock.held());  // still the child's
  child.Kill();
  ASSERT_TRUE(std::filesystem::exists(LockPath(path)));
  EXPECT_FALSE(RunningLockHolder(path));                 // its process has ended
  EXPECT_TRUE(std::filesystem::exists(LockPath(path)));  // and the lock is left as it was
  LockAttempt next = SessionLock::TryAcquire(path, "rotorhq tui");
  ASSERT_TRUE(next.stale);  // the next opener still reports the crash
  EXPECT_EQ(next.stale->pid, running->pid);
}

TEST(SessionLock, NoLockInAMissingFolderIsOneSentence) {
  TempDir dir;
  const std::string path = dir / "missing/s.json";
  try {
    (void)SessionLock::TryAcquire(path, "rotorhq tui");
    FAIL();
  } catch (const FileError& e) {
    EXPECT_NE(std::string(e.what()).find("missing' does not exist"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace rotorhq::sessions
