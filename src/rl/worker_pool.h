// A fixed set of worker threads with static task assignment: task k always runs on worker k mod size(), so which
// thread computes what never depends on timing, and results written to per-task slots are scheduling-independent.
#pragma once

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

  /// Calls fn(k) for k in [0, n) and returns when all calls are done; task k runs on worker k mod size().
  /// An exception thrown by a task is rethrown here (the first one, by task order of the worker).
  void run(int n, const std::function<void(int)>& fn);

 private:
  void work(int worker);
  void run_share(int worker);

  std::vector<std::thread> threads_;
  std::mutex mutex_;
  std::condition_variable start_cv_, done_cv_;
  const std::function<void(int)>* fn_ = nullptr;
  int n_ = 0;
  long generation_ = 0;
  int pending_ = 0;
  bool stop_ = false;
  std::vector<std::exception_ptr> errors_;
};

}  // namespace exo::rl
