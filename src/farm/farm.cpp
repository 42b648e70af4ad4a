#include "farm/farm.h"

/* the C API only: the deprecated C++ bindings would need libmpi_cxx */
#define OMPI_SKIP_MPICXX 1
#define MPICH_SKIP_MPICXX 1
#include <mpi.h>
#include <sys/prctl.h>
#include <unistd.h>
#include <csignal>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <exception>
#include <thread>

namespace exo::farm {

namespace {

constexpr int kTagStatus = 11;   // worker → 0: int[3] {kind, job, exit_code}
constexpr int kTagMessage = 12;  // worker → 0: the failure text (after a kFailed status)
constexpr int kTagAssign = 13;   // 0 → worker: int job, or -1: no more jobs, stop

enum StatusKind : int { kReady = 0, kStopped = 1, kFailed = 2 };

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

Outcome run_one(int job, const std::function<void(int, const std::function<bool()>&)>& run,
                const std::function<bool()>& stop, const Classify& classify, int rank) {
  try {
    run(job, stop);
    return {Outcome::Kind::kDone, 0, "", job, rank};
  } catch (...) {
    Outcome o = classify(std::current_exception());
    o.job = job;
    o.rank = rank;
    return o;
  }
}

/* a worker: ask, run, report, until rank 0 answers -1 */
FarmResult worker(const World& world, const std::function<void(int, const std::function<bool()>&)>& run,
                  const std::function<bool()>& stop, const Classify& classify) {
  FarmResult r;
  int status[3] = {kReady, -1, 0};
  for (;;) {
    const auto t0 = Clock::now();
    MPI_Send(status, 3, MPI_INT, 0, kTagStatus, MPI_COMM_WORLD);
    int job = -1;
    MPI_Recv(&job, 1, MPI_INT, 0, kTagAssign, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    r.wait_s += seconds_since(t0);
    ++r.requests;
    if (job < 0 || status[0] != kReady) break;
    const Outcome o = run_one(job, run, stop, classify, world.rank());
    if (o.kind == Outcome::Kind::kDone) {
      r.jobs_here.push_back(job);
      status[0] = kReady, status[1] = job, status[2] = 0;
      continue;
    }
    r.outcome = o;
    status[0] = o.kind == Outcome::Kind::kStopped ? kStopped : kFailed;
    status[1] = job;
    status[2] = o.exit_code;
    if (o.kind == Outcome::Kind::kFailed) {
      /* status first, then the text: rank 0 receives them in this order from this rank (MPI's ordering) */
      MPI_Send(status, 3, MPI_INT, 0, kTagStatus, MPI_COMM_WORLD);
      MPI_Send(o.message.data(), static_cast<int>(o.message.size()), MPI_CHAR, 0, kTagMessage, MPI_COMM_WORLD);
      MPI_Recv(&job, 1, MPI_INT, 0, kTagAssign, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
      break;
    }
    /* stopped: the loop's send reports it, and rank 0's answer is -1 */
  }
  return r;
}

/* rank 0: dispatch to workers from the main thread, run its own jobs on a second thread */
FarmResult leader(const World& world, const std::vector<int>& pending,
                  const std::function<void(int, const std::function<bool()>&)>& run,
                  const std::function<bool()>& stop, const Classify& classify, double grace_s,
                  const std::function<void(int, int)>& on_done) {
  FarmResult r;
  std::deque<int> queue(pending.begin(), pending.end());
  std::atomic<bool> halt{false};
  const std::function<bool()> job_stop = [&] { return halt.load() || (stop && stop()); };
  std::thread local;
  std::atomic<bool> local_done{false};
  bool local_running = false;
  Outcome local_outcome;
  int local_job = -1;
  int active = world.size() - 1;  // workers not yet told -1
  bool ended = false;             // a stop or failure was seen: hand out no more jobs
  Clock::time_point deadline{};
  const auto end_with = [&](const Outcome& o, double grace) {
    if (ended) return;
    ended = true;
    r.outcome = o;
    halt = true;
    deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(grace));
  };
  for (;;) {
    bool busy = false;
    if (!ended && stop && stop()) end_with({Outcome::Kind::kStopped, 0, "", -1, 0}, grace_s);
    if (local_running && local_done.load()) {
      local.join();
      local_running = false;
      if (local_outcome.kind == Outcome::Kind::kDone) {
        r.jobs_here.push_back(local_job);
        if (on_done) on_done(local_job, 0);
      } else {
        end_with(local_outcome, local_outcome.kind == Outcome::Kind::kStopped ? grace_s : 0);
      }
      busy = true;
    }
    if (!local_running && !ended && !queue.empty()) {
      local_job = queue.front();
      queue.pop_front();
      local_done = false;
      local_running = true;
      local = std::thread([&, job = local_job] {
        local_outcome = run_one(job, run, job_stop, classify, 0);
        local_done = true;
      });
      busy = true;
    }
    if (world.mpi() && active > 0) {
      int flag = 0;
      MPI_Status st;
      MPI_Iprobe(MPI_ANY_SOURCE, kTagStatus, MPI_COMM_WORLD, &flag, &st);
      if (flag) {
        int status[3];
        MPI_Recv(status, 3, MPI_INT, st.MPI_SOURCE, kTagStatus, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
        int answer = -1;
        if (status[0] == kReady) {
          if (status[1] >= 0 && on_done) on_done(status[1], st.MPI_SOURCE);
          if (!ended && !queue.empty()) answer = queue.front(), queue.pop_front();
        } else if (status[0] == kStopped) {
          end_with({Outcome::Kind::kStopped, 0, "", status[1], st.MPI_SOURCE}, grace_s);
        } else {
          MPI_Status ms;
          MPI_Probe(st.MPI_SOURCE, kTagMessage, MPI_COMM_WORLD, &ms);
          int n = 0;
          MPI_Get_count(&ms, MPI_CHAR, &n);
          std::string text(static_cast<std::size_t>(n), '\0');
          MPI_Recv(text.data(), n, MPI_CHAR, st.MPI_SOURCE, kTagMessage, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
          end_with({Outcome::Kind::kFailed, status[2], text, status[1], st.MPI_SOURCE}, 0);
        }
        MPI_Send(&answer, 1, MPI_INT, st.MPI_SOURCE, kTagAssign, MPI_COMM_WORLD);
        if (answer < 0) --active;
        busy = true;
      }
    }
    if (!local_running && active == 0 && (ended || queue.empty())) break;
    if (ended && !local_running && Clock::now() > deadline) break;  // the caller aborts the ranks still at work
    if (!busy) std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  if (local_running) local.join();
  return r;
}

}  // namespace

bool launched_by_mpi() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE", "MPI_LOCALNRANKS"})
    if (std::getenv(v) != nullptr) return true;
  return false;
}

World::World(int& argc, char**& argv) {
  if (!launched_by_mpi()) return;
  int provided = 0;
  MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);
  mpi_ = true;
  /* a rank dies with its launcher: Open MPI puts every rank in a process group of its own, so a SIGKILL of mpirun
     (or of its process group, as the runner escalates) would leave the ranks running their jobs, unseen, into the
     run folder a rerun then uses. The launcher stops ranks cooperatively (SIGTERM) while it lives. */
  const pid_t parent = ::getppid();
  if (::prctl(PR_SET_PDEATHSIG, SIGKILL) != 0 || ::getppid() != parent || parent == 1) std::_Exit(137);
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
  MPI_Comm local;
  MPI_Comm_split_type(MPI_COMM_WORLD, MPI_COMM_TYPE_SHARED, 0, MPI_INFO_NULL, &local);
  MPI_Comm_size(local, &local_size_);
  MPI_Comm_free(&local);
  if (provided < MPI_THREAD_FUNNELED) {
    std::fprintf(stderr, "farm: this MPI provides no MPI_THREAD_FUNNELED (only level %d)\n", provided);
    MPI_Abort(MPI_COMM_WORLD, 1);
  }
}

World::~World() {
  if (mpi_) MPI_Finalize();
}

void World::abort(int code) const {
  std::fflush(nullptr);
  if (mpi_) MPI_Abort(MPI_COMM_WORLD, code);
  std::exit(code);
}

FarmResult run_jobs(const World& world, const std::vector<int>& pending,
                    const std::function<void(int, const std::function<bool()>&)>& run,
                    const std::function<bool()>& stop, const Classify& classify, double grace_s,
                    const std::function<void(int, int)>& on_done) {
  if (world.rank() == 0) return leader(world, pending, run, stop, classify, grace_s, on_done);
  return worker(world, run, stop, classify);
}

}  // namespace exo::farm
