#pragma once
// The interface each vendor implements. Application code never includes this:
// it uses Participant, Writer<T> and Reader<T> (participant.hpp).

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <string_view>
#include <vector>

#include "sensornet/dds/qos.hpp"
#include "sensornet/dds/type_id.hpp"
#include "sensornet/dds/vendor.hpp"

namespace sensornet::dds {

// A sample as the wire carries it: XCDR1 with its 4-byte encapsulation header (00 01 00 00:
// little-endian), of a type the DDS layer knows only by name (the ROS 2 types, docs/ros2.md).
// Keyless: one instance per topic.
struct SerializedSample {
  std::vector<uint8_t> bytes;
};

struct SampleInfo {
  int64_t source_timestamp_ns = 0;     // writer's clock at write()
  int64_t reception_timestamp_ns = 0;  // reader's clock when taken
  // The publishing participant (a hash of its GUID prefix, the same on both vendors): who
  // sent it, so that two publishers under one id can be told apart. 0: unknown.
  uint64_t publisher = 0;
};

// How a participant reaches its peers. The default is the vendor's own (multicast
// discovery on every interface).
struct TransportOptions {
  std::vector<std::string> interfaces;     // IPv4 addresses to use; empty: all
  std::vector<std::string> peers;          // unicast discovery peers (IPv4 addresses)
  bool multicast = true;                   // multicast discovery and data
  bool shared_memory = true;               // Fast DDS shared memory between local participants
  int32_t max_participants_per_host = 32;  // unicast discovery probes this many ports
  // Socket buffers asked for (the kernel caps them at net.core.rmem_max/wmem_max).
  // The vendors' defaults (~200 kB) overflow on a burst of map fragments.
  uint32_t socket_buffer_bytes = 4U << 20;
  // Largest UDP datagram sent; larger samples go as RTPS fragments, so that reliability
  // repairs the fragments lost, not whole samples. 0: the path MTU of the interfaces used,
  // less the IP and UDP headers (dds::udp_payload_limit: 1472 on Ethernet; on loopback the
  // vendors' own limits stand). Set it below that for a path with a smaller MTU (a tunnel).
  uint32_t max_message_bytes = 0;
  // "IP:PORT" of a Fast DDS Discovery Server (`fastdds discovery -i 0 -l IP -p PORT`): the
  // participant finds the others through it instead of announcing itself to every peer
  // (simple discovery is O(N^2) in messages). Fast DDS only; empty: simple discovery.
  std::string discovery_server;

  // Loopback only, unicast discovery: what tests and the one-machine demo use.
  static TransportOptions loopback();
};

// DDS Security 1.1 with the vendors' builtin plugins (PKI-DH authentication, access
// control by signed governance and permissions, AES-GCM crypto): six files, as
// `sensornet-pki` writes them for a node (docs/security.md). All empty: no security. Both
// vendors take them as participant properties (dds.sec.*), so one process may hold
// participants of different identities.
struct SecurityOptions {
  std::string identity_ca;     // PEM: the CA that signed every participant's certificate
  std::string certificate;     // PEM: this participant's identity certificate
  std::string private_key;     // PEM: its private key
  std::string permissions_ca;  // PEM: the CA that signed governance and permissions
  std::string governance;      // S/MIME-signed governance document
  std::string permissions;     // S/MIME-signed permissions document of this participant
  // Optional, beside the six: the identity CA's certificate revocation list (PEM). Without
  // it a revoked node that kept its key is accepted until its certificate expires.
  std::string crl;

  bool enabled() const {
    return !identity_ca.empty() || !certificate.empty() || !private_key.empty() ||
           !permissions_ca.empty() || !governance.empty() || !permissions.empty();
  }
};

// Throws DdsError naming the file (and the option it is given as) when security is on and a
// file is missing, unreadable or not what it should hold (PEM certificate, PEM private key,
// S/MIME signed document): the vendors' own errors name no file.
void check_security_files(const SecurityOptions& security);

// A node's files by the names `sensornet-pki` gives them in its folder OUT/nodes/NAME
// (identity_ca.pem, cert.pem, key.pem, permissions_ca.pem, governance.p7s, permissions.p7s),
// and identity_ca.crl when the folder has one: one setting per device instead of seven.
SecurityOptions security_from_folder(const std::string& folder);

namespace detail {
// What a backend adds to "cannot create participant" when security is on: the files the
// vendor may have refused (it does not say which), and the command that tells.
// (Inline: both backends' libraries use it, and sit below the library of security.cpp.)
inline std::string security_refusal(const SecurityOptions& s) {
  if (!s.enabled()) return "";
  return ": the vendor refused the security files (certificate '" + s.certificate +
         "', permissions '" + s.permissions + "', governance '" + s.governance +
         "'): a signature, a validity period or the subject does not hold "
         "(`sensornet-pki check` names the file)";
}
}  // namespace detail

struct ParticipantOptions {
  Vendor vendor = Vendor::kFastDds;
  uint32_t domain_id = 0;
  std::string name = "sensornet";
  TransportOptions transport;
  SecurityOptions security;
};

namespace detail {

using Clock = std::chrono::steady_clock;

// Receives one converted application sample (a T* for the reader's T); it may move
// from it. Called on a vendor thread.
using SampleSink = std::function<void(void* sample, const SampleInfo& info)>;

class BackendWriter {
 public:
  virtual ~BackendWriter() = default;
  virtual void write(const void* sample) = 0;  // a const T* (a SerializedSample* for serialized)
  virtual int32_t matched_readers() const = 0;
  virtual bool wait_for_matched(int32_t count, Clock::duration timeout) = 0;
  virtual bool wait_for_acks(Clock::duration timeout) = 0;
};

class BackendReader {
 public:
  virtual ~BackendReader() = default;
  virtual int32_t matched_writers() const = 0;
  virtual bool wait_for_matched(int32_t count, Clock::duration timeout) = 0;
  virtual int32_t alive_writers() const = 0;  // writers whose liveliness holds
};

class BackendParticipant {
 public:
  virtual ~BackendParticipant() = default;
  virtual std::unique_ptr<BackendWriter> create_writer(TypeId type, std::string_view topic,
                                                       const QosSettings& qos) = 0;
  virtual std::unique_ptr<BackendReader> create_reader(TypeId type, std::string_view topic,
                                                       const QosSettings& qos, SampleSink sink) = 0;
  // Writers and readers of SerializedSample under the registered type name `type_name`
  // (e.g. "sensor_msgs::msg::dds_::LaserScan_"), keyless, with no generated code: any name
  // goes. Throws DdsError when the vendor refuses the topic (Cyclone: a name with '-').
  virtual std::unique_ptr<BackendWriter> create_serialized_writer(std::string_view type_name,
                                                                  std::string_view topic,
                                                                  const QosSettings& qos) = 0;
  virtual std::unique_ptr<BackendReader> create_serialized_reader(std::string_view type_name,
                                                                  std::string_view topic,
                                                                  const QosSettings& qos,
                                                                  SampleSink sink) = 0;
};

std::shared_ptr<BackendParticipant> make_fastdds_participant(const ParticipantOptions& options);
std::shared_ptr<BackendParticipant> make_cyclone_participant(const ParticipantOptions& options);

// A match count set from a vendor's listener thread and awaited by the application;
// shared by both backends.
class MatchCounter {
 public:
  void set(int32_t value);
  int32_t get() const;
  bool wait_for(int32_t count, Clock::duration timeout) const;

 private:
  mutable std::mutex mutex_;
  mutable std::condition_variable cv_;
  int32_t value_ = 0;
};

}  // namespace detail
}  // namespace sensornet::dds
