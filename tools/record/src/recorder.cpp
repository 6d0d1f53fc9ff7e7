#include "sensornet/record/recorder.hpp"

#include <spdlog/spdlog.h>

#include <stdexcept>

#include "sensornet/dds/error.hpp"
#include "sensornet/messages/cdr.hpp"
#include "sensornet/messages/common.hpp"

namespace sensornet::record {
std::vector<recording::TopicEntry> select_topics(const std::vector<std::string>& topics,
                                                 const std::vector<std::string>& exclude) {
  for (const auto& p : topics) {
    bool any = false;
    for (const auto& t : recording::system_topics())
      any = any || recording::topic_matches(p, t.name);
    if (!any) throw std::invalid_argument("topic pattern '" + p + "' matches no sensornet topic");
  }
  std::vector<recording::TopicEntry> out;
  for (const auto& t : recording::system_topics()) {
    if (!recording::topic_matches_any(topics, t.name)) continue;
    if (!exclude.empty() && recording::topic_matches_any(exclude, t.name)) continue;
    out.push_back(t);
  }
  if (out.empty()) throw std::invalid_argument("the topic selection is empty");
  return out;
}

uint64_t log_time_of(const dds::SampleInfo& info, int64_t started_ns) {
  const int64_t received = std::max<int64_t>(0, info.reception_timestamp_ns);
  const int64_t written = info.source_timestamp_ns;
  return static_cast<uint64_t>(written >= started_ns && written <= received ? written : received);
}

Recorder::Recorder(dds::Participant& participant, RecorderOptions options)
    : participant_(participant),
      started_ns_(Time::now().nanoseconds()),
      options_(std::move(options)),
      topics_(select_topics(options_.topics, options_.exclude)),
      writer_(options_.output, options_.mcap, options_.split),
      next_flush_(std::chrono::steady_clock::now()) {
  if (options_.viz) viz_.emplace();
  std::size_t denied = 0;
  for (const recording::TopicEntry& t : topics_) {
    try {
      subscribe(t);
    } catch (const dds::DdsError& e) {
      // With DDS Security a recorder's permissions may grant some topics only (a recorder
      // role reads all; a node's own identity reads its role's): it records those, and says
      // which it may not. Without security a reader that cannot be made is a real fault.
      if (!participant_.options().security.enabled()) throw;
      spdlog::warn("not recording {}: this identity may not read it ({})", t.name, e.what());
      ++denied;
    }
  }
  if (!topics_.empty() && denied == topics_.size())
    throw std::runtime_error("this identity's permissions grant none of the " +
                             std::to_string(topics_.size()) + " topics to record");
}

void Recorder::subscribe(const recording::TopicEntry& t) {
  subscriptions_.push_back(dds::subscribe(
      participant_, t.type, t.name, dds::qos_settings(t.profile),
      {.queue_capacity = options_.queue_capacity}, [this, &t](const auto& s) {
        const auto bytes = cdr::encode(s.data);
        const auto log_time = log_time_of(s.info, started_ns_);
        const auto publish_time =
            static_cast<uint64_t>(std::max<int64_t>(0, s.info.source_timestamp_ns));
        writer_.write_payload(t.name, t.type, t.profile, bytes, log_time, publish_time);
        if (!viz_) return;
        for (const viz::VizMessage& v : viz_->on(t.name, s.data)) {
          writer_.write_foreign(v.topic, {v.schema->name, viz::kRos2MsgEncoding, v.schema->text},
                                viz::kCdrEncoding, v.bytes, log_time, publish_time);
          ++viz_messages_;
        }
      }));
}

Recorder::~Recorder() {
  try {
    close();
  } catch (const std::exception& e) {
    spdlog::error("closing the recording: {}", e.what());
  }
}

void Recorder::spin_once(std::chrono::steady_clock::duration timeout) {
  participant_.spin_once(timeout);
  const auto now = std::chrono::steady_clock::now();
  if (now >= next_flush_) {
    next_flush_ = now + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                            std::chrono::duration<double>(options_.flush_period_s));
    writer_.flush();
  }
}

void Recorder::close() {
  if (subscriptions_.empty()) return;
  participant_.spin_once(std::chrono::milliseconds(0));  // what already arrived
  dropped_at_close_ = dropped();
  subscriptions_.clear();  // no more deliveries
  writer_.close();
}

uint64_t Recorder::dropped() const {
  uint64_t n = dropped_at_close_;
  for (const auto& s : subscriptions_) n += s->dropped();
  return n;
}

int32_t Recorder::matched_writers() const {
  int32_t n = 0;
  for (const auto& s : subscriptions_) n += s->matched_writers();
  return n;
}

}  // namespace sensornet::record
