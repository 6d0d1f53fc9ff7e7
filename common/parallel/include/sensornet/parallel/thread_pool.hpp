#pragma once
// A fixed set of worker threads that run `f(i)` for i in [0, n) and return when all are
// done (the calling thread works too). Indices go to whichever thread is free, so the
// work of each index must not depend on which thread runs it: then results are the same
// with 1 thread or many (SLAM's particles each have their own random stream; the global
// search's heading partitions each their own bound).

#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace sensornet::parallel {

class ThreadPool {
 public:
  // threads == 0: one per hardware thread. The pool starts threads - 1 workers.
  explicit ThreadPool(unsigned threads = 0);
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  // One loop at a time: a run() that finds another in progress (from another thread, or
  // from inside a job) runs its indices on its own thread, in order, instead of waiting.
  void run(std::size_t n, const std::function<void(std::size_t)>& f);
  // Threads a run() can use, the caller's included.
  unsigned threads() const { return static_cast<unsigned>(workers_.size()) + 1; }

 private:
  void work();

  std::mutex running_;  // held by the run() in progress
  std::mutex mutex_;    // the job's state below
  std::condition_variable start_;
  std::condition_variable done_;
  const std::function<void(std::size_t)>* job_ = nullptr;
  std::size_t n_ = 0;
  std::size_t next_ = 0;
  std::size_t finished_ = 0;
  uint64_t generation_ = 0;
  bool stop_ = false;
  std::vector<std::thread> workers_;
};

// f(i) for i in [0, n) on `pool`.
inline void parallel_for(ThreadPool& pool, std::size_t n,
                         const std::function<void(std::size_t)>& f) {
  pool.run(n, f);
}

}  // namespace sensornet::parallel
