#include "sessions/stop_signal.hpp"

#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstring>
#include <initializer_list>
#include <stdexcept>
#include <string>

namespace rotorhq::sessions {
namespace {

// A lock-free atomic is the only kind a signal handler may touch besides volatile sig_atomic_t.
static_assert(std::atomic<int>::is_always_lock_free,
              "the stop flag must be lock-free to be async-signal-safe");
std::atomic<int> g_stop_signal{0};

extern "C" void OnStopSignal(int signal) { g_stop_signal.store(signal, std::memory_order_relaxed); }

void Install(std::initializer_list<int> signals) {
  struct sigaction action {};
  action.sa_handler = &OnStopSignal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESETHAND;  // no SA_RESTART: blocking calls return with EINTR
  for (int signal : signals) {
    if (::sigaction(signal, &action, nullptr) != 0) {
      throw std::runtime_error(std::string("sigaction failed: ") + std::strerror(errno));
    }
  }
}

}  // namespace

void InstallStopSignalHandlers() { Install({SIGHUP, SIGTERM}); }

void InstallInterruptHandler() { Install({SIGINT}); }

bool StopRequested() noexcept { return g_stop_signal.load(std::memory_order_relaxed) != 0; }

int StopSignal() noexcept { return g_stop_signal.load(std::memory_order_relaxed); }

void RequestStop(int signal) noexcept { g_stop_signal.store(signal, std::memory_order_relaxed); }

void ClearStopRequest() noexcept { g_stop_signal.store(0, std::memory_order_relaxed); }

}  // namespace rotorhq::sessions
