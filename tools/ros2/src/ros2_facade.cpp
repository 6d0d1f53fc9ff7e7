#include "sensornet/ros2/ros2_facade.hpp"

#include <spdlog/spdlog.h>

#include <utility>

#include "sensornet/recording/recording_format.hpp"
#include "sensornet/ros2/ros2_topics.hpp"
#include "sensornet/viz/ros_messages.hpp"
#include "sensornet/viz/ros_schemas.hpp"

namespace sensornet::ros2 {

Ros2Facade::Ros2Facade(dds::Participant& sensornet, dds::Participant& ros, FacadeOptions options)
    : sensornet_(sensornet), ros_(ros), options_(std::move(options)) {
  for (const recording::TopicEntry& t : recording::system_topics()) {
    const std::string topic(t.name);
    subscriptions_.push_back(dds::subscribe(
        sensornet_, t.type, t.name, dds::qos_settings(t.profile), {.queue_capacity = 4096},
        [this, topic](const auto& s) { on_sample(topic, s.data); }));
  }
}

Ros2Facade::~Ros2Facade() = default;

template <class T>
void Ros2Facade::on_sample(const std::string& topic, const T& message) {
  ++samples_;
  if constexpr (std::is_same_v<T, Odometry>) {
    Odometry odom = message;
    if (odom.header.frame_id.empty()) odom.header.frame_id = "odom";
    publish("/odom", viz::odometry_schema().name, viz::odometry(odom, options_.base_frame));
  }
  for (viz::VizMessage& v : viz_.on(topic, message)) {
    // The scene is Foxglove's own type; ROS 2 tools draw the poses' ellipses instead.
    if (v.schema == &viz::scene_update_schema()) continue;
    publish(v.topic, v.schema->name, std::move(v.bytes));
  }
}

void Ros2Facade::publish(const std::string& topic, std::string_view ros_type,
                         std::vector<uint8_t> bytes) {
  auto it = writers_.find(topic);
  if (it == writers_.end()) {
    if (failed_.count(topic)) return;
    const std::string ros_topic = ros_topic_name(topic);
    const std::string name = dds_topic_name(ros_topic);
    try {
      const std::string type = dds_type_name(ros_type);
      it = writers_.emplace(topic, ros_.create_serialized_writer(type, name, ros_qos(ros_topic)))
               .first;
      spdlog::info("publishing {} ({})", name, type);
    } catch (const std::exception& e) {
      // A topic the vendor refuses costs that topic alone, said once; the others go on.
      failed_.insert(topic);
      spdlog::error("{}: not published: {}", name, e.what());
      return;
    }
  }
  it->second.write(dds::SerializedSample{std::move(bytes)});
  ++published_;
}

void Ros2Facade::spin_once(std::chrono::steady_clock::duration timeout) {
  sensornet_.spin_once(timeout);
}

std::vector<std::string> Ros2Facade::topics() const {
  std::vector<std::string> out;
  for (const auto& [topic, writer] : writers_) out.push_back(dds_topic_name(ros_topic_name(topic)));
  return out;
}

uint64_t Ros2Facade::dropped() const {
  uint64_t n = 0;
  for (const auto& s : subscriptions_) n += s->dropped();
  return n;
}

}  // namespace sensornet::ros2
