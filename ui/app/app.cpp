#include "ui/app/app.hpp"

#include <fcntl.h>
#include <poll.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <stdexcept>
#include <string>

#include "sessions/spec_file.hpp"
#include "sessions/stop_signal.hpp"
#include "ui/app/controller.hpp"
#include "ui/app/core_optimizer_driver.hpp"
#include "ui/app/eval_worker.hpp"
#include "ui/panels/screen.hpp"
#include "ui/term/terminal.hpp"

namespace rotorhq::ui {
namespace {

// The self-pipe: the worker, the optimizer and the stop signals (SIGHUP, SIGTERM, SIGINT:
// sessions/stop_signal's handlers, given the pipe by SetStopWakeFd) wake the UI thread by writing a
// byte; the loop then reads sessions::StopRequested().
std::atomic<int> g_wake_fd{-1};

void Wake() {
  const int fd = g_wake_fd.load();
  if (fd >= 0) {
    const char b = 1;
    [[maybe_unused]] auto r = ::write(fd, &b, 1);
  }
}

class WakePipe {
 public:
  WakePipe() {
    if (::pipe(fd_) != 0) throw std::runtime_error("cannot create the workbench's wake-up pipe.");
    for (int f : fd_) ::fcntl(f, F_SETFL, ::fcntl(f, F_GETFL) | O_NONBLOCK);
    g_wake_fd = fd_[1];
  }
  ~WakePipe() {
    g_wake_fd = -1;
    ::close(fd_[0]);
    ::close(fd_[1]);
  }
  int read_fd() const { return fd_[0]; }
  int write_fd() const { return fd_[1]; }
  void Drain() {
    char buf[256];
    while (::read(fd_[0], buf, sizeof buf) > 0) {
    }
  }

 private:
  int fd_[2];
};

// While the workbench runs, the stop signals (kill -INT included; Ctrl-C itself is a key) write to
// the wake pipe, and a second one is ignored (the journal is written and the terminal restored
// first); afterwards, however the workbench ends, the pipe is forgotten before it is closed and a
// second signal terminates again, as for the commands.
class StopSignalsWakeThePipe {
 public:
  explicit StopSignalsWakeThePipe(int fd) {
    sessions::SetStopWakeFd(fd);
    sessions::InstallStopSignalHandlers(sessions::SecondSignal::kIsIgnored);
    sessions::InstallInterruptHandler(sessions::SecondSignal::kIsIgnored);
  }
  ~StopSignalsWakeThePipe() {
    sessions::SetStopWakeFd(-1);
    try {
      sessions::InstallStopSignalHandlers();
      sessions::InstallInterruptHandler();
    } catch (const std::exception&) {
      // sigaction cannot fail for these signals; nothing to restore otherwise.
    }
  }
  StopSignalsWakeThePipe(const StopSignalsWakeThePipe&) = delete;
  StopSignalsWakeThePipe& operator=(const StopSignalsWakeThePipe&) = delete;
};

std::string FirstLine(const std::string& s) {
  std::string line = s.substr(0, s.find('\n'));
  if (line.size() > 200) line.resize(200);
  return line;
}

}  // namespace

int RunWorkbench(const std::string& session_path) {
  return RunWorkbench(session_path, WorkbenchServices{});
}

int RunWorkbench(const std::string& session_path, WorkbenchServices services) {
  if (!services.optimizer) services.optimizer = MakeCoreOptimizerDriver();
  if (!services.store) services.store = MakeSessionFileStore();
  if (!services.overlay) services.overlay = MakeLowOrderOverlay();
  if (!services.margin_search) services.margin_search = MakeCoreMarginSearchDriver();

  // Everything that can fail for a user reason fails here, before the screen is taken: a file that
  // cannot be read, a new session in a folder where it could never be saved.
  WorkbenchDocument doc = NewDocument();
  hq::ChartSet charts;
  LockStatus lock;
  lock.locked = true;
  std::string lock_problem;  // the session's folder does not let us lock it: viewed read-only
  try {
    if (!session_path.empty()) {
      const bool exists = services.store->Exists(session_path);
      try {
        lock = services.store->Lock(session_path);
      } catch (const std::exception& e) {
        if (!exists) throw;
        lock.locked = false;
        lock_problem = e.what();
      }
      if (exists) {
        // Held elsewhere: the file as saved (the holder's journal is its work in progress).
        doc = lock.locked ? services.store->Load(session_path)
                          : services.store->LoadSaved(session_path);
      }
    }
    charts = services.store->Charts(session_path, doc);
  } catch (const std::exception& e) {
    throw std::invalid_argument(e.what());
  }
  // Told with what opening found (the log has them all; the status line shows the first).
  if (!lock.notice.empty()) doc.load_messages.push_back(lock.notice);
  auto wb = std::make_unique<Workbench>(std::move(doc), charts, session_path);

  WakePipe wake;
  // A stop requested before (a test, an earlier workbench in this process) is forgotten, and the
  // handlers are armed again (SA_RESETHAND disarmed the one that fired).
  sessions::ClearStopRequest();
  const StopSignalsWakeThePipe stop_signals(wake.write_fd());
  std::string farewell;
  {
    Terminal term(TerminalOptionsFromEnvironment());
    EvalWorker worker(services.overlay, Wake);
    services.optimizer->SetWakeup(Wake);
    services.margin_search->SetWakeup(Wake);
    Services sv{&worker, services.optimizer.get(), services.store.get(), services.overlay,
                services.margin_search.get(), services.report};
    Controller ctl(std::move(wb), charts, sv, term.size());
    if (!lock_problem.empty()) {
      ctl.OpenReadOnly(lock_problem);
    } else if (!lock.locked) {
      ctl.AskReadOnly(lock.holder);
    }

    using Clock = std::chrono::steady_clock;
    int tick = 0;
    auto last_tick = Clock::now();
    bool need_frame = true;
    bool was_busy = false;
    while (!ctl.quit_requested()) {
      if (sessions::StopRequested()) {
        farewell = ctl.SaveJournal();
        break;
      }
      while (auto key = term.ReadKey()) {
        if (key->code == Key::Code::kResize) {
          term.Invalidate();
          ctl.SetScreen(term.size());
        }
        ctl.HandleKey(*key);
        need_frame = true;
        if (ctl.quit_requested()) break;
      }
      if (ctl.quit_requested()) break;
      if (ctl.TakeRedrawRequest()) term.Invalidate();
      if (ctl.Poll()) need_frame = true;
      const std::string stray = term.TakeCapturedOutput();
      if (!stray.empty()) {
        // Something wrote to stdout/stderr: caught, so the screen stays intact; shown, so it is not
        // lost (all of it is printed again after the workbench closes).
        ctl.ShowExternalOutput(FirstLine(stray));
        need_frame = true;
      }
      const bool busy = ctl.Busy();
      if (busy != was_busy) need_frame = true;  // the busy mark must go as soon as the work ends
      was_busy = busy;
      if (busy && Clock::now() - last_tick >= std::chrono::milliseconds(100)) {
        ++tick;
        last_tick = Clock::now();
        need_frame = true;
      }
      if (need_frame) {
        const Size sz = term.size();
        term.Present(Render(ctl.MakeSnapshot(term.caps(), tick), sz.w, sz.h));
        need_frame = false;
      }
      pollfd fds[3] = {{term.input_fd(), POLLIN, 0},
                       {wake.read_fd(), POLLIN, 0},
                       {term.capture_fd(), POLLIN, 0}};
      const int nfds = term.capture_fd() >= 0 ? 3 : 2;
      ::poll(fds, static_cast<nfds_t>(nfds), busy ? 100 : 1000);
      wake.Drain();
    }
    services.optimizer->SetWakeup({});
    if (services.optimizer->prepared()) services.optimizer->Stop();
    services.margin_search->SetWakeup({});
    services.margin_search->Cancel();  // joined with the services, after the terminal is restored
  }  // worker joined, terminal restored
  if (!farewell.empty()) {
    const std::string line = "rotorhq: terminated by a signal; " + farewell + "\n";
    [[maybe_unused]] auto r = ::write(2, line.data(), line.size());
  }
  return 0;
}

}  // namespace rotorhq::ui
