#pragma once
// A fixed set of worker threads that run `f(i)` for i in [0, n) and return when all
// are done: the particle updates of one filter step. The work of each index must
// not depend on which thread runs it (each particle has its own random stream), so
// results are the same with 1 thread or many.

#include <algorithm>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace sensornet::slam {

class ParallelFor {
 public:
  // threads == 0: one per hardware thread.
  explicit ParallelFor(unsigned threads = 0);
  ~ParallelFor();
  ParallelFor(const ParallelFor&) = delete;
  ParallelFor& operator=(const ParallelFor&) = delete;

  void run(std::size_t n, const std::function<void(std::size_t)>& f);
  unsigned threads() const { return static_cast<unsigned>(workers_.size()) + 1; }

 private:
  void work();

  std::mutex mutex_;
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

}  // namespace sensornet::slam
