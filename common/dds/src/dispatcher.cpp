#include "sensornet/dds/dispatcher.hpp"

#include <algorithm>

namespace sensornet::dds::detail {

void Dispatcher::add(const std::weak_ptr<QueueBase>& queue) {
  std::lock_guard lock(mutex_);
  std::erase_if(queues_, [](const auto& q) { return q.expired(); });
  queues_.push_back(queue);
}

void Dispatcher::notify() {
  {
    std::lock_guard lock(mutex_);
    pending_ = true;
  }
  cv_.notify_all();
}

void Dispatcher::wake() { notify(); }

std::size_t Dispatcher::spin_once(std::chrono::steady_clock::duration timeout) {
  std::vector<std::shared_ptr<QueueBase>> live;
  {
    std::unique_lock lock(mutex_);
    cv_.wait_for(lock, timeout, [&] { return pending_; });
    pending_ = false;
    for (const auto& weak : queues_) {
      if (auto q = weak.lock()) live.push_back(std::move(q));
    }
  }
  // Callbacks run without the lock so that they may create readers or wake us.
  std::size_t ran = 0;
  for (const auto& q : live) ran += q->dispatch();
  return ran;
}

}  // namespace sensornet::dds::detail
