#include "sim/thread_pool.hpp"

#include <algorithm>

namespace afrlio::sim {

ThreadPool::ThreadPool(int threads) {
  int n = threads > 0 ? threads : static_cast<int>(std::thread::hardware_concurrency());
  n = std::max(1, n);
  for (int i = 1; i < n; ++i) workers_.emplace_back([this] { worker_loop(); });
}

ThreadPool::~ThreadPool() {
  {
    std::lock_guard lock(m_);
    stop_ = true;
  }
  wake_.notify_all();
  for (auto& w : workers_) w.join();
}

void ThreadPool::work_on_current_job() {
  // Called with m_ unlocked; takes indices one at a time under the lock.
  for (;;) {
    std::size_t i = 0;
    void* ctx = nullptr;
    Fn fn = nullptr;
    {
      std::lock_guard lock(m_);
      if (next_ >= n_) return;
      i = next_++;
      ctx = ctx_;
      fn = fn_;
    }
    fn(ctx, i);
    {
      std::lock_guard lock(m_);
      if (++finished_ == n_) done_.notify_all();
    }
  }
}

void ThreadPool::worker_loop() {
  unsigned long seen = 0;
  for (;;) {
    {
      std::unique_lock lock(m_);
      wake_.wait(lock, [&] { return stop_ || generation_ != seen; });
      if (stop_) return;
      seen = generation_;
      ++busy_;
    }
    work_on_current_job();
    {
      std::lock_guard lock(m_);
      if (--busy_ == 0) done_.notify_all();
    }
  }
}

void ThreadPool::run_erased(std::size_t n, void* ctx, Fn fn) {
  if (n == 0) return;
  if (workers_.empty() || n == 1) {
    for (std::size_t i = 0; i < n; ++i) fn(ctx, i);
    return;
  }
  std::lock_guard submit(submit_);
  {
    std::lock_guard lock(m_);
    ctx_ = ctx;
    fn_ = fn;
    n_ = n;
    next_ = 0;
    finished_ = 0;
    ++generation_;
  }
  wake_.notify_all();
  work_on_current_job();
  std::unique_lock lock(m_);
  // Wait until every index is done and no worker still holds the job (so ctx may go away).
  done_.wait(lock, [&] { return finished_ == n_ && busy_ == 0; });
  n_ = 0;
  next_ = 0;
  fn_ = nullptr;
  ctx_ = nullptr;
}

}  // namespace afrlio::sim
