// A fixed set of worker threads that share each batch of tasks dynamically: every worker takes the next task index
// until none is left, so a worker the OS preempts (a loaded machine) holds up only the task it is running, not a
// fixed share of the batch. Tasks write their results to per-task slots (every caller does), so the results never
// depend on which thread ran which task, nor on timing.
#pragma once

#include <atomic>
#include <condition_variable>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace exo::rl {

/// Runs batches of independent tasks on `threads` threads (the caller's thread is worker 0).
class WorkerPool {
 public:
  /// A pool of `threads` ≥ 1 workers (threads − 1 background threads are started).
  explicit WorkerPool(int threads);
  ~WorkerPool();
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  int size() const { return static_cast<int>(threads_.size()) + 1; }

  /// Calls fn(k) for k in [0, n) and returns when all calls are done; each k runs once, on whichever worker takes
  /// it. An exception thrown by a task is rethrown here (that of the lowest task index; the batch still finishes).
  void run(int n, const std::function<void(int)>& fn);

 private:
  void work();
  void run_share();

  std::vector<std::thread> threads_;
  std::mutex mutex_;
  std::condition_variable start_cv_, done_cv_;
  const std::function<void(int)>* fn_ = nullptr;
  int n_ = 0;
  std::atomic<int> next_{0};     ///< the next task index of the current batch.
  long generation_ = 0;
  int pending_ = 0;
  bool stop_ = false;
  std::mutex error_mutex_;
  int error_task_ = -1;          ///< the lowest task index that threw in the current batch (-1: none).
  std::exception_ptr error_;
};

}  // namespace exo::rl
