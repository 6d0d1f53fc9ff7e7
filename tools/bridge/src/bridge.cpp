#include "sensornet/bridge/bridge.hpp"

#include <utility>

#include "sensornet/messages/cdr.hpp"
#include "sensornet/recording/recording_format.hpp"

namespace sensornet::bridge {
namespace {

// The instance a message is of (what a latched channel keeps one of).
template <class T>
std::string key_of(const T& m) {
  if constexpr (requires { m.map_id; }) {
    return m.map_id;
  } else if constexpr (requires { m.sensor_id; }) {
    return m.sensor_id;
  } else if constexpr (requires { m.node_id; }) {
    return m.node_id;
  } else if constexpr (requires { m.robot_id; }) {
    return m.robot_id;
  } else {
    return "";
  }
}

}  // namespace

Bridge::Bridge(dds::Participant& participant, FoxgloveServer& server)
    : participant_(participant), server_(server) {
  for (const recording::TopicEntry& t : recording::system_topics()) {
    const bool latched = dds::qos_settings(t.profile).transient_local;
    const std::string topic(t.name);
    subscriptions_.push_back(dds::subscribe(
        participant_, t.type, t.name, dds::qos_settings(t.profile), {.queue_capacity = 4096},
        [this, topic, latched](const auto& s) {
          on_sample(topic, latched, s.data,
                    static_cast<uint64_t>(std::max<int64_t>(0, s.info.reception_timestamp_ns)));
        }));
  }
}

Bridge::~Bridge() = default;

uint32_t Bridge::channel(const std::string& topic, const std::function<ChannelInfo()>& info) {
  const auto it = channels_.find(topic);
  if (it != channels_.end()) return it->second;
  return channels_[topic] = server_.add_channel(info());
}

template <class T>
void Bridge::on_sample(const std::string& topic, bool latched, const T& message, uint64_t time_ns) {
  ++samples_;
  // Scans, odometry, poses with no one subscribed: nothing to keep, nothing to send. The
  // converter still sees them (the transforms pair a pose with its odometry).
  if (!latched && server_.subscriptions() == 0) {
    viz_.on(topic, message);
    return;
  }
  const std::string key = key_of(message);
  const dds::TypeId type = dds::TypeTraits<T>::kId;
  const uint32_t raw = channel(topic, [&] {
    return ChannelInfo{topic,
                       "cdr",
                       recording::schema_name(type),
                       recording::schema_text(type),
                       std::string(recording::kSchemaEncoding),
                       latched};
  });
  server_.publish(raw, time_ns, std::make_shared<const std::vector<uint8_t>>(cdr::encode(message)),
                  key);
  for (viz::VizMessage& v : viz_.on(topic, message)) {
    const uint32_t id = channel(v.topic, [&] {
      const bool scan = v.schema == &viz::laser_scan_schema();
      return ChannelInfo{
          v.topic,        std::string(viz::kCdrEncoding),     std::string(v.schema->name),
          v.schema->text, std::string(viz::kRos2MsgEncoding), !scan};
    });
    server_.publish(id, time_ns, std::make_shared<const std::vector<uint8_t>>(std::move(v.bytes)),
                    key);
  }
}

void Bridge::spin_once(std::chrono::steady_clock::duration timeout) {
  participant_.spin_once(timeout);
}

uint64_t Bridge::dropped() const {
  uint64_t n = 0;
  for (const auto& s : subscriptions_) n += s->dropped();
  return n;
}

}  // namespace sensornet::bridge
