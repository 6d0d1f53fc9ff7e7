#pragma once
// The vendor-neutral DDS API: a Participant creates typed Writers and Readers of
// application structs; the vendor is chosen at run time (ParticipantOptions::vendor).
//
//   dds::Participant p({.vendor = dds::vendor_from_environment(), .domain_id = 7});
//   auto scans = p.create_reader(topics::kSensorScan);
//   scans.on_sample([](const dds::Sample<LaserScan>& s) { ... });
//   while (running) p.spin_once(100ms);   // callbacks run here, on this thread

#include <chrono>
#include <cstddef>
#include <memory>
#include <string_view>
#include <utility>

#include "sensornet/dds/backend.hpp"
#include "sensornet/dds/dispatcher.hpp"
#include "sensornet/dds/error.hpp"
#include "sensornet/dds/reader.hpp"
#include "sensornet/dds/topics.hpp"
#include "sensornet/dds/writer.hpp"

namespace sensornet::dds {

class Participant {
 public:
  explicit Participant(const ParticipantOptions& options);
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  template <class T>
  Writer<T> create_writer(const Topic<T>& topic) {
    return Writer<T>(
        backend_->create_writer(TypeTraits<T>::kId, topic.name, qos_settings(topic.qos)));
  }

  // A topic by name with explicit QoS: tools that republish what they recorded (a topic
  // renamed, the QoS the recording says).
  template <class T>
  Writer<T> create_writer(std::string_view topic, const QosSettings& qos) {
    return Writer<T>(backend_->create_writer(TypeTraits<T>::kId, topic, qos));
  }

  template <class T>
  Reader<T> create_reader(const Topic<T>& topic, const ReaderOptions& options = {}) {
    return create_reader<T>(topic.name, qos_settings(topic.qos), options);
  }

  template <class T>
  Reader<T> create_reader(std::string_view topic, const QosSettings& qos,
                          const ReaderOptions& options = {}) {
    return reader_over<T>(options, [&](detail::SampleSink sink) {
      return backend_->create_reader(TypeTraits<T>::kId, topic, qos, std::move(sink));
    });
  }

  // A writer of already serialized samples of a type known by its DDS name alone (the ROS 2
  // types of docs/ros2.md): the bytes go on the wire as they are.
  Writer<SerializedSample> create_serialized_writer(std::string_view type_name,
                                                    std::string_view topic,
                                                    const QosSettings& qos) {
    return Writer<SerializedSample>(backend_->create_serialized_writer(type_name, topic, qos));
  }

  Reader<SerializedSample> create_serialized_reader(std::string_view type_name,
                                                    std::string_view topic, const QosSettings& qos,
                                                    const ReaderOptions& options = {}) {
    return reader_over<SerializedSample>(options, [&](detail::SampleSink sink) {
      return backend_->create_serialized_reader(type_name, topic, qos, std::move(sink));
    });
  }

  // Runs the callbacks of readers holding samples, on the calling thread; waits up
  // to `timeout` when there is nothing to do. Returns the number of callbacks run.
  std::size_t spin_once(std::chrono::steady_clock::duration timeout);
  // Makes a waiting spin_once() return now (from another thread).
  void wake();

  const ParticipantOptions& options() const { return options_; }
  Vendor vendor() const { return options_.vendor; }

 private:
  // A reader of T: its queue, fed by the backend reader `make_backend(sink)` makes.
  template <class T, class MakeBackend>
  Reader<T> reader_over(const ReaderOptions& options, MakeBackend&& make_backend) {
    auto queue = std::make_shared<detail::SampleQueue<T>>(options.queue_capacity, dispatcher_,
                                                          options.on_vendor_thread);
    dispatcher_->add(queue);
    auto sink = [weak = std::weak_ptr(queue)](void* sample, const SampleInfo& info) {
      if (auto q = weak.lock()) q->push(std::move(*static_cast<T*>(sample)), info);
    };
    auto backend = make_backend(detail::SampleSink(sink));
    return Reader<T>(std::move(queue), std::move(backend));
  }

  ParticipantOptions options_;
  std::shared_ptr<detail::Dispatcher> dispatcher_;
  std::shared_ptr<detail::BackendParticipant> backend_;
};

// A reader of `topic` whose type is known at run time only (tools that read every topic: the
// recorder, the bridge, sensornet-ros2): `on_sample` is called as on_sample(const Sample<T>&)
// with that type's T, inside Participant::spin_once().
template <class OnSample>
std::unique_ptr<AnyReader> subscribe(Participant& participant, TypeId type, std::string_view topic,
                                     const QosSettings& qos, const ReaderOptions& options,
                                     OnSample on_sample) {
  return visit_type(type, [&]<class T>() {
    auto reader = participant.create_reader<T>(topic, qos, options);
    reader.on_sample([on_sample](const Sample<T>& s) { on_sample(s); });
    return hold(std::move(reader));
  });
}

}  // namespace sensornet::dds
