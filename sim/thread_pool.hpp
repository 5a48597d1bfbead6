#pragma once
// A small fixed pool of worker threads for data-parallel loops. run(n, task) calls task(i) for
// every i in [0, n) across the workers and the calling thread and returns when all are done.
// Which thread runs which index varies; callers make each task's result depend on i alone, so
// results never depend on the thread count. Concurrent run() calls are serialised.
#include <condition_variable>
#include <cstddef>
#include <mutex>
#include <thread>
#include <vector>

namespace afrlio::sim {

class ThreadPool {
 public:
  // threads: total threads including the caller; 0 means std::thread::hardware_concurrency().
  explicit ThreadPool(int threads = 0);
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  int size() const { return static_cast<int>(workers_.size()) + 1; }

  template <typename Task>
  void run(std::size_t n, Task&& task) {
    run_erased(n, &task, [](void* ctx, std::size_t i) { (*static_cast<Task*>(ctx))(i); });
  }

 private:
  using Fn = void (*)(void*, std::size_t);
  void run_erased(std::size_t n, void* ctx, Fn fn);
  void work_on_current_job();
  void worker_loop();

  std::vector<std::thread> workers_;
  std::mutex submit_;  // one job at a time
  std::mutex m_;
  std::condition_variable wake_, done_;
  // The current job, guarded by m_ (next_ is only advanced under m_ too, keeping it simple).
  void* ctx_ = nullptr;
  Fn fn_ = nullptr;
  std::size_t n_ = 0, next_ = 0, finished_ = 0;
  unsigned long generation_ = 0;
  int busy_ = 0;
  bool stop_ = false;
};

}  // namespace afrlio::sim
