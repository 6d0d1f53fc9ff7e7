#pragma once
// Hands received samples to the application on a thread it controls: readers queue
// what the vendor threads deliver, and Participant::spin_once() runs the callbacks.

#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <memory>
#include <mutex>
#include <vector>

namespace sensornet::dds::detail {

class QueueBase {
 public:
  virtual ~QueueBase() = default;
  // Runs the callback on every queued sample; returns how many ran.
  virtual std::size_t dispatch() = 0;
};

class Dispatcher {
 public:
  void add(const std::weak_ptr<QueueBase>& queue);
  // Called by a queue when it holds samples for a callback.
  void notify();
  // Waits up to `timeout` for work, then dispatches all queues once.
  std::size_t spin_once(std::chrono::steady_clock::duration timeout);
  // Makes a waiting spin_once() return early.
  void wake();

 private:
  std::mutex mutex_;
  std::condition_variable cv_;
  std::vector<std::weak_ptr<QueueBase>> queues_;
  bool pending_ = false;
};

}  // namespace sensornet::dds::detail
