// The workbench's document as a rotorhq session file (sessions/): field-by-field copies, atomic saves,
// and the journal of history records.
#include "ui/app/session_store.hpp"

#include <fmt/format.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <ctime>
#include <map>
#include <mutex>

#include "sessions/journal.hpp"
#include "sessions/session.hpp"
#include "sessions/session_file.hpp"
#include "sessions/spec_file.hpp"

namespace rotorhq::ui {
namespace {

WorkbenchDocument FromSession(const sessions::Session& s) {
  WorkbenchDocument d;
  d.name = s.name;
  d.aircraft = s.aircraft;
  d.design = s.design;
  d.initial_design = s.initial_design;
  d.bounds = s.bounds;
  d.links = s.links;
  d.spec_file = s.spec_file;
  d.problem = s.problem;
  d.settings = s.optimizer;
  d.history = s.history;
  d.notes = s.notes;
  d.ui_state = s.view.is_object() ? s.view : nlohmann::json::object();
  return d;
}

sessions::Session ToSession(const WorkbenchDocument& d) {
  sessions::Session s;
  s.name = d.name;
  s.aircraft = d.aircraft;
  s.design = d.design;
  s.initial_design = d.initial_design;
  s.bounds = d.bounds;
  s.links = d.links;
  for (int i = 0; i < kNumDesignVariables; ++i) {
    auto& l = s.links[static_cast<std::size_t>(i)];
    if (l.empty()) l = std::string(DesignTable()[static_cast<std::size_t>(i)].link);
  }
  s.spec_file = d.spec_file;
  s.problem = d.problem;
  s.optimizer = d.settings;
  s.history = d.history;
  s.notes = d.notes;
  s.view = d.ui_state;
  return s;
}

bool FileExists(const std::string& path) {
  struct stat st {};
  return !path.empty() && ::stat(path.c_str(), &st) == 0;
}

class SessionFileStore final : public SessionStore {
 public:
  std::string Describe() const override { return "rotorhq session file"; }

  bool Exists(const std::string& path) const override { return FileExists(path); }

  WorkbenchDocument Load(const std::string& path) const override {
    sessions::LoadedSession loaded = sessions::LoadSession(path);
    WorkbenchDocument d = FromSession(loaded.session);
    std::string msg;
    for (const auto& n : loaded.notices) msg += (msg.empty() ? "" : " ") + n;
    for (const auto& w : loaded.warnings) msg += (msg.empty() ? "warning: " : " warning: ") + w;
    d.load_message = msg;
    // The records replayed from the journal are on disk already (in the journal).
    SetPersisted(path, d.history.size());
    return d;
  }

  std::string Save(const std::string& path, const WorkbenchDocument& doc) const override {
    std::lock_guard<std::mutex> lock(mutex_);
    std::string notice;
    if (persisted_.count(path) == 0) {
      for (const std::string& n : sessions::CreateSessionFile(ToSession(doc), path, /*overwrite=*/true))
        notice += (notice.empty() ? "" : " ") + n;
    } else {
      notice = sessions::SaveSession(ToSession(doc), path).journal_problem;
    }
    persisted_[path] = doc.history.size();
    return notice;
  }

  std::string SaveJournal(const std::string& path, const WorkbenchDocument& doc) const override {
    if (!FileExists(path)) {
      // No file yet: the whole session goes to the chosen path, or to a new file in the current folder.
      std::string target = path;
      if (target.empty()) {
        char stamp[32];
        const std::time_t now = std::time(nullptr);
        std::strftime(stamp, sizeof stamp, "%Y%m%d-%H%M%S", std::localtime(&now));
        target = fmt::format("rotorhq-unsaved-{}-{}.json", stamp, ::getpid());
      }
      (void)sessions::CreateSessionFile(ToSession(doc), target, /*overwrite=*/false);
      return target;
    }
    JournalRecords(path, doc);
    return sessions::JournalPath(path);
  }

  void JournalRecords(const std::string& path, const WorkbenchDocument& doc) const override {
    if (!FileExists(path)) return;
    std::lock_guard<std::mutex> lock(mutex_);
    std::size_t& done = persisted_[path];
    if (done >= doc.history.size()) return;
    sessions::Journal journal(path);
    for (std::size_t i = done; i < doc.history.size(); ++i) {
      journal.Append(i, doc.history[i]);
      done = i + 1;
    }
  }

  hq::ChartSet Charts(const std::string& path, const WorkbenchDocument& doc) const override {
    return sessions::ResolveCharts(ToSession(doc), path);
  }

 private:
  void SetPersisted(const std::string& path, std::size_t n) const {
    std::lock_guard<std::mutex> lock(mutex_);
    persisted_[path] = n;
  }
  mutable std::mutex mutex_;
  mutable std::map<std::string, std::size_t> persisted_;
};

}  // namespace

std::unique_ptr<SessionStore> MakeSessionFileStore() { return std::make_unique<SessionFileStore>(); }

}  // namespace rotorhq::ui
