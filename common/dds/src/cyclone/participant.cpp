// Cyclone DDS 0.10 backend (C API). A domain is created with our transport config
// the first time a participant of this process joins it, and shared by reference
// count: deleting a Cyclone domain deletes every participant in it.

#include <dds/dds.h>
#include <dds/ddsi/ddsi_serdata.h>
#include <dlfcn.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <sstream>
#include <string>
#include <type_traits>
#include <unordered_map>

#include "../publisher_id.hpp"
#include "../serialized_padding.hpp"
#include "convert.hpp"
#include "sensornet/dds/backend.hpp"
#include "sensornet/dds/error.hpp"
#include "sensornet/messages/cdr.hpp"
#include "serialized_type.hpp"

namespace sensornet::dds::detail {
namespace {

[[noreturn]] void fail(const std::string& what, dds_return_t rc) {
  throw DdsError("cyclonedds: " + what + ": " + dds_strretcode(rc));
}

int64_t now_ns() { return Time::now().nanoseconds(); }

dds_duration_t to_dds(Clock::duration d) {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(d).count();
}

// Cyclone 0.10's defaults (ddsi_config_init_default).
constexpr uint32_t kCycloneMaxMessage = 14720;
constexpr uint32_t kCycloneRexmit = 1456;
constexpr uint32_t kCycloneFragment = 1344;
// RTPS header, INFO_DST, INFO_TS and DATA_FRAG with its inline QoS (key hash, status info).
constexpr uint32_t kFragmentHeaders = 128;

bool cuts_datagrams(const TransportOptions& t) {
  return t.max_message_bytes > kFragmentHeaders && t.max_message_bytes < kCycloneMaxMessage;
}

std::string domain_config(const TransportOptions& t) {
  std::ostringstream xml;
  xml << "<CycloneDDS><Domain id=\"any\"><General>";
  if (!t.interfaces.empty()) {
    xml << "<Interfaces>";
    for (const auto& a : t.interfaces) xml << "<NetworkInterface address=\"" << a << "\"/>";
    xml << "</Interfaces>";
  }
  xml << "<AllowMulticast>" << (t.multicast ? "default" : "false") << "</AllowMulticast>";
  if (cuts_datagrams(t)) {
    // Cyclone packs up to 14720 B in a datagram (~10 IP fragments on Ethernet); its
    // retransmits already stay under 1456 B. Fragments keep room for the submessage headers.
    xml << "<MaxMessageSize>" << t.max_message_bytes << "B</MaxMessageSize>";
    xml << "<MaxRexmitMessageSize>" << std::min(t.max_message_bytes, kCycloneRexmit)
        << "B</MaxRexmitMessageSize>";
    xml << "<FragmentSize>" << std::min(kCycloneFragment, t.max_message_bytes - kFragmentHeaders)
        << "B</FragmentSize>";
  }
  xml << "</General><Discovery>";
  // Several participants per host (one per node) need distinct unicast ports.
  xml << "<ParticipantIndex>auto</ParticipantIndex><MaxAutoParticipantIndex>"
      << t.max_participants_per_host << "</MaxAutoParticipantIndex>";
  if (!t.peers.empty()) {
    xml << "<Peers>";
    for (const auto& p : t.peers) xml << "<Peer address=\"" << p << "\"/>";
    xml << "</Peers>";
    // Announced to the peers every 3 s, as Fast DDS does: a peer that comes up after this
    // participant (fusion_server started after its sensors) hears it within 3 s, not the
    // ~8 s of Cyclone's default (its lease less a margin).
    xml << "<SPDPInterval>3 s</SPDPInterval>";
  }
  xml << "</Discovery><Internal>";
  // min="default": a kernel that caps the size must not fail participant creation.
  xml << "<SocketReceiveBufferSize min=\"default\" max=\"" << t.socket_buffer_bytes << "B\"/>";
  xml << "</Internal></Domain></CycloneDDS>";
  return xml.str();
}

// Reference-counted Cyclone domains of this process.
class DomainRegistry {
 public:
  static DomainRegistry& instance() {
    static DomainRegistry registry;
    return registry;
  }
  void acquire(dds_domainid_t id, const TransportOptions& transport) {
    std::lock_guard lock(mutex_);
    auto& use = domains_[id];
    if (use.users++ > 0) return;
    const bool custom = !transport.interfaces.empty() || !transport.peers.empty() ||
                        !transport.multicast || cuts_datagrams(transport);
    // Without custom transport settings, CYCLONEDDS_URI (or Cyclone's defaults) apply.
    const std::string config = custom ? domain_config(transport) : std::string();
    use.entity = dds_create_domain(id, custom ? config.c_str() : nullptr);
    if (use.entity < 0) {
      const auto rc = use.entity;
      domains_.erase(id);
      fail("cannot create domain " + std::to_string(id), rc);
    }
  }
  void release(dds_domainid_t id) {
    std::lock_guard lock(mutex_);
    auto it = domains_.find(id);
    if (it == domains_.end() || --it->second.users > 0) return;
    dds_delete(it->second.entity);
    domains_.erase(it);
  }

 private:
  struct Use {
    dds_entity_t entity = 0;
    int users = 0;
  };
  std::mutex mutex_;
  std::map<dds_domainid_t, Use> domains_;
};

struct Qos {
  explicit Qos(const QosSettings& s) : qos(dds_create_qos()) {
    dds_qset_reliability(qos, s.reliable ? DDS_RELIABILITY_RELIABLE : DDS_RELIABILITY_BEST_EFFORT,
                         DDS_SECS(1));
    dds_qset_durability(
        qos, s.transient_local ? DDS_DURABILITY_TRANSIENT_LOCAL : DDS_DURABILITY_VOLATILE);
    dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, s.depth);
    // What a transient-local writer keeps for late readers is the durability service's
    // history, keep last 1 by default: the whole depth is meant (odometry for a robot_node
    // that discovers its driver late got only the newest sample).
    if (s.transient_local) {
      dds_qset_durability_service(qos, 0, DDS_HISTORY_KEEP_LAST, s.depth, DDS_LENGTH_UNLIMITED,
                                  DDS_LENGTH_UNLIMITED, DDS_LENGTH_UNLIMITED);
    }
    if (s.liveliness_lease_s > 0) {
      dds_qset_liveliness(qos, DDS_LIVELINESS_AUTOMATIC,
                          static_cast<dds_duration_t>(s.liveliness_lease_s * 1e9));
    }
  }
  ~Qos() { dds_delete_qos(qos); }
  Qos(const Qos&) = delete;
  Qos& operator=(const Qos&) = delete;
  dds_qos_t* qos;
};

struct Listener {
  explicit Listener(void* arg) : listener(dds_create_listener(arg)) {}
  ~Listener() { dds_delete_listener(listener); }
  Listener(const Listener&) = delete;
  Listener& operator=(const Listener&) = delete;
  dds_listener_t* listener;
};

// Where Debian keeps Cyclone's security plugins: beside libddsc, in its package's own folder
// (/usr/lib/<triplet>/libddsc0debian/), which the loader's search path does not include.
std::string security_plugin(const char* name) {
  Dl_info info{};
  if (dladdr(reinterpret_cast<void*>(&dds_create_participant), &info) != 0 &&
      info.dli_fname != nullptr) {
    const std::filesystem::path dir = std::filesystem::path(info.dli_fname).parent_path();
    for (const auto& candidate : {dir / "libddsc0debian" / ("lib" + std::string(name) + ".so"),
                                  dir / ("lib" + std::string(name) + ".so")}) {
      if (std::filesystem::exists(candidate)) return candidate.string();
    }
  }
  return name;  // the loader's search path
}

// The builtin security plugins as participant QoS properties (Cyclone 0.10,
// dds_security_api_defs.h: dds.sec.auth.*, dds.sec.access.*, dds.sec.crypto.*).
void add_security(const SecurityOptions& s, dds_qos_t* qos) {
  if (!s.enabled()) return;
  auto file = [](const std::string& path) {
    return "file:" + std::filesystem::absolute(path).lexically_normal().string();
  };
  auto plugin = [&](const std::string& kind, const char* library, const char* what) {
    dds_qset_prop(qos, ("dds.sec." + kind + ".library.path").c_str(),
                  security_plugin(library).c_str());
    dds_qset_prop(qos, ("dds.sec." + kind + ".library.init").c_str(),
                  ("init_" + std::string(what)).c_str());
    dds_qset_prop(qos, ("dds.sec." + kind + ".library.finalize").c_str(),
                  ("finalize_" + std::string(what)).c_str());
  };
  plugin("auth", "dds_security_auth", "authentication");
  plugin("access", "dds_security_ac", "access_control");
  plugin("crypto", "dds_security_crypto", "crypto");
  dds_qset_prop(qos, "dds.sec.auth.identity_ca", file(s.identity_ca).c_str());
  dds_qset_prop(qos, "dds.sec.auth.identity_certificate", file(s.certificate).c_str());
  dds_qset_prop(qos, "dds.sec.auth.private_key", file(s.private_key).c_str());
  // Cyclone's own name for it (dds_security_api_defs.h has none for a CRL).
  if (!s.crl.empty())
    dds_qset_prop(qos, "org.eclipse.cyclonedds.sec.auth.crl", file(s.crl).c_str());
  dds_qset_prop(qos, "dds.sec.access.permissions_ca", file(s.permissions_ca).c_str());
  dds_qset_prop(qos, "dds.sec.access.governance", file(s.governance).c_str());
  dds_qset_prop(qos, "dds.sec.access.permissions", file(s.permissions).c_str());
}

class CycloneParticipant final : public BackendParticipant,
                                 public std::enable_shared_from_this<CycloneParticipant> {
 public:
  explicit CycloneParticipant(const ParticipantOptions& options) : domain_(options.domain_id) {
    if (!options.transport.discovery_server.empty())
      throw DdsError(
          "cyclonedds: no Discovery Server (a Fast DDS protocol); list the peers "
          "instead (dds.peers), or run this node on fastdds");
    DomainRegistry::instance().acquire(domain_, options.transport);
    dds_qos_t* qos = dds_create_qos();
    dds_qset_entity_name(qos, options.name.c_str());
    add_security(options.security, qos);
    participant_ = dds_create_participant(domain_, qos, nullptr);
    dds_delete_qos(qos);
    if (participant_ < 0) {
      const auto rc = participant_;
      DomainRegistry::instance().release(domain_);
      fail("cannot create participant on domain " + std::to_string(domain_) +
               security_refusal(options.security),
           rc);
    }
  }
  ~CycloneParticipant() override {
    dds_delete(participant_);
    DomainRegistry::instance().release(domain_);
  }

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

  dds_entity_t create_topic(const dds_topic_descriptor_t* desc, std::string_view name) {
    const dds_entity_t topic =
        dds_create_topic(participant_, desc, std::string(name).c_str(), nullptr, nullptr);
    if (topic < 0) fail("cannot create topic " + std::string(name), topic);
    return topic;
  }
  dds_entity_t create_topic(std::string_view type_name, std::string_view name) {
    ddsi_sertype* type = cyclone::make_serialized_type(type_name);
    const dds_entity_t topic = dds_create_topic_sertype(participant_, std::string(name).c_str(),
                                                        &type, nullptr, nullptr, nullptr);
    if (topic < 0) fail("cannot create topic " + std::string(name), topic);
    return topic;
  }
  dds_entity_t entity() const { return participant_; }

 private:
  dds_domainid_t domain_;
  dds_entity_t participant_ = 0;
};

// How the samples of a writer or reader meet Cyclone: the generated type of an application
// struct (converted on the way), or a serialized sample as it is (serialized_type.hpp).
template <class App>
struct GeneratedSupport {
  using W = cyclone::Wire<App>;
  static dds_entity_t topic(CycloneParticipant& p, std::string_view, std::string_view name) {
    return p.create_topic(W::descriptor(), name);
  }
  static dds_return_t write(dds_entity_t writer, const void* sample) {
    return W::write(writer, *static_cast<const App*>(sample));
  }
  // Scans and maps are decoded from the received CDR straight into the application struct:
  // one copy of their sequences, where a loaned generated sample and then std::vector made
  // two (a 1 MB map, docs/benchmarks.md). Cyclone has checked the bytes against the type on
  // arrival (dds_stream_normalize), and cdr::decode is held to its encoding by cdr_test.
  static constexpr bool kFromCdr =
      std::is_same_v<App, LaserScan> || std::is_same_v<App, OccupancyGrid>;

  template <class Deliver>
  static void take(dds_entity_t reader, Deliver&& deliver) {
    if constexpr (kFromCdr) {
      take_cdr(reader, deliver);
      return;
    }
    constexpr std::size_t kBatch = 16;
    for (;;) {
      std::array<void*, kBatch> samples{};  // null pointers: Cyclone loans its buffers
      std::array<dds_sample_info_t, kBatch> infos{};
      const int32_t n = dds_take(reader, samples.data(), infos.data(), kBatch, kBatch);
      if (n <= 0) return;
      for (int32_t i = 0; i < n; ++i) {
        const auto k = static_cast<std::size_t>(i);
        if (!infos[k].valid_data) continue;
        App app;
        W::read(*static_cast<const typename W::Type*>(samples[k]), app);
        deliver(&app, infos[k]);
      }
      dds_return_loan(reader, samples.data(), n);
    }
  }

  template <class Deliver>
  static void take_cdr(dds_entity_t reader, Deliver& deliver) {
    for (;;) {
      ddsi_serdata* data = nullptr;
      dds_sample_info_t info{};
      if (dds_takecdr(reader, &data, 1, &info, DDS_ANY_STATE) <= 0) return;
      std::optional<App> app;
      if (info.valid_data) {
        ddsrt_iovec_t ref{};
        ddsi_serdata* held = ddsi_serdata_to_ser_ref(data, 0, ddsi_serdata_size(data), &ref);
        try {
          app = cdr::decode<App>({static_cast<const uint8_t*>(ref.iov_base), ref.iov_len});
        } catch (const cdr::DecodeError&) {
          // Not reachable with bytes Cyclone accepted; a C callback must not throw.
        }
        ddsi_serdata_to_ser_unref(held, &ref);
      }
      ddsi_serdata_unref(data);
      if (app) deliver(&*app, info);
    }
  }
};

struct SerializedSupport {
  static dds_entity_t topic(CycloneParticipant& p, std::string_view type_name,
                            std::string_view name) {
    return p.create_topic(type_name, name);
  }
  static dds_return_t write(dds_entity_t writer, const void* sample) {
    return dds_write(writer, sample);
  }
  template <class Deliver>
  static void take(dds_entity_t reader, Deliver&& deliver) {
    for (;;) {
      ddsi_serdata* data = nullptr;
      dds_sample_info_t info{};
      if (dds_takecdr(reader, &data, 1, &info, DDS_ANY_STATE) <= 0) return;
      if (info.valid_data) {
        SerializedSample sample;
        sample.bytes.resize(ddsi_serdata_size(data));
        ddsi_serdata_to_ser(data, 0, sample.bytes.size(), sample.bytes.data());
        unpad_from_wire(sample.bytes);
        deliver(&sample, info);
      }
      ddsi_serdata_unref(data);
    }
  }
};

template <class Support>
class CycloneWriter final : public BackendWriter {
 public:
  CycloneWriter(std::shared_ptr<CycloneParticipant> owner, std::string_view type_name,
                std::string_view topic_name, const QosSettings& settings)
      : owner_(std::move(owner)), name_(topic_name) {
    topic_ = Support::topic(*owner_, type_name, topic_name);
    Qos qos(settings);
    Listener listener(this);
    dds_lset_publication_matched(listener.listener, &CycloneWriter::on_matched);
    writer_ = dds_create_writer(owner_->entity(), topic_, qos.qos, listener.listener);
    if (writer_ < 0) {
      dds_delete(topic_);
      fail("cannot create writer on " + name_, writer_);
    }
  }
  ~CycloneWriter() override {
    dds_delete(writer_);  // waits for a listener callback in progress
    dds_delete(topic_);
  }

  void write(const void* sample) override {
    const dds_return_t rc = Support::write(writer_, sample);
    if (rc < 0) fail("write failed on " + name_, rc);
  }
  int32_t matched_readers() const override { return matched_.get(); }
  bool wait_for_matched(int32_t count, Clock::duration timeout) override {
    return matched_.wait_for(count, timeout);
  }
  bool wait_for_acks(Clock::duration timeout) override {
    return dds_wait_for_acks(writer_, to_dds(timeout)) == DDS_RETCODE_OK;
  }

 private:
  static void on_matched(dds_entity_t, const dds_publication_matched_status_t status, void* arg) {
    static_cast<CycloneWriter*>(arg)->matched_.set(static_cast<int32_t>(status.current_count));
  }

  std::shared_ptr<CycloneParticipant> owner_;
  std::string name_;
  MatchCounter matched_;
  dds_entity_t topic_ = 0;
  dds_entity_t writer_ = 0;
};

template <class Support>
class CycloneReader final : public BackendReader {
 public:
  CycloneReader(std::shared_ptr<CycloneParticipant> owner, std::string_view type_name,
                std::string_view topic_name, const QosSettings& settings, SampleSink sink)
      : owner_(std::move(owner)), sink_(std::move(sink)) {
    topic_ = Support::topic(*owner_, type_name, topic_name);
    Qos qos(settings);
    Listener listener(this);
    dds_lset_data_available(listener.listener, &CycloneReader::on_data);
    dds_lset_subscription_matched(listener.listener, &CycloneReader::on_matched);
    dds_lset_liveliness_changed(listener.listener, &CycloneReader::on_liveliness);
    reader_ = dds_create_reader(owner_->entity(), topic_, qos.qos, listener.listener);
    if (reader_ < 0) {
      dds_delete(topic_);
      fail("cannot create reader on " + std::string(topic_name), reader_);
    }
  }
  ~CycloneReader() override {
    dds_delete(reader_);
    dds_delete(topic_);
  }

  int32_t matched_writers() const override { return matched_.get(); }
  bool wait_for_matched(int32_t count, Clock::duration timeout) override {
    return matched_.wait_for(count, timeout);
  }
  int32_t alive_writers() const override { return alive_.get(); }

 private:
  static void on_data(dds_entity_t reader, void* arg) {
    static_cast<CycloneReader*>(arg)->drain(reader);
  }
  static void on_matched(dds_entity_t, const dds_subscription_matched_status_t status, void* arg) {
    static_cast<CycloneReader*>(arg)->matched_.set(static_cast<int32_t>(status.current_count));
  }
  static void on_liveliness(dds_entity_t, const dds_liveliness_changed_status_t status, void* arg) {
    static_cast<CycloneReader*>(arg)->alive_.set(static_cast<int32_t>(status.alive_count));
  }

  // Cyclone's sample info names the writer by a local handle; its participant's GUID comes
  // from the discovery data, looked up once per writer.
  uint64_t publisher(dds_entity_t reader, dds_instance_handle_t writer) {
    const std::lock_guard lock(publishers_mutex_);
    const auto it = publishers_.find(writer);
    if (it != publishers_.end()) return it->second;
    uint64_t id = 0;
    if (dds_builtintopic_endpoint_t* ep = dds_get_matched_publication_data(reader, writer)) {
      id = detail::publisher_id(ep->participant_key.v);
      dds_builtintopic_free_endpoint(ep);
    }
    if (id != 0) publishers_.emplace(writer, id);  // unknown yet: asked again next time
    return id;
  }

  void drain(dds_entity_t reader) {
    Support::take(reader, [&](void* sample, const dds_sample_info_t& info) {
      sink_(sample, SampleInfo{info.source_timestamp, now_ns(),
                               publisher(reader, info.publication_handle)});
    });
  }

  std::shared_ptr<CycloneParticipant> owner_;
  SampleSink sink_;
  MatchCounter matched_;
  MatchCounter alive_;
  dds_entity_t topic_ = 0;
  dds_entity_t reader_ = 0;
  std::mutex publishers_mutex_;
  std::unordered_map<dds_instance_handle_t, uint64_t> publishers_;
};

std::unique_ptr<BackendWriter> CycloneParticipant::create_writer(TypeId type,
                                                                 std::string_view topic,
                                                                 const QosSettings& qos) {
  return visit_type(type, [&]<class T>() -> std::unique_ptr<BackendWriter> {
    return std::make_unique<CycloneWriter<GeneratedSupport<T>>>(shared_from_this(), "", topic, qos);
  });
}

std::unique_ptr<BackendReader> CycloneParticipant::create_reader(TypeId type,
                                                                 std::string_view topic,
                                                                 const QosSettings& qos,
                                                                 SampleSink sink) {
  return visit_type(type, [&]<class T>() -> std::unique_ptr<BackendReader> {
    return std::make_unique<CycloneReader<GeneratedSupport<T>>>(shared_from_this(), "", topic, qos,
                                                                std::move(sink));
  });
}

std::unique_ptr<BackendWriter> CycloneParticipant::create_serialized_writer(
    std::string_view type_name, std::string_view topic, const QosSettings& qos) {
  return std::make_unique<CycloneWriter<SerializedSupport>>(shared_from_this(), type_name, topic,
                                                            qos);
}

std::unique_ptr<BackendReader> CycloneParticipant::create_serialized_reader(
    std::string_view type_name, std::string_view topic, const QosSettings& qos, SampleSink sink) {
  return std::make_unique<CycloneReader<SerializedSupport>>(shared_from_this(), type_name, topic,
                                                            qos, std::move(sink));
}

}  // namespace

std::shared_ptr<BackendParticipant> make_cyclone_participant(const ParticipantOptions& options) {
  return std::make_shared<CycloneParticipant>(options);
}

}  // namespace sensornet::dds::detail
