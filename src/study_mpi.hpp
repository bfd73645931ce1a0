#pragma once
/// \file
/// The distribution of a study's points over MPI ranks (`mpirun -n N rotorhq study ...`). Dynamic
/// scheduling: rank 0 hands out point indices one at a time and keeps two outstanding per rank (its
/// own computing thread included), so a slow point never stalls a rank and no rank waits for its
/// next index; every finished row comes back to rank 0, which alone writes the CSV. One computing
/// thread per rank. Built only when CMake found MPI (ROTORHQ_HAVE_MPI); otherwise MpiAvailable() is
/// false and a launch by mpirun with more than one process is refused (each copy would run the whole
/// study).

#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace rotorhq::cli {

/// True when this process was started by mpirun / an MPI launcher (its environment says so).
bool LaunchedByMpi();
/// The size of the job the launcher says this process is in (1 when not launched by one).
int LaunchedJobSize();
/// True when this rotorhq was built with MPI.
bool MpiAvailable();

/// What the ranks measured.
struct MpiRunStats {
  int ranks = 1;
  long long points = 0;
  /// Summed over ranks: time inside MPI calls (sends, receives, probes) with work in hand: the
  /// layer's cost per point.
  double mpi_seconds = 0;
  /// Summed over ranks other than 0: time waiting with nothing to compute (before the first point
  /// and after the last: the start and the end of the job, not the layer's cost).
  double idle_seconds = 0;
};

/// An MPI job, initialised by the constructor (MPI_THREAD_FUNNELED) and finalised when it goes
/// (it cannot be copied). Throws std::runtime_error when MPI is not built in.
class MpiJob {
 public:
  MpiJob();
  int rank() const { return rank_; }
  int size() const { return size_; }
  /// True on every rank when `ok` is true on every rank (a collective).
  bool AllOk(bool ok) const;
  /// Rank 0's `ok`, on every rank (a collective).
  bool RootOk(bool ok) const;
  /// Ends the whole job at once (a failure on one rank that the others cannot learn of).
  [[noreturn]] void Abort(int code) const;
  /// Computes `indices` over the ranks (a collective: every rank calls it with the same indices).
  /// `compute(index)` returns a row's text; on rank 0 `on_row(index, text)` receives every row, in
  /// the order they finish, on the calling thread; `stop()` (rank 0) stops handing out new points.
  MpiRunStats Run(const std::vector<long long>& indices,
                  const std::function<std::string(long long)>& compute,
                  const std::function<void(long long, const std::string&)>& on_row,
                  const std::function<bool()>& stop);

 private:
  int rank_ = 0;
  int size_ = 1;
  std::unique_ptr<void, void (*)(void*)> finalize_{nullptr, nullptr};  // MPI_Finalize at the end
};

}  // namespace rotorhq::cli
