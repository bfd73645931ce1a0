#include "src/study_mpi.hpp"

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <mutex>
#include <stdexcept>
#include <thread>

#ifdef ROTORHQ_HAVE_MPI
#include <mpi.h>
#endif

namespace rotorhq::cli {

namespace {

const char* const kRankVariables[] = {"OMPI_COMM_WORLD_SIZE", "PMIX_SIZE", "PMI_SIZE",
                                      "MPI_LOCALNRANKS"};

}  // namespace

bool LaunchedByMpi() {
  for (const char* v : kRankVariables) {
    if (std::getenv(v)) return true;
  }
  return std::getenv("PMIX_RANK") != nullptr || std::getenv("PMI_RANK") != nullptr;
}

int LaunchedJobSize() {
  for (const char* v : kRankVariables) {
    if (const char* s = std::getenv(v)) return std::max(1, std::atoi(s));
  }
  return 1;
}

#ifndef ROTORHQ_HAVE_MPI

bool MpiAvailable() { return false; }
MpiJob::MpiJob() { throw std::runtime_error("this rotorhq was built without MPI"); }
bool MpiJob::AllOk(bool ok) const { return ok; }
bool MpiJob::RootOk(bool ok) const { return ok; }
void MpiJob::Abort(int code) const { std::exit(code); }
MpiRunStats MpiJob::Run(const std::vector<long long>&, const std::function<std::string(long long)>&,
                        const std::function<void(long long, const std::string&)>&,
                        const std::function<bool()>&) {
  return {};
}

#else

namespace {

constexpr int kTagWork = 1;
constexpr int kTagStop = 2;
constexpr int kTagResult = 3;
// Points each rank has in hand: one computing, one waiting, so that it never waits for rank 0.
constexpr int kInFlight = 2;

double Now() {
  using namespace std::chrono;
  return duration<double>(steady_clock::now().time_since_epoch()).count();
}

// Time spent in MPI calls on this rank (a blocking receive with nothing in hand is idle time, not
// the layer's cost: counted apart).
struct MpiClock {
  double seconds = 0;
  double idle = 0;
  template <class F>
  auto Idle(F f) {
    const double t0 = Now();
    auto r = f();
    idle += Now() - t0;
    return r;
  }
  template <class F>
  auto operator()(F f) {
    const double t0 = Now();
    auto r = f();
    seconds += Now() - t0;
    return r;
  }
};

std::string Pack(long long index, const std::string& text) {
  std::string buf(sizeof(std::int64_t), '\0');
  const auto i = static_cast<std::int64_t>(index);
  std::memcpy(buf.data(), &i, sizeof i);
  return buf + text;
}

// Rank 0's own computing thread: indices in, rows out.
class LocalWorker {
 public:
  explicit LocalWorker(const std::function<std::string(long long)>& compute)
      : compute_(compute), thread_([this] { Loop(); }) {}
  ~LocalWorker() {
    {
      std::lock_guard<std::mutex> l(m_);
      quit_ = true;
    }
    cv_.notify_all();
    thread_.join();
  }
  void Give(long long index) {
    {
      std::lock_guard<std::mutex> l(m_);
      in_.push_back(index);
    }
    cv_.notify_all();
  }
  // Waits up to `timeout_s` for a finished row.
  bool Take(long long& index, std::string& text, double timeout_s) {
    std::unique_lock<std::mutex> l(m_);
    done_cv_.wait_for(l, std::chrono::duration<double>(timeout_s), [this] { return !out_.empty(); });
    if (out_.empty()) return false;
    index = out_.front().first;
    text = std::move(out_.front().second);
    out_.pop_front();
    return true;
  }

 private:
  void Loop() {
    for (;;) {
      long long index = 0;
      {
        std::unique_lock<std::mutex> l(m_);
        cv_.wait(l, [this] { return quit_ || !in_.empty(); });
        if (quit_) return;
        index = in_.front();
        in_.pop_front();
      }
      std::string text = compute_(index);
      {
        std::lock_guard<std::mutex> l(m_);
        out_.emplace_back(index, std::move(text));
      }
      done_cv_.notify_all();
    }
  }
  const std::function<std::string(long long)>& compute_;
  std::mutex m_;
  std::condition_variable cv_, done_cv_;
  std::deque<long long> in_;
  std::deque<std::pair<long long, std::string>> out_;
  bool quit_ = false;
  std::thread thread_;  // last: starts after the members above exist
};

}  // namespace

bool MpiAvailable() { return true; }

MpiJob::MpiJob() {
  int provided = 0;
  MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
  if (provided < MPI_THREAD_FUNNELED) {
    // Rank 0 computes on a thread of its own while its main thread calls MPI.
    if (rank_ == 0) std::fprintf(stderr, "rotorhq: this MPI does not allow threads (MPI_THREAD_FUNNELED).\n");
    MPI_Abort(MPI_COMM_WORLD, 2);
  }
  // A non-null pointer whose deleter finalizes: the job ends with the object, exactly once.
  static int token = 0;
  finalize_ = {&token, [](void*) { MPI_Finalize(); }};
}

bool MpiJob::AllOk(bool ok) const {
  int mine = ok ? 1 : 0, all = 0;
  MPI_Allreduce(&mine, &all, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD);
  return all == 1;
}

bool MpiJob::RootOk(bool ok) const {
  int flag = ok ? 1 : 0;
  MPI_Bcast(&flag, 1, MPI_INT, 0, MPI_COMM_WORLD);
  return flag == 1;
}

void MpiJob::Abort(int code) const {
  MPI_Abort(MPI_COMM_WORLD, code);
  std::exit(code);
}

MpiRunStats MpiJob::Run(const std::vector<long long>& indices,
                        const std::function<std::string(long long)>& compute,
                        const std::function<void(long long, const std::string&)>& on_row,
                        const std::function<bool()>& stop) {
  MpiClock clock;
  long long computed = 0;
  if (rank_ == 0) {
    LocalWorker local(compute);
    std::size_t next = 0;
    std::vector<int> outstanding(static_cast<std::size_t>(size_), 0);
    std::vector<bool> stopped(static_cast<std::size_t>(size_), false);
    auto more = [&] { return next < indices.size() && !stop(); };
    auto send_stop = [&](int r) {
      clock([&] { return MPI_Send(nullptr, 0, MPI_LONG_LONG, r, kTagStop, MPI_COMM_WORLD); });
      stopped[static_cast<std::size_t>(r)] = true;
    };
    auto feed = [&](int r) {
      while (outstanding[static_cast<std::size_t>(r)] < kInFlight && more()) {
        long long i = indices[next++];
        ++outstanding[static_cast<std::size_t>(r)];
        if (r == 0) {
          local.Give(i);
        } else {
          clock([&] { return MPI_Send(&i, 1, MPI_LONG_LONG, r, kTagWork, MPI_COMM_WORLD); });
        }
      }
      if (r != 0 && outstanding[static_cast<std::size_t>(r)] == 0 &&
          !stopped[static_cast<std::size_t>(r)]) {
        send_stop(r);
      }
    };
    for (int r = 0; r < size_; ++r) feed(r);
    auto busy = [&] {
      for (int n : outstanding) {
        if (n > 0) return true;
      }
      return false;
    };
    std::string buffer;
    while (busy()) {
      bool any = false;
      for (;;) {
        int flag = 0;
        MPI_Status status;
        clock([&] {
          return MPI_Iprobe(MPI_ANY_SOURCE, kTagResult, MPI_COMM_WORLD, &flag, &status);
        });
        if (!flag) break;
        int bytes = 0;
        MPI_Get_count(&status, MPI_CHAR, &bytes);
        buffer.resize(static_cast<std::size_t>(bytes));
        clock([&] {
          return MPI_Recv(buffer.data(), bytes, MPI_CHAR, status.MPI_SOURCE, kTagResult,
                          MPI_COMM_WORLD, MPI_STATUS_IGNORE);
        });
        std::int64_t index = 0;
        std::memcpy(&index, buffer.data(), sizeof index);
        on_row(index, buffer.substr(sizeof index));
        --outstanding[static_cast<std::size_t>(status.MPI_SOURCE)];
        feed(status.MPI_SOURCE);
        any = true;
      }
      long long index = 0;
      std::string text;
      // Rank 0's own rows; the wait is the polling interval of the other ranks' results, which
      // costs them nothing: each has its next point in hand.
      while (local.Take(index, text, any ? 0.0 : 0.001)) {
        ++computed;
        on_row(index, text);
        --outstanding[0];
        feed(0);
        any = true;
      }
    }
    for (int r = 1; r < size_; ++r) {
      if (!stopped[static_cast<std::size_t>(r)]) send_stop(r);
    }
  } else {
    std::deque<long long> queue;
    bool stopping = false;
    auto receive = [&](bool block) {
      for (;;) {
        MPI_Status status;
        if (!block) {
          int flag = 0;
          clock([&] { return MPI_Iprobe(0, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &status); });
          if (!flag) return;
        }
        long long i = 0;
        auto recv = [&] { return MPI_Recv(&i, 1, MPI_LONG_LONG, 0, MPI_ANY_TAG, MPI_COMM_WORLD, &status); };
        if (block) {
          clock.Idle(recv);
        } else {
          clock(recv);
        }
        if (status.MPI_TAG == kTagStop) {
          stopping = true;
          return;
        }
        queue.push_back(i);
        block = false;
      }
    };
    while (!stopping) {
      receive(queue.empty());
      if (queue.empty()) continue;
      const long long i = queue.front();
      queue.pop_front();
      const std::string msg = Pack(i, compute(i));
      ++computed;
      clock([&] {
        return MPI_Send(msg.data(), static_cast<int>(msg.size()), MPI_CHAR, 0, kTagResult,
                        MPI_COMM_WORLD);
      });
    }
  }
  MpiRunStats stats;
  stats.ranks = size_;
  double mine[2] = {clock.seconds, clock.idle}, all[2] = {0, 0};
  MPI_Reduce(mine, all, 2, MPI_DOUBLE, MPI_SUM, 0, MPI_COMM_WORLD);
  stats.mpi_seconds = all[0];
  stats.idle_seconds = all[1];
  MPI_Reduce(&computed, &stats.points, 1, MPI_LONG_LONG, MPI_SUM, 0, MPI_COMM_WORLD);
  return stats;
}

#endif

}  // namespace rotorhq::cli
