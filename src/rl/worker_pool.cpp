#include "rl/worker_pool.h"

#include "core/error.h"

namespace exo::rl {

WorkerPool::WorkerPool(int threads) {
  EXO_DEMAND(threads >= 1, "worker pool: expected at least one thread");
  for (int w = 1; w < threads; ++w) threads_.emplace_back([this] { work(); });
}

WorkerPool::~WorkerPool() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  start_cv_.notify_all();
  for (auto& t : threads_) t.join();
}

void WorkerPool::run_share() {
  for (int k = next_.fetch_add(1, std::memory_order_relaxed); k < n_; k = next_.fetch_add(1, std::memory_order_relaxed)) {
    try {
      (*fn_)(k);
    } catch (...) {
      std::lock_guard<std::mutex> lock(error_mutex_);
      if (error_task_ < 0 || k < error_task_) error_task_ = k, error_ = std::current_exception();
    }
  }
}

void WorkerPool::work() {
  long seen = 0;
  for (;;) {
    {
      std::unique_lock<std::mutex> lock(mutex_);
      start_cv_.wait(lock, [&] { return stop_ || generation_ != seen; });
      if (stop_) return;
      seen = generation_;
    }
    run_share();
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (--pending_ == 0) done_cv_.notify_one();
    }
  }
}

void WorkerPool::run(int n, const std::function<void(int)>& fn) {
  if (threads_.empty() || n <= 1) {
    for (int k = 0; k < n; ++k) fn(k);
    return;
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    fn_ = &fn;
    n_ = n;
    pending_ = static_cast<int>(threads_.size());
    next_.store(0, std::memory_order_relaxed);
    error_task_ = -1;
    error_ = nullptr;
    ++generation_;
  }
  start_cv_.notify_all();
  run_share();
  {
    std::unique_lock<std::mutex> lock(mutex_);
    done_cv_.wait(lock, [&] { return pending_ == 0; });
    fn_ = nullptr;
  }
  if (error_) std::rethrow_exception(error_);
}

}  // namespace exo::rl
