#pragma once
// The newest value per key, filled on one thread (a DDS vendor's) and taken whole on
// another (the step loop). For a topic whose samples are each a source's latest state
// (a sensor's local map): a long step on the taker's side costs no source its state,
// where one bounded queue shared by all sources would push a whole source's out.
// Bounded by distinct keys between two takes: a peer inventing keys cannot grow it.

#include <cstddef>
#include <map>
#include <mutex>
#include <string>
#include <utility>

namespace sensornet::fusion_server {

template <typename T>
class NewestByKey {
 public:
  explicit NewestByKey(std::size_t max_keys) : max_keys_(max_keys) {}

  // Keeps `value` as `key`'s newest. False when `key` is new and max_keys others wait
  // (the value is dropped; the key's next value, after a take, is kept).
  bool offer(const std::string& key, T&& value) {
    std::lock_guard lock(mutex_);
    if (auto it = pending_.find(key); it != pending_.end()) {
      it->second = std::move(value);
      return true;
    }
    if (pending_.size() >= max_keys_) return false;
    pending_.emplace(key, std::move(value));
    return true;
  }

  // Everything kept since the last take, in key order; empties the store.
  std::map<std::string, T> take() {
    std::map<std::string, T> out;
    std::lock_guard lock(mutex_);
    out.swap(pending_);
    return out;
  }

 private:
  std::size_t max_keys_;
  std::mutex mutex_;
  std::map<std::string, T> pending_;
};

}  // namespace sensornet::fusion_server
