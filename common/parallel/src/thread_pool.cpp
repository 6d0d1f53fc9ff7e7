#include "sensornet/parallel/thread_pool.hpp"

#include <algorithm>

namespace sensornet::parallel {

ThreadPool::ThreadPool(unsigned threads) {
  if (threads == 0) threads = std::max(1U, std::thread::hardware_concurrency());
  for (unsigned i = 1; i < threads; ++i) workers_.emplace_back([this] { work(); });
}

ThreadPool::~ThreadPool() {
  {
    std::lock_guard lock(mutex_);
    stop_ = true;
  }
  start_.notify_all();
  for (auto& w : workers_) w.join();
}

void ThreadPool::work() {
  uint64_t seen = 0;
  for (;;) {
    std::unique_lock lock(mutex_);
    start_.wait(lock, [&] { return stop_ || generation_ != seen; });
    if (stop_) return;
    seen = generation_;
    while (next_ < n_) {
      const std::size_t i = next_++;
      lock.unlock();
      (*job_)(i);
      lock.lock();
      if (++finished_ == n_) done_.notify_all();
    }
  }
}

void ThreadPool::run(std::size_t n, const std::function<void(std::size_t)>& f) {
  if (n == 0) return;
  std::unique_lock running(running_, std::try_to_lock);
  if (!running.owns_lock() || workers_.empty() || n == 1) {
    for (std::size_t i = 0; i < n; ++i) f(i);
    return;
  }
  std::unique_lock lock(mutex_);
  job_ = &f;
  n_ = n;
  next_ = 0;
  finished_ = 0;
  ++generation_;
  start_.notify_all();
  // The calling thread works too.
  while (next_ < n_) {
    const std::size_t i = next_++;
    lock.unlock();
    f(i);
    lock.lock();
    ++finished_;
  }
  done_.wait(lock, [&] { return finished_ == n_; });
  job_ = nullptr;
  n_ = 0;
}

}  // namespace sensornet::parallel
