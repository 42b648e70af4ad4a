// The job farm: independent jobs (a sweep's (point, seed) trainings) spread over the ranks of an MPI world, and the
// same jobs run one after another in one process when no MPI launcher started this one.
//
// Protocol (MPI point-to-point, nothing hand-made over sockets): rank 0 holds the list of pending jobs and hands
// out one job index at a time to whichever rank asks, so a slow job never holds up the others; it also runs jobs
// itself, on a second thread, while its main thread answers requests (MPI_THREAD_FUNNELED: only the main thread
// calls MPI). A worker asks, runs the job, reports done / stopped / failed with the job index, and asks again.
// A job publishes its own files (the farm carries only indices and status), so the ranks must share the run folder
// (one machine, or a cluster file system). Which rank ran a job changes nothing a job writes.
#pragma once

#include <exception>
#include <functional>
#include <string>
#include <vector>

namespace exo::farm {

/// The MPI world of this process. MPI is initialised only when an MPI launcher started the process (mpirun /
/// mpiexec of Open MPI, MPICH's Hydra, or Slurm's srun with PMI/PMIx: their environment variables say so);
/// otherwise this is a world of one process and no MPI function is ever called.
class World {
 public:
  World(int& argc, char**& argv);
  ~World();
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  bool mpi() const { return mpi_; }
  int rank() const { return rank_; }
  int size() const { return size_; }
  /// Ranks on this machine (MPI_COMM_TYPE_SHARED), 1 without MPI.
  int local_size() const { return local_size_; }
  /// Ends every rank with `code` (MPI_Abort); without MPI, std::exit(code).
  [[noreturn]] void abort(int code) const;

 private:
  bool mpi_ = false;
  int rank_ = 0, size_ = 1, local_size_ = 1;
};

/// Whether the environment says an MPI launcher started this process (the test World uses).
bool launched_by_mpi();

/// How a job ended, as the farm reports it.
struct Outcome {
  enum class Kind { kDone, kStopped, kFailed };
  Kind kind = Kind::kDone;
  int exit_code = 0;      ///< for kFailed: the stage exit code the failure maps to.
  std::string message;    ///< for kFailed: what went wrong (the rank's exception text).
  int job = -1;           ///< the job it concerns (-1: none).
  int rank = 0;           ///< the rank it happened on.
};

/// What the farm did, as seen from this rank.
struct FarmResult {
  Outcome outcome;             ///< kDone when every job finished; else the first stop or failure (rank 0 sees all).
  std::vector<int> jobs_here;  ///< the jobs this rank ran, in order.
  double wait_s = 0;           ///< [s] this rank spent between asking for a job and getting its answer.
  int requests = 0;            ///< how many times it asked (workers; rank 0's own jobs need no message).
};

/// Maps an exception thrown by a job to (exit code, message): the caller's convention (the stage exit codes).
using Classify = std::function<Outcome(const std::exception_ptr&)>;

/// Runs `run(job, stop)` for every job of `pending` over the world's ranks (rank 0 dispatches; every rank, rank 0
/// included, runs jobs). `pending` is read on rank 0 only. `stop` is this process's stop request (a signal); a job
/// sees true from its stop argument once this rank must stop (its own signal, or another rank failed) and should
/// then throw exo::StopRequested after saving what it can. Returns on every rank once no job runs anywhere: after
/// all jobs, or after a failure or stop (rank 0 then tells the others to stop and waits up to `grace_s` for
/// them; a rank that does not answer is aborted with MPI_Abort).
/// `on_done(job, rank)`, when given, is called on rank 0's main thread as each job finishes (progress lines).
FarmResult run_jobs(const World& world, const std::vector<int>& pending,
                    const std::function<void(int job, const std::function<bool()>& stop)>& run,
                    const std::function<bool()>& stop, const Classify& classify, double grace_s = 60,
                    const std::function<void(int job, int rank)>& on_done = nullptr);

}  // namespace exo::farm
