#include "sensor_node.hpp"

#include <spdlog/spdlog.h>

#include "sensornet/app/dds_cli.hpp"
#include "sensornet/app/durations.hpp"
#include "sensornet/validation/message_checks.hpp"
#include "sensornet/version.hpp"

namespace sensornet::sensor_node {
namespace {

using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

}  // namespace

LocalMapperOptions mapper_options(const SensorNodeOptions& o) {
  LocalMapperOptions m;
  m.sensor_id = o.node_id;
  m.resolution = o.map.resolution;
  m.size = o.map.size;
  m.mounting = o.mounting;
  m.insert.range_cutoff = o.map.range_cutoff;
  m.insert.no_return_clear_range = o.map.no_return_clear;
  m.motion_enabled = o.motion.enabled;
  m.motion_warmup_scans = o.motion.warmup_scans;
  m.motion.free_probability = o.motion.free_probability;
  m.motion.min_points = o.motion.min_points;
  m.motion.range_cutoff = o.map.range_cutoff;
  return m;
}

SensorNode::SensorNode(const SensorNodeOptions& options, std::unique_ptr<lidar::LidarSource> source)
    : options_(options),
      source_(std::move(source)),
      mapper_(mapper_options(options)),
      participant_(app::participant_options(options.dds, "sensor_node/" + options.node_id)),
      scan_writer_(participant_.create_writer(topics::kSensorScan)),
      map_writer_(participant_.create_writer(topics::kSensorMap)),
      motion_writer_(participant_.create_writer(topics::kSensorMotion)),
      status_writer_(participant_.create_writer(topics::kStatus)),
      started_(Clock::now()),
      last_scan_(started_) {}

void SensorNode::publish_map(const Time& stamp) {
  map_writer_.write(mapper_.map_message(stamp));
  mapper_.mark_published();
  ++maps_published_;
}

void SensorNode::publish_status(const Time& stamp) {
  const lidar::LidarStats ls = source_->stats();
  NodeStatus s;
  s.header.stamp = stamp;
  s.node_id = options_.node_id;
  s.role = "sensor";
  s.version = kVersion;
  s.vendor = std::string(dds::to_string(participant_.vendor()));
  s.uptime_s = std::chrono::duration<double>(Clock::now() - started_).count();
  const bool silent = Clock::now() - last_scan_ > 5s;
  s.health = silent ? HealthLevel::kError
                    : (ls.last_error.empty() ? HealthLevel::kOk : HealthLevel::kWarn);
  s.counters = {{"scans", mapper_.scans()},
                {"maps_published", maps_published_},
                {"motion_events", mapper_.motion_events()},
                {"invalid_beams", invalid_beams_},
                {"no_return_beams", no_return_beams_},
                {"bad_frames", ls.bad_frames},
                {"resyncs", ls.resyncs},
                {"reopens", ls.reopens},
                {"timeouts", ls.timeouts}};
  rejections_.append_counters(s.counters);
  s.last_error = silent ? "no scan for over 5 s"
                        : (ls.last_error.empty() ? rejections_.last() : ls.last_error);
  if (!silent && s.health == HealthLevel::kOk && rejections_.total() > 0)
    s.health = HealthLevel::kWarn;
  status_writer_.write(s);
}

void SensorNode::run(const std::atomic<bool>& stop) {
  const auto map_period = app::period(options_.publish.map_rate_hz);
  const auto status_period = app::period(options_.publish.status_rate_hz);
  auto next_map = Clock::now() + map_period;
  auto next_status = Clock::now();
  spdlog::info("{}: running on {} domain {}", options_.node_id,
               dds::to_string(participant_.vendor()), options_.dds.domain);
  while (!stop.load()) {
    if (auto scan = source_->next(200ms)) {
      last_scan_ = Clock::now();
      scan->sensor_id = options_.node_id;
      // The device's own errors become "no reading"; a scan malformed beyond that (angles,
      // beam count, timing) is neither mapped nor sent.
      validation::mark_invalid_beams(*scan);
      if (auto bad = validation::check_scan(*scan, options_.input)) {
        rejections_.record("scan", "the lidar", *bad);
      } else {
        const ScanResult r = mapper_.process(*scan);
        invalid_beams_ += r.insert.invalid_beams;
        no_return_beams_ += r.insert.no_return_beams;
        scan_writer_.write(*scan);
        if (r.motion) {
          spdlog::debug("{}: motion, {} points around ({:.2f}, {:.2f})", options_.node_id,
                        r.motion->point_count, r.motion->centroid.x, r.motion->centroid.y);
          motion_writer_.write(*r.motion);
        }
      }
    } else if (source_->finished()) {
      spdlog::info("{}: source exhausted after {} scans", options_.node_id, mapper_.scans());
      break;
    }
    const auto now = Clock::now();
    if (now >= next_map) {
      next_map = now + map_period;
      // The first map goes out at once; later ones only when enough of it changed.
      if (maps_published_ == 0 ||
          mapper_.changed_fraction() >= options_.publish.map_change_fraction) {
        publish_map(Time::now());
      }
    }
    if (now >= next_status) {
      next_status = now + status_period;
      publish_status(Time::now());
    }
  }
  publish_map(Time::now());
  publish_status(Time::now());
  if (!map_writer_.wait_for_acks(2s)) {
    spdlog::warn("{}: final map not acknowledged by every reader", options_.node_id);
  }
  spdlog::info("{}: stopped after {} scans, {} maps published", options_.node_id, mapper_.scans(),
               maps_published_);
}

}  // namespace sensornet::sensor_node
