#pragma once

#include <chrono>
#include <cstdint>
#include <memory>
#include <utility>

#include "sensornet/dds/backend.hpp"

namespace sensornet::dds {

template <class T>
class Writer {
 public:
  explicit Writer(std::unique_ptr<detail::BackendWriter> backend) : backend_(std::move(backend)) {}

  void write(const T& sample) { backend_->write(&sample); }
  int32_t matched_readers() const { return backend_->matched_readers(); }
  // Waits until at least `count` readers match; false on timeout.
  bool wait_for_matched(int32_t count, std::chrono::steady_clock::duration timeout) {
    return backend_->wait_for_matched(count, timeout);
  }
  // Reliable writers: waits until every matched reader acknowledged every sample.
  bool wait_for_acks(std::chrono::steady_clock::duration timeout) {
    return backend_->wait_for_acks(timeout);
  }

 private:
  std::unique_ptr<detail::BackendWriter> backend_;
};

}  // namespace sensornet::dds
