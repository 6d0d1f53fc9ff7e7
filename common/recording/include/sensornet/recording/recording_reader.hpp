#pragma once
// Reads sensornet recordings back as application messages: one or more MCAP files (a split
// recording, or a recording plus another node's outputs) merged in log-time order, each
// payload decoded with the CDR codec. No DDS: fusion_server's and robot_node's offline runs
// and the replay tool share it.

#include <cstdint>
#include <filesystem>
#include <functional>
#include <limits>
#include <memory>
#include <span>
#include <string>
#include <variant>
#include <vector>

#include "sensornet/dds/qos.hpp"
#include "sensornet/dds/type_id.hpp"
#include "sensornet/mcap/reader.hpp"
#include "sensornet/messages/messages.hpp"

namespace sensornet::recording {

using AnyMessage = std::variant<LaserScan, OccupancyGrid, Odometry, RobotPose, Trajectory,
                                SensorPoseEstimate, NodeStatus, MotionEvent, RobotGraph>;

struct RecordedChannel {
  std::string file;  // where it was first seen
  std::string topic;
  dds::TypeId type;
  dds::QosSettings qos;
};

struct RecordedMessage {
  const RecordedChannel* channel = nullptr;
  uint64_t log_time_ns = 0;
  uint64_t publish_time_ns = 0;
  const std::vector<uint8_t>* payload = nullptr;  // the CDR bytes, valid during the callback
  AnyMessage message;
};

struct PlaybackOptions {
  std::vector<std::string> topics;  // glob patterns; empty: every topic
  uint64_t start_ns = 0;            // log_time >= start
  uint64_t end_ns = std::numeric_limits<uint64_t>::max();
};

// A file that was not read whole through its summary: scanned (its footer or summary missing
// or damaged, e.g. a recorder killed mid-run) or with damaged chunks skipped.
struct DamagedFile {
  std::string file;
  std::string notice;                // mcap::Reader::notice(): why it was scanned; "" if not
  std::vector<mcap::Damage> chunks;  // skipped, in the order found
  uint64_t messages = 0;             // handed out from this file
};

// What a pass over the files saw. A payload that does not decode is skipped, counted and
// its first error kept (file, topic, log time, the codec's field and byte). Damaged chunks
// are skipped too, each file's counted in `damaged`.
struct PlaybackStats {
  uint64_t messages = 0;
  uint64_t undecodable = 0;
  uint64_t unknown_channels = 0;  // channels whose schema sensornet does not know (skipped)
  uint64_t first_log_time_ns = 0;
  uint64_t last_log_time_ns = 0;
  std::string first_error;
  uint64_t scanned_files = 0;   // read by a linear scan: footer or summary missing or damaged
  uint64_t damaged_chunks = 0;  // skipped, over all files
  std::vector<DamagedFile> damaged;
};

// One warning per damaged file, for the tools to print: "FILE: offset N: no footer (...);
// scanned (...); 1 damaged chunk skipped (offset N: Chunk: CRC mismatch ...); 1312 messages
// read". Empty when every file was read whole.
std::vector<std::string> damage_warnings(const PlaybackStats& stats);

class RecordingReader {
 public:
  // Opens every file and reads its summary (scans a file whose ending is missing or damaged);
  // throws mcap::Error naming the file when it cannot be read or is not MCAP.
  explicit RecordingReader(std::vector<std::filesystem::path> files);

  // Channels of every file that sensornet knows (by topic; the first file's QoS wins).
  const std::vector<RecordedChannel>& channels() const { return channels_; }
  uint64_t start_time_ns() const { return start_ns_; }  // earliest log_time of any file
  uint64_t end_time_ns() const { return end_ns_; }

  // Messages of all files in log-time order (ties: file order, then file position).
  // Return false from the callback to stop. The files stay open between passes (one pass at a
  // time); a damaged chunk found by an earlier pass is counted again by later ones.
  PlaybackStats play(const PlaybackOptions& options,
                     const std::function<bool(const RecordedMessage&)>& callback);

 private:
  std::vector<std::filesystem::path> files_;
  std::vector<std::unique_ptr<mcap::Reader>> readers_;  // one per file, opened once
  std::vector<RecordedChannel> channels_;
  uint64_t start_ns_ = 0;
  uint64_t end_ns_ = 0;
};

// Decodes one payload of a known type into the variant; throws cdr::DecodeError.
AnyMessage decode_message(dds::TypeId type, std::span<const uint8_t> payload);

}  // namespace sensornet::recording
