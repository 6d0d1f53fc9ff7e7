#pragma once
// sensornet-record's work: a reader per selected topic, each sample re-encoded (the codec
// reproduces the wire bytes exactly, tests/dds/cdr_test.cpp) into a recording::RecordingWriter with
// the writer's source time as publish time and, as log time, log_time_of below.

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "sensornet/dds/participant.hpp"
#include "sensornet/recording/recording_format.hpp"
#include "sensornet/recording/recording_writer.hpp"
#include "sensornet/viz/viz_converter.hpp"

namespace sensornet::record {

struct RecorderOptions {
  std::filesystem::path output = "sensornet.mcap";
  std::vector<std::string> topics;   // globs; empty: every system topic
  std::vector<std::string> exclude;  // globs taken out of the selection
  mcap::WriterOptions mcap;
  mcap::SplitOptions split;
  std::size_t queue_capacity = 8192;  // samples held per topic between spins
  double flush_period_s = 2.0;        // a killed recorder loses at most this much
  // Also the ROS 2 / Foxglove visualisation channels (docs/foxglove.md), each message at its
  // raw message's log time.
  bool viz = false;
};

// The system topics `topics` and `exclude` select; throws std::invalid_argument naming a
// pattern that selects nothing (a typo would otherwise record an empty file).
std::vector<recording::TopicEntry> select_topics(const std::vector<std::string>& topics,
                                                 const std::vector<std::string>& exclude);

// A sample's log time: the writer's source time when it lies between the recorder's start
// and the sample's reception, else the reception time. Reception order alone puts causes
// after effects whenever a reader discovers a writer late and gets its transient-local
// history then: odometry arrived a second after the poses robot_node had computed from it,
// and replays and Foxglove saw them in that order. One clock (one host, or synchronised
// hosts) makes source times the order things happened in. A source time before the start
// (a latched map from long ago, a device whose clock is off) or after the reception (a
// clock ahead) says nothing about order here, so reception stands for it.
uint64_t log_time_of(const dds::SampleInfo& info, int64_t started_ns);

class Recorder {
 public:
  Recorder(dds::Participant& participant, RecorderOptions options);
  ~Recorder();

  // Runs the readers' callbacks (writes what arrived); flushes now and then.
  void spin_once(std::chrono::steady_clock::duration timeout);
  void close();

  const std::vector<recording::TopicEntry>& topics() const { return topics_; }
  uint64_t messages() const { return writer_.messages() - viz_messages_; }  // raw ones
  uint64_t viz_messages() const { return viz_messages_; }
  const std::map<std::string, uint64_t>& counts() const { return writer_.counts(); }
  uint64_t dropped() const;  // samples the queues lost because writing fell behind
  int32_t matched_writers() const;
  const std::vector<std::filesystem::path>& files() const { return writer_.files(); }

 private:
  void subscribe(const recording::TopicEntry& t);

  dds::Participant& participant_;
  int64_t started_ns_;  // the recorder's clock when it started (log_time_of)
  RecorderOptions options_;
  std::vector<recording::TopicEntry> topics_;
  recording::RecordingWriter writer_;
  std::optional<viz::VizConverter> viz_;
  uint64_t viz_messages_ = 0;
  std::vector<std::unique_ptr<dds::AnyReader>> subscriptions_;
  std::chrono::steady_clock::time_point next_flush_;
  uint64_t dropped_at_close_ = 0;
};

}  // namespace sensornet::record
