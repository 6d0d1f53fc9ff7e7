// Fast DDS 2.9 backend: one DomainParticipant with one Publisher and one
// Subscriber; writers and readers per topic; listeners feed the shared counters.

#include <fastdds/rtps/attributes/ServerAttributes.h>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include <charconv>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>

#include "../publisher_id.hpp"
#include "../serialized_padding.hpp"
#include "convert.hpp"
#include "sensornet/dds/backend.hpp"
#include "sensornet/dds/error.hpp"

namespace sensornet::dds::detail {
namespace {

namespace fdds = eprosima::fastdds::dds;
namespace frtps = eprosima::fastrtps;

using ReturnCode = eprosima::fastrtps::types::ReturnCode_t;
using Duration = eprosima::fastrtps::Duration_t;
const ReturnCode kRetOk = ReturnCode::RETCODE_OK;

Duration to_duration(Clock::duration d) {
  const auto ns = std::chrono::duration_cast<std::chrono::nanoseconds>(d).count();
  return Duration(static_cast<int32_t>(ns / 1'000'000'000),
                  static_cast<uint32_t>(ns % 1'000'000'000));
}

int64_t to_ns(const eprosima::fastrtps::rtps::Time_t& t) {
  return int64_t{t.seconds()} * 1'000'000'000 + t.nanosec();
}

int64_t now_ns() { return Time::now().nanoseconds(); }

[[noreturn]] void fail(const std::string& what) { throw DdsError("fastdds: " + what); }

class FastParticipant;

// Topics are shared by the writers and readers of one participant.
struct TopicUse {
  fdds::Topic* topic = nullptr;
  int users = 0;
};

class FastParticipant final : public BackendParticipant,
                              public std::enable_shared_from_this<FastParticipant> {
 public:
  explicit FastParticipant(const ParticipantOptions& options);
  ~FastParticipant() override;

  std::unique_ptr<BackendWriter> create_writer(TypeId type, std::string_view topic,
                                               const QosSettings& qos) override;
  std::unique_ptr<BackendReader> create_reader(TypeId type, std::string_view topic,
                                               const QosSettings& qos, SampleSink sink) override;
  std::unique_ptr<BackendWriter> create_serialized_writer(std::string_view type_name,
                                                          std::string_view topic,
                                                          const QosSettings& qos) override;
  std::unique_ptr<BackendReader> create_serialized_reader(std::string_view type_name,
                                                          std::string_view topic,
                                                          const QosSettings& qos,
                                                          SampleSink sink) override;

  fdds::Topic* acquire_topic(const fdds::TypeSupport& type, std::string_view name);
  void release_topic(fdds::Topic* topic);
  fdds::Publisher* publisher() const { return publisher_; }
  fdds::Subscriber* subscriber() const { return subscriber_; }

 private:
  fdds::DomainParticipant* participant_ = nullptr;
  fdds::Publisher* publisher_ = nullptr;
  fdds::Subscriber* subscriber_ = nullptr;
  std::mutex topics_mutex_;
  std::map<std::string, TopicUse, std::less<>> topics_;
};

// The builtin security plugins by their Fast DDS property names (Fast DDS 2.9 docs,
// "Security": dds.sec.auth.builtin.PKI-DH.*, dds.sec.access.builtin.Access-Permissions.*).
void add_security(const SecurityOptions& s, fdds::DomainParticipantQos& qos) {
  if (!s.enabled()) return;
  auto& props = qos.properties().properties();
  auto file = [](const std::string& path) {
    // "file://" then the absolute path: PKIDH.cpp takes nothing else ("Unsupported URI").
    return "file://" + std::filesystem::absolute(path).lexically_normal().string();
  };
  const std::string auth = "dds.sec.auth.builtin.PKI-DH.";
  const std::string access = "dds.sec.access.builtin.Access-Permissions.";
  props.emplace_back("dds.sec.auth.plugin", "builtin.PKI-DH");
  props.emplace_back(auth + "identity_ca", file(s.identity_ca));
  props.emplace_back(auth + "identity_certificate", file(s.certificate));
  props.emplace_back(auth + "private_key", file(s.private_key));
  if (!s.crl.empty()) props.emplace_back(auth + "identity_crl", file(s.crl));
  props.emplace_back("dds.sec.access.plugin", "builtin.Access-Permissions");
  props.emplace_back(access + "permissions_ca", file(s.permissions_ca));
  props.emplace_back(access + "governance", file(s.governance));
  props.emplace_back(access + "permissions", file(s.permissions));
  props.emplace_back("dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");
}

fdds::DomainParticipantQos participant_qos(const ParticipantOptions& options) {
  fdds::DomainParticipantQos qos = fdds::PARTICIPANT_QOS_DEFAULT;
  qos.name(options.name);
  add_security(options.security, qos);
  const auto& t = options.transport;
  // Fast DDS sends a sample of up to 64 kB as one datagram (a 58 kB map: ~40 IP fragments,
  // nearly never whole over a lossy link); below that limit it cuts DATA_FRAGs to fit.
  const bool limit = t.max_message_bytes > 0 &&
                     t.max_message_bytes < eprosima::fastdds::rtps::s_maximumMessageSize;
  const bool custom = !t.interfaces.empty() || !t.peers.empty() || !t.multicast ||
                      !t.shared_memory || limit || !t.discovery_server.empty();
  if (!custom) return qos;

  qos.transport().use_builtin_transports = false;
  auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
  udp->interfaceWhiteList = t.interfaces;
  udp->maxInitialPeersRange = static_cast<uint32_t>(t.max_participants_per_host);
  udp->receiveBufferSize = t.socket_buffer_bytes;
  udp->sendBufferSize = t.socket_buffer_bytes;
  // The participant's fragment size is the smallest of its transports' (shared memory too).
  if (limit) udp->maxMessageSize = t.max_message_bytes;
  qos.transport().user_transports.push_back(udp);
  if (t.shared_memory) {
    auto shm = std::make_shared<eprosima::fastdds::rtps::SharedMemTransportDescriptor>();
    // The default 512 kB segment makes a 1 MB map wait for the reader to free
    // space fragment by fragment; a segment holding a few maps does not.
    shm->segment_size(t.socket_buffer_bytes);
    qos.transport().user_transports.push_back(shm);
  }
  for (const auto& peer : t.peers) {
    eprosima::fastrtps::rtps::Locator_t locator;
    frtps::rtps::IPLocator::setIPv4(locator, peer);
    if (!frtps::rtps::IPLocator::isIPv4(peer)) fail("peer '" + peer + "' is not an IPv4 address");
    qos.wire_protocol().builtin.initialPeersList.push_back(locator);
  }
  if (!t.discovery_server.empty()) {
    const auto colon = t.discovery_server.rfind(':');
    const std::string ip = t.discovery_server.substr(0, colon);
    int port = 0;
    if (colon != std::string::npos) {
      // The whole rest must be the number ("127.0.0.1:12ab" is refused, not port 12).
      const std::string p = t.discovery_server.substr(colon + 1);
      const auto [end, ec] = std::from_chars(p.data(), p.data() + p.size(), port);
      if (ec != std::errc() || end != p.data() + p.size()) port = 0;
    }
    if (colon == std::string::npos || !frtps::rtps::IPLocator::isIPv4(ip) || port <= 0 ||
        port > 65535)
      fail("discovery server '" + t.discovery_server + "' is not IPv4:PORT");
    auto& discovery = qos.wire_protocol().builtin.discovery_config;
    discovery.discoveryProtocol = frtps::rtps::DiscoveryProtocol_t::CLIENT;
    frtps::rtps::RemoteServerAttributes server;
    // Server 0's well-known GUID prefix, as `fastdds discovery -i 0` uses.
    frtps::rtps::get_server_client_default_guidPrefix(0, server.guidPrefix);
    eprosima::fastrtps::rtps::Locator_t locator;
    frtps::rtps::IPLocator::setIPv4(locator, ip);
    locator.port = static_cast<uint32_t>(port);
    server.metatrafficUnicastLocatorList.push_back(locator);
    discovery.m_DiscoveryServers.push_back(server);
  }
  if (!t.multicast) {
    // Discovery then reaches peers by unicast only: the initial peers above.
    qos.wire_protocol().builtin.avoid_builtin_multicast = true;
    qos.wire_protocol().builtin.metatrafficMulticastLocatorList.clear();
  }
  return qos;
}

FastParticipant::FastParticipant(const ParticipantOptions& options) {
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  participant_ = factory->create_participant(options.domain_id, participant_qos(options));
  if (participant_ == nullptr) {
    fail("cannot create participant on domain " + std::to_string(options.domain_id) +
         security_refusal(options.security));
  }
  publisher_ = participant_->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  subscriber_ = participant_->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  if (publisher_ == nullptr || subscriber_ == nullptr) {
    factory->delete_participant(participant_);
    fail("cannot create publisher/subscriber");
  }
}

FastParticipant::~FastParticipant() {
  participant_->delete_contained_entities();
  fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
}

fdds::Topic* FastParticipant::acquire_topic(const fdds::TypeSupport& type, std::string_view name) {
  std::lock_guard lock(topics_mutex_);
  auto it = topics_.find(name);
  if (it == topics_.end()) {
    if (type.register_type(participant_) != kRetOk) {
      fail("cannot register type " + type.get_type_name());
    }
    fdds::Topic* topic = participant_->create_topic(std::string(name), type.get_type_name(),
                                                    fdds::TOPIC_QOS_DEFAULT);
    if (topic == nullptr) fail("cannot create topic " + std::string(name));
    it = topics_.emplace(std::string(name), TopicUse{topic, 0}).first;
  }
  ++it->second.users;
  return it->second.topic;
}

void FastParticipant::release_topic(fdds::Topic* topic) {
  std::lock_guard lock(topics_mutex_);
  for (auto it = topics_.begin(); it != topics_.end(); ++it) {
    if (it->second.topic == topic && --it->second.users == 0) {
      participant_->delete_topic(topic);
      topics_.erase(it);
      return;
    }
  }
}

template <class Q>
void apply(const QosSettings& s, Q& qos) {
  qos.reliability().kind =
      s.reliable ? fdds::RELIABLE_RELIABILITY_QOS : fdds::BEST_EFFORT_RELIABILITY_QOS;
  qos.durability().kind =
      s.transient_local ? fdds::TRANSIENT_LOCAL_DURABILITY_QOS : fdds::VOLATILE_DURABILITY_QOS;
  qos.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
  qos.history().depth = s.depth;
  // Keep-last depth bounds each instance; the number of instances is the peers' (a sensor
  // each, a finished submap each: hundreds on robot/submap, all for a late joiner). Fast
  // DDS's defaults cap a writer or reader at 10 instances and 5000 samples, past which
  // writes fail and readers drop new keys; 0 is its "unlimited", Cyclone's default.
  qos.resource_limits().max_samples = 0;
  qos.resource_limits().max_instances = 0;
  qos.resource_limits().max_samples_per_instance = 0;
  if (s.liveliness_lease_s > 0) {
    qos.liveliness().kind = fdds::AUTOMATIC_LIVELINESS_QOS;
    qos.liveliness().lease_duration = Duration(s.liveliness_lease_s);
    qos.liveliness().announcement_period = Duration(s.liveliness_lease_s / 3.0);
  }
}

class WriterListener final : public fdds::DataWriterListener {
 public:
  void on_publication_matched(fdds::DataWriter*,
                              const fdds::PublicationMatchedStatus& status) override {
    matched.set(status.current_count);
  }
  MatchCounter matched;
};

// A type the DDS layer knows by name alone: the sample is its serialized bytes (encapsulation
// header first), copied to and from the payload as they are. Keyless; unbounded, so Fast DDS
// never takes it for data sharing.
class SerializedType final : public fdds::TopicDataType {
 public:
  explicit SerializedType(std::string_view name) {
    setName(std::string(name).c_str());
    m_typeSize = 4096;  // the payloads' first allocation; larger ones grow it
    m_isGetKeyDefined = false;
  }
  bool serialize(void* data, frtps::rtps::SerializedPayload_t* payload) override {
    const auto& bytes = static_cast<const SerializedSample*>(data)->bytes;
    if (bytes.size() < 4 || bytes.size() + wire_padding(bytes.size()) > payload->max_size)
      return false;
    payload->length = static_cast<uint32_t>(write_padded(bytes, payload->data));
    payload->encapsulation = bytes[1] == 0 ? CDR_BE : CDR_LE;
    return true;
  }
  bool deserialize(frtps::rtps::SerializedPayload_t* payload, void* data) override {
    auto& bytes = static_cast<SerializedSample*>(data)->bytes;
    bytes.assign(payload->data, payload->data + payload->length);
    unpad_from_wire(bytes);
    return true;
  }
  std::function<uint32_t()> getSerializedSizeProvider(void* data) override {
    const auto size =
        static_cast<uint32_t>(static_cast<const SerializedSample*>(data)->bytes.size());
    return [size] { return static_cast<uint32_t>(size + wire_padding(size)); };
  }
  void* createData() override { return new SerializedSample(); }
  void deleteData(void* data) override { delete static_cast<SerializedSample*>(data); }
  bool getKey(void*, frtps::rtps::InstanceHandle_t*, bool) override { return false; }
};

SampleInfo sample_info(const fdds::SampleInfo& info) {
  return SampleInfo{to_ns(info.source_timestamp), now_ns(),
                    detail::publisher_id(info.sample_identity.writer_guid().guidPrefix.value)};
}

// How the samples of a writer or reader meet Fast DDS: the generated type of an application
// struct (converted on the way), or a serialized sample as it is.
template <class App>
struct GeneratedSupport {
  using Wire = typename fastdds::WireOf<App>::Type;
  static fdds::TypeSupport make(std::string_view) {
    return fdds::TypeSupport(new typename fastdds::WireOf<App>::PubSub());
  }
  static bool write(fdds::DataWriter* writer, const void* sample) {
    Wire wire;
    fastdds::to_wire(*static_cast<const App*>(sample), wire);
    return static_cast<bool>(writer->write(&wire));
  }
  static void take(fdds::DataReader* reader, const SampleSink& sink) {
    fdds::SampleInfo info;
    for (Wire wire; reader->take_next_sample(&wire, &info) == kRetOk; wire = Wire()) {
      if (!info.valid_data) continue;
      App app;
      fastdds::from_wire(std::move(wire), app);  // moves what it can, copies the rest
      sink(&app, sample_info(info));
    }
  }
};

struct SerializedSupport {
  static fdds::TypeSupport make(std::string_view type_name) {
    return fdds::TypeSupport(new SerializedType(type_name));
  }
  static bool write(fdds::DataWriter* writer, const void* sample) {
    return static_cast<bool>(writer->write(const_cast<void*>(sample)));
  }
  static void take(fdds::DataReader* reader, const SampleSink& sink) {
    SerializedSample sample;
    fdds::SampleInfo info;
    while (reader->take_next_sample(&sample, &info) == kRetOk) {
      if (info.valid_data) sink(&sample, sample_info(info));
    }
  }
};

template <class Support>
class FastWriter final : public BackendWriter {
 public:
  FastWriter(std::shared_ptr<FastParticipant> owner, std::string_view type_name,
             std::string_view topic_name, const QosSettings& settings)
      : owner_(std::move(owner)),
        type_(Support::make(type_name)),
        topic_(owner_->acquire_topic(type_, topic_name)) {
    fdds::DataWriterQos qos = fdds::DATAWRITER_QOS_DEFAULT;
    apply(settings, qos);
    // A lost fragment, and the history a late reader asks for, wait for the writer's next
    // heartbeat: Fast DDS's 3 s default made a robot_node that joined late wait 9 s for its
    // driver's odometry. Cyclone's period, 100 ms; heartbeats stop once all is acknowledged.
    qos.reliable_writer_qos().times.heartbeatPeriod = Duration(0, 100'000'000);
    writer_ = owner_->publisher()->create_datawriter(topic_, qos, &listener_,
                                                     fdds::StatusMask::publication_matched());
    if (writer_ == nullptr) {
      owner_->release_topic(topic_);
      fail("cannot create writer on " + std::string(topic_name));
    }
  }
  ~FastWriter() override {
    writer_->set_listener(nullptr);
    owner_->publisher()->delete_datawriter(writer_);
    owner_->release_topic(topic_);
  }

  void write(const void* sample) override {
    if (!Support::write(writer_, sample)) fail("write failed on " + topic_->get_name());
  }
  int32_t matched_readers() const override { return listener_.matched.get(); }
  bool wait_for_matched(int32_t count, Clock::duration timeout) override {
    return listener_.matched.wait_for(count, timeout);
  }
  bool wait_for_acks(Clock::duration timeout) override {
    return writer_->wait_for_acknowledgments(to_duration(timeout)) == kRetOk;
  }

 private:
  std::shared_ptr<FastParticipant> owner_;
  fdds::TypeSupport type_;
  fdds::Topic* topic_;
  WriterListener listener_;
  fdds::DataWriter* writer_ = nullptr;
};

template <class Support>
class FastReader final : public BackendReader, private fdds::DataReaderListener {
 public:
  FastReader(std::shared_ptr<FastParticipant> owner, std::string_view type_name,
             std::string_view topic_name, const QosSettings& settings, SampleSink sink)
      : owner_(std::move(owner)),
        type_(Support::make(type_name)),
        topic_(owner_->acquire_topic(type_, topic_name)),
        sink_(std::move(sink)) {
    fdds::DataReaderQos qos = fdds::DATAREADER_QOS_DEFAULT;
    apply(settings, qos);
    const auto mask = fdds::StatusMask::data_available() << fdds::StatusMask::subscription_matched()
                                                         << fdds::StatusMask::liveliness_changed();
    reader_ = owner_->subscriber()->create_datareader(topic_, qos, this, mask);
    if (reader_ == nullptr) {
      owner_->release_topic(topic_);
      fail("cannot create reader on " + std::string(topic_name));
    }
  }
  ~FastReader() override {
    reader_->set_listener(nullptr);
    owner_->subscriber()->delete_datareader(reader_);
    owner_->release_topic(topic_);
  }

  int32_t matched_writers() const override { return matched_.get(); }
  bool wait_for_matched(int32_t count, Clock::duration timeout) override {
    return matched_.wait_for(count, timeout);
  }
  int32_t alive_writers() const override { return alive_.get(); }

 private:
  void on_data_available(fdds::DataReader* reader) override { Support::take(reader, sink_); }
  void on_subscription_matched(fdds::DataReader*,
                               const fdds::SubscriptionMatchedStatus& status) override {
    matched_.set(status.current_count);
  }
  void on_liveliness_changed(fdds::DataReader*,
                             const fdds::LivelinessChangedStatus& status) override {
    alive_.set(status.alive_count);
  }

  std::shared_ptr<FastParticipant> owner_;
  fdds::TypeSupport type_;
  fdds::Topic* topic_;
  SampleSink sink_;
  MatchCounter matched_;
  MatchCounter alive_;
  fdds::DataReader* reader_ = nullptr;
};

std::unique_ptr<BackendWriter> FastParticipant::create_writer(TypeId type, std::string_view topic,
                                                              const QosSettings& qos) {
  return visit_type(type, [&]<class T>() -> std::unique_ptr<BackendWriter> {
    return std::make_unique<FastWriter<GeneratedSupport<T>>>(shared_from_this(), "", topic, qos);
  });
}

std::unique_ptr<BackendReader> FastParticipant::create_reader(TypeId type, std::string_view topic,
                                                              const QosSettings& qos,
                                                              SampleSink sink) {
  return visit_type(type, [&]<class T>() -> std::unique_ptr<BackendReader> {
    return std::make_unique<FastReader<GeneratedSupport<T>>>(shared_from_this(), "", topic, qos,
                                                             std::move(sink));
  });
}

std::unique_ptr<BackendWriter> FastParticipant::create_serialized_writer(std::string_view type_name,
                                                                         std::string_view topic,
                                                                         const QosSettings& qos) {
  return std::make_unique<FastWriter<SerializedSupport>>(shared_from_this(), type_name, topic, qos);
}

std::unique_ptr<BackendReader> FastParticipant::create_serialized_reader(std::string_view type_name,
                                                                         std::string_view topic,
                                                                         const QosSettings& qos,
                                                                         SampleSink sink) {
  return std::make_unique<FastReader<SerializedSupport>>(shared_from_this(), type_name, topic, qos,
                                                         std::move(sink));
}

}  // namespace

std::shared_ptr<BackendParticipant> make_fastdds_participant(const ParticipantOptions& options) {
  return std::make_shared<FastParticipant>(options);
}

}  // namespace sensornet::dds::detail
