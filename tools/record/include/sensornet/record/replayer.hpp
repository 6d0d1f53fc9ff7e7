#pragma once
// sensornet-replay's work: a writer per recorded channel with the QoS the recording names,
// messages published on the recording's clock scaled by a speed factor (or as fast as the
// reliable readers acknowledge), and the latest transient-local sample per key before the
// start time published first, so late joiners get the maps and estimates the recording
// held at that moment.

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "sensornet/dds/participant.hpp"
#include "sensornet/recording/recording_reader.hpp"

namespace sensornet::record {

struct ReplayOptions {
  std::vector<std::filesystem::path> files;
  double speed = 1.0;        // 0: as fast as possible
  double max_rate = 1000.0;  // messages/s ceiling when speed is 0 (0: none)
  bool loop = false;
  double start_s = 0.0;  // from the recording's first message
  double end_s = std::numeric_limits<double>::infinity();
  std::vector<std::string> topics;           // globs; empty: all
  std::vector<std::string> exclude;          // globs taken out of the selection
  std::map<std::string, std::string> remap;  // recorded topic -> published topic
  int32_t wait_for_readers = 0;              // per topic... total readers matched first
  double wait_timeout_s = 10.0;
  double progress_s = 5.0;  // 0: silent
};

struct ReplayStats {
  uint64_t published = 0;
  uint64_t latched_at_start = 0;  // transient-local samples published before the start
  uint64_t undecodable = 0;
  uint64_t scanned_files = 0;   // of the first pass: footer or summary missing or damaged
  uint64_t damaged_chunks = 0;  // of the first pass: skipped
  uint32_t loops = 0;
  std::map<std::string, uint64_t> per_topic;  // by published topic
};

class Replayer {
 public:
  Replayer(dds::Participant& participant, ReplayOptions options);
  ~Replayer();

  // Plays until the end (every loop) or `stop`; returns what was published.
  ReplayStats run(const std::atomic<bool>& stop);
  // Waits until every reliable reader acknowledged every sample (latched topics are
  // delivered to late joiners only while these writers live).
  bool wait_for_acks(double timeout_s);

  struct Publisher {
    virtual ~Publisher() = default;
    virtual void write(const recording::AnyMessage& m) = 0;
    virtual int32_t matched_readers() const = 0;
    virtual bool wait_for_acks(double timeout_s) = 0;
    bool reliable = false;
    bool transient_local = false;
  };

 private:
  uint64_t publish_latched_before(uint64_t start_ns, const std::atomic<bool>& stop);
  bool play_once(uint64_t start_ns, uint64_t end_ns, const std::atomic<bool>& stop,
                 ReplayStats& stats);

  dds::Participant& participant_;
  ReplayOptions options_;
  recording::RecordingReader reader_;
  std::map<std::string, std::unique_ptr<Publisher>> publishers_;  // by recorded topic
  std::map<std::string, std::string> published_name_;
};

// Parses "FROM:=TO" (ROS style) or "FROM=TO"; throws std::invalid_argument naming it.
std::pair<std::string, std::string> parse_remap(const std::string& rule);

}  // namespace sensornet::record
