#include "src/case.hpp"

#include <fmt/core.h>
#include <sys/stat.h>

#include <cerrno>
#include <cstdio>

#include "sessions/session_file.hpp"
#include "sessions/spec_file.hpp"

namespace rotorhq::cli {
namespace {

Case FromSession(sessions::Session session, std::string label, std::string path,
                 hq::ChartSet charts) {
  Case c;
  c.label = std::move(label);
  c.session_path = std::move(path);
  c.session = std::move(session);
  c.charts = std::move(charts);
  return c;
}

}  // namespace

Case DefaultCase() {
  return FromSession(sessions::MakePreset(sessions::kDefaultPreset),
                     fmt::format("built-in {}", sessions::kDefaultPreset), "",
                     sessions::LoadBuiltInSpec());
}

Case LoadCaseForCommand(const std::string& session_path) {
  if (session_path.empty()) return DefaultCase();
  struct stat st {};
  if (::lstat(session_path.c_str(), &st) != 0 && errno == ENOENT) {
    // Creating writes: not behind the back of a workbench that holds this (new) session.
    const sessions::SessionLock lock = LockSessionOrThrow(session_path, "rotorhq");
    sessions::Session session = sessions::MakePreset(sessions::kDefaultPreset);
    for (const std::string& notice :
         sessions::CreateSessionFile(session, session_path, /*overwrite=*/false)) {
      fmt::print(stderr, "rotorhq: {}\n", notice);
    }
    fmt::print(stderr, "rotorhq: session file '{}' did not exist; created it from preset {}.\n",
               session_path, sessions::kDefaultPreset);
    hq::ChartSet charts = sessions::ResolveCharts(session, session_path);
    return FromSession(std::move(session), session_path, session_path, std::move(charts));
  }
  sessions::LoadedSession loaded = sessions::LoadSession(session_path);
  for (const std::string& w : loaded.warnings) fmt::print(stderr, "rotorhq: warning: {}\n", w);
  for (const std::string& n : loaded.notices) fmt::print(stderr, "rotorhq: {}\n", n);
  hq::ChartSet charts = sessions::ResolveCharts(loaded.session, session_path);
  return FromSession(std::move(loaded.session), session_path, session_path, std::move(charts));
}

sessions::SessionLock LockSessionOrThrow(const std::string& session_path,
                                         std::string_view program) {
  sessions::LockAttempt attempt;
  try {
    attempt = sessions::SessionLock::TryAcquire(session_path, program);
  } catch (const sessions::FileError&) {
    // No lock file can be made there (a missing folder, no permission): no one else can write the
    // session either, and the command's own read or write says what is wrong in its words.
    return {};
  }
  if (!attempt.lock.held()) {
    throw sessions::FileError(sessions::LockedMessage(session_path, attempt.holder));
  }
  if (attempt.stale) {
    fmt::print(stderr, "rotorhq: {}\n", sessions::StaleLockMessage(session_path, *attempt.stale));
  }
  return std::move(attempt.lock);
}

Case LoadCaseForWriting(const std::string& session_path, std::string_view program) {
  if (session_path.empty()) return DefaultCase();
  auto lock = std::make_shared<sessions::SessionLock>(LockSessionOrThrow(session_path, program));
  // LoadCaseForCommand creates a missing file under its own lock: ours is released for it.
  struct stat st {};
  const bool missing = ::lstat(session_path.c_str(), &st) != 0 && errno == ENOENT;
  if (missing) {
    lock->Release();
    Case c = LoadCaseForCommand(session_path);
    c.lock = std::make_shared<sessions::SessionLock>(LockSessionOrThrow(session_path, program));
    return c;
  }
  Case c = LoadCaseForCommand(session_path);
  c.lock = std::move(lock);
  return c;
}

void AddSessionOption(CLI::App* cmd, std::string& session_path) {
  cmd->add_option("--session", session_path,
                  "session file to work on (created from preset bo105-hover if it does not exist); "
                  "default: the built-in bo105-hover case");
}

}  // namespace rotorhq::cli
