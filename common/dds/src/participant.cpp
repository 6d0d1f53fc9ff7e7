#include "sensornet/dds/participant.hpp"

#include "sensornet/dds/path_mtu.hpp"

namespace sensornet::dds {

namespace detail {

void MatchCounter::set(int32_t value) {
  {
    std::lock_guard lock(mutex_);
    value_ = value;
  }
  cv_.notify_all();
}

int32_t MatchCounter::get() const {
  std::lock_guard lock(mutex_);
  return value_;
}

bool MatchCounter::wait_for(int32_t count, Clock::duration timeout) const {
  std::unique_lock lock(mutex_);
  return cv_.wait_for(lock, timeout, [&] { return value_ >= count; });
}

}  // namespace detail

TransportOptions TransportOptions::loopback() {
  TransportOptions t;
  t.interfaces = {"127.0.0.1"};
  t.peers = {"127.0.0.1"};
  t.multicast = false;
  return t;
}

namespace {

// The backends get the datagram limit resolved: the path MTU's unless one was set.
ParticipantOptions resolved(ParticipantOptions o) {
  if (o.transport.max_message_bytes == 0)
    o.transport.max_message_bytes = udp_payload_limit(o.transport.interfaces).value_or(0);
  return o;
}

}  // namespace

Participant::Participant(const ParticipantOptions& options)
    : options_(resolved(options)), dispatcher_(std::make_shared<detail::Dispatcher>()) {
  check_security_files(options_.security);
  backend_ = options_.vendor == Vendor::kFastDds ? detail::make_fastdds_participant(options_)
                                                 : detail::make_cyclone_participant(options_);
}

Participant::~Participant() = default;

std::size_t Participant::spin_once(std::chrono::steady_clock::duration timeout) {
  return dispatcher_->spin_once(timeout);
}

void Participant::wake() { dispatcher_->wake(); }

}  // namespace sensornet::dds
