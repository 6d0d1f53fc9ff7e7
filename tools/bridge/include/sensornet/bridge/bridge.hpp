#pragma once
// sensornet-bridge's work: a reader of every sensornet topic on the DDS domain, each sample
// served to Foxglove clients (foxglove_server.hpp) on its raw channel (the sensornet topic,
// OMG IDL schema, CDR) and on the visualisation channels made from it (docs/foxglove.md:
// ROS 2 types the 3D panel draws). Channels are advertised as they first carry something.
// Latched: the raw channels of transient-local topics (one message per instance: a map per
// sensor, a status per node), and every visualisation channel but the scans, so that a
// client that connects late sees the maps, the transforms and every sensor at once.

#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "sensornet/bridge/foxglove_server.hpp"
#include "sensornet/dds/participant.hpp"
#include "sensornet/viz/viz_converter.hpp"

namespace sensornet::bridge {

class Bridge {
 public:
  Bridge(dds::Participant& participant, FoxgloveServer& server);
  ~Bridge();

  // Runs the readers' callbacks (serves what arrived).
  void spin_once(std::chrono::steady_clock::duration timeout);
  uint64_t samples() const { return samples_; }
  uint64_t dropped() const;  // samples the DDS queues lost because serving fell behind

 private:
  template <class T>
  void on_sample(const std::string& topic, bool latched, const T& message, uint64_t time_ns);
  // The channel of `topic`, added (with `info()`: schema texts are built once) the first time.
  uint32_t channel(const std::string& topic, const std::function<ChannelInfo()>& info);

  dds::Participant& participant_;
  FoxgloveServer& server_;
  viz::VizConverter viz_;
  std::map<std::string, uint32_t> channels_;  // by topic
  std::vector<std::unique_ptr<dds::AnyReader>> subscriptions_;
  uint64_t samples_ = 0;
};

}  // namespace sensornet::bridge
