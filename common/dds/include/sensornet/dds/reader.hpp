#pragma once

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <utility>
#include <vector>

#include "sensornet/dds/backend.hpp"
#include "sensornet/dds/dispatcher.hpp"

namespace sensornet::dds {

template <class T>
struct Sample {
  T data;
  SampleInfo info;
};

namespace detail {

// Samples delivered by the vendor, waiting for the application. Bounded: when the
// application falls behind, the oldest samples go first and are counted. With
// `on_vendor_thread`, a callback runs in push() itself and nothing waits.
template <class T>
class SampleQueue final : public QueueBase {
 public:
  using Callback = std::function<void(const Sample<T>&)>;

  SampleQueue(std::size_t capacity, std::weak_ptr<Dispatcher> dispatcher, bool on_vendor_thread)
      : capacity_(capacity),
        on_vendor_thread_(on_vendor_thread),
        dispatcher_(std::move(dispatcher)) {}

  void push(T&& value, const SampleInfo& info) {
    bool has_callback = false;
    {
      std::unique_lock lock(mutex_);
      if (on_vendor_thread_ && callback_) {
        // The shared callback outlives a set_callback() racing with this delivery.
        const std::shared_ptr<const Callback> callback = callback_;
        ++received_;
        lock.unlock();
        (*callback)(Sample<T>{std::move(value), info});
        return;
      }
      if (samples_.size() >= capacity_) {
        samples_.pop_front();
        ++dropped_;
      }
      samples_.push_back(Sample<T>{std::move(value), info});
      ++received_;
      has_callback = static_cast<bool>(callback_);
    }
    cv_.notify_all();
    if (has_callback) {
      if (auto d = dispatcher_.lock()) d->notify();
    }
  }

  std::vector<Sample<T>> take() {
    std::lock_guard lock(mutex_);
    std::vector<Sample<T>> out(std::make_move_iterator(samples_.begin()),
                               std::make_move_iterator(samples_.end()));
    samples_.clear();
    return out;
  }

  bool wait(Clock::duration timeout) {
    std::unique_lock lock(mutex_);
    return cv_.wait_for(lock, timeout, [&] { return !samples_.empty(); });
  }

  void set_callback(Callback callback) {
    std::lock_guard lock(mutex_);
    callback_ = callback ? std::make_shared<const Callback>(std::move(callback)) : nullptr;
  }

  // Samples queued before a vendor-thread callback was set still run on the spinning thread.
  std::size_t dispatch() override {
    std::vector<Sample<T>> batch;
    std::shared_ptr<const Callback> callback;
    {
      std::lock_guard lock(mutex_);
      if (!callback_) return 0;
      callback = callback_;
      batch.assign(std::make_move_iterator(samples_.begin()),
                   std::make_move_iterator(samples_.end()));
      samples_.clear();
    }
    for (const auto& s : batch) (*callback)(s);
    return batch.size();
  }

  uint64_t received() const {
    std::lock_guard lock(mutex_);
    return received_;
  }
  uint64_t dropped() const {
    std::lock_guard lock(mutex_);
    return dropped_;
  }

 private:
  const std::size_t capacity_;
  const bool on_vendor_thread_;
  std::weak_ptr<Dispatcher> dispatcher_;
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<Sample<T>> samples_;
  std::shared_ptr<const Callback> callback_;
  uint64_t received_ = 0;
  uint64_t dropped_ = 0;
};

}  // namespace detail

struct ReaderOptions {
  std::size_t queue_capacity = 256;  // samples held for the application
  // Run the on_sample() callback on the vendor's delivery thread, as the sample arrives,
  // instead of queueing it for Participant::spin_once(): no hand-off between threads (a
  // wake-up costs 10-30 us, most of a scan's round trip, docs/benchmarks.md), but the
  // callback must be quick, thread-safe against the application's own threads, and must
  // not block on this participant (it holds up the vendor's receive path while it runs). A
  // writer in the same process may deliver inside its write(), on the writer's thread.
  bool on_vendor_thread = false;
};

// Receives samples of one topic. Samples wait in a queue until the application
// takes them (take(), wait()) or a callback set with on_sample() runs them inside
// Participant::spin_once() on the application's thread (or at once on the vendor's,
// ReaderOptions::on_vendor_thread).
template <class T>
class Reader {
 public:
  Reader(std::shared_ptr<detail::SampleQueue<T>> queue,
         std::unique_ptr<detail::BackendReader> backend)
      : queue_(std::move(queue)), backend_(std::move(backend)) {}
  Reader(Reader&&) noexcept = default;
  Reader& operator=(Reader&&) noexcept = default;
  ~Reader() { backend_.reset(); }  // stop deliveries before the queue goes

  std::vector<Sample<T>> take() { return queue_->take(); }
  // Waits until a sample is queued; false on timeout.
  bool wait(std::chrono::steady_clock::duration timeout) { return queue_->wait(timeout); }
  void on_sample(std::function<void(const Sample<T>&)> callback) {
    queue_->set_callback(std::move(callback));
  }

  int32_t matched_writers() const { return backend_->matched_writers(); }
  bool wait_for_matched(int32_t count, std::chrono::steady_clock::duration timeout) {
    return backend_->wait_for_matched(count, timeout);
  }
  int32_t alive_writers() const { return backend_->alive_writers(); }
  uint64_t received() const { return queue_->received(); }
  uint64_t dropped() const { return queue_->dropped(); }

 private:
  std::shared_ptr<detail::SampleQueue<T>> queue_;
  std::unique_ptr<detail::BackendReader> backend_;
};

// A reader of whichever type, held as one object: for tools that read every topic (the
// recorder, the bridge, sensornet-ros2), whose readers differ in type only.
class AnyReader {
 public:
  virtual ~AnyReader() = default;
  virtual uint64_t dropped() const = 0;
  virtual int32_t matched_writers() const = 0;
};

namespace detail {
template <class T>
class HeldReader final : public AnyReader {
 public:
  explicit HeldReader(Reader<T> r) : reader_(std::move(r)) {}
  uint64_t dropped() const override { return reader_.dropped(); }
  int32_t matched_writers() const override { return reader_.matched_writers(); }

 private:
  Reader<T> reader_;
};
}  // namespace detail

template <class T>
std::unique_ptr<AnyReader> hold(Reader<T> reader) {
  return std::make_unique<detail::HeldReader<T>>(std::move(reader));
}

}  // namespace sensornet::dds
