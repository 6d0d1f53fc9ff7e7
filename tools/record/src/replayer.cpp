#include "sensornet/record/replayer.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <thread>

#include "sensornet/recording/recording_format.hpp"

namespace sensornet::record {
namespace {

using Clock = std::chrono::steady_clock;

template <class T>
struct TypedPublisher final : Replayer::Publisher {
  explicit TypedPublisher(dds::Writer<T> w) : writer(std::move(w)) {}
  void write(const recording::AnyMessage& m) override { writer.write(std::get<T>(m)); }
  int32_t matched_readers() const override { return writer.matched_readers(); }
  bool wait_for_acks(double timeout_s) override {
    return writer.wait_for_acks(
        std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(timeout_s)));
  }
  dds::Writer<T> writer;
};

// The instance key of each type (the IDL's @key member).
std::string key_of(const recording::AnyMessage& m) {
  return std::visit(
      [](const auto& v) -> std::string {
        using T = std::decay_t<decltype(v)>;
        if constexpr (std::is_same_v<T, OccupancyGrid>) {
          return v.map_id;
        } else if constexpr (std::is_same_v<T, NodeStatus>) {
          return v.node_id;
        } else if constexpr (requires { v.sensor_id; }) {
          return v.sensor_id;
        } else {
          return v.robot_id;
        }
      },
      m);
}

// The recorded QoS, raised to what this version's readers of a system topic ask for: DDS
// matches a writer only if it offers at least that, and a recording made before a topic
// became reliable or transient local (robot/odom, robot/scan) must still reach them.
dds::QosSettings offered_qos(const recording::RecordedChannel& ch) {
  dds::QosSettings q = ch.qos;
  if (const recording::TopicEntry* t = recording::find_system_topic(ch.topic)) {
    const dds::QosSettings now = dds::qos_settings(t->profile);
    q.reliable = q.reliable || now.reliable;
    q.transient_local = q.transient_local || now.transient_local;
    q.depth = std::max(q.depth, now.depth);
    if (now.liveliness_lease_s > 0.0)
      q.liveliness_lease_s = q.liveliness_lease_s > 0.0
                                 ? std::min(q.liveliness_lease_s, now.liveliness_lease_s)
                                 : now.liveliness_lease_s;
  }
  return q;
}

uint64_t to_ns(double s) {
  if (!std::isfinite(s)) return std::numeric_limits<uint64_t>::max();
  return static_cast<uint64_t>(std::max(0.0, s) * 1e9);
}

}  // namespace

std::pair<std::string, std::string> parse_remap(const std::string& rule) {
  auto sep = rule.find(":=");
  std::size_t width = 2;
  if (sep == std::string::npos) {
    sep = rule.find('=');
    width = 1;
  }
  if (sep == std::string::npos || sep == 0 || sep + width >= rule.size())
    throw std::invalid_argument("remap '" + rule + "' is not FROM:=TO");
  return {rule.substr(0, sep), rule.substr(sep + width)};
}

Replayer::Replayer(dds::Participant& participant, ReplayOptions options)
    : participant_(participant), options_(std::move(options)), reader_(options_.files) {
  if (options_.speed < 0.0 || !std::isfinite(options_.speed))
    throw std::invalid_argument("speed must be >= 0 (0: as fast as possible)");
  if (!(options_.start_s >= 0.0) || !(options_.end_s > options_.start_s))
    throw std::invalid_argument("need 0 <= start < end");
  for (const auto& [from, to] : options_.remap) {
    bool found = false;
    for (const auto& ch : reader_.channels()) found = found || ch.topic == from;
    if (!found) throw std::invalid_argument("remap: the recording has no topic '" + from + "'");
  }
  for (const recording::RecordedChannel& ch : reader_.channels()) {
    if (!recording::topic_matches_any(options_.topics, ch.topic)) continue;
    if (!options_.exclude.empty() && recording::topic_matches_any(options_.exclude, ch.topic))
      continue;
    const auto r = options_.remap.find(ch.topic);
    const std::string name = r == options_.remap.end() ? ch.topic : r->second;
    const dds::QosSettings qos = offered_qos(ch);
    auto pub = dds::visit_type(ch.type, [&]<class T>() {
      return std::unique_ptr<Publisher>(
          std::make_unique<TypedPublisher<T>>(participant_.create_writer<T>(name, qos)));
    });
    pub->reliable = qos.reliable;
    // Latched state only: a stream kept for late readers (odometry) is not a latest value.
    pub->transient_local = qos.transient_local && qos.depth == 1;
    published_name_[ch.topic] = name;
    publishers_[ch.topic] = std::move(pub);
  }
  if (publishers_.empty()) throw std::invalid_argument("no recorded topic matches the filter");
}

Replayer::~Replayer() = default;

bool Replayer::wait_for_acks(double timeout_s) {
  bool all = true;
  for (auto& [topic, p] : publishers_)
    if (p->reliable) all = p->wait_for_acks(timeout_s) && all;
  return all;
}

uint64_t Replayer::publish_latched_before(uint64_t start_ns, const std::atomic<bool>& stop) {
  if (start_ns <= reader_.start_time_ns()) return 0;
  std::vector<std::string> latched;
  for (const auto& [topic, p] : publishers_)
    if (p->transient_local) latched.push_back(topic);
  if (latched.empty()) return 0;
  // The newest sample per (topic, key) before the start: what a transient-local reader
  // joining at that moment would have been given.
  std::map<std::pair<std::string, std::string>, recording::AnyMessage> last;
  reader_.play({.topics = latched, .start_ns = 0, .end_ns = start_ns - 1},
               [&](const recording::RecordedMessage& m) {
                 last.insert_or_assign({m.channel->topic, key_of(m.message)}, m.message);
                 return !stop.load();
               });
  for (const auto& [k, m] : last) publishers_.at(k.first)->write(m);
  return last.size();
}

bool Replayer::play_once(uint64_t start_ns, uint64_t end_ns, const std::atomic<bool>& stop,
                         ReplayStats& stats) {
  std::vector<std::string> topics;
  for (const auto& [topic, p] : publishers_) topics.push_back(topic);
  const auto wall0 = Clock::now();
  uint64_t first_log = 0;
  bool have_first = false;
  auto next_progress = wall0 + std::chrono::duration_cast<Clock::duration>(
                                   std::chrono::duration<double>(options_.progress_s));
  const double span_s = static_cast<double>(std::min(end_ns, reader_.end_time_ns()) -
                                            std::max(start_ns, reader_.start_time_ns())) *
                        1e-9;
  const auto played = reader_.play(
      {.topics = topics, .start_ns = start_ns, .end_ns = end_ns},
      [&](const recording::RecordedMessage& m) {
        if (stop.load()) return false;
        if (!have_first) {
          first_log = m.log_time_ns;
          have_first = true;
        }
        const double t = static_cast<double>(m.log_time_ns - first_log) * 1e-9;
        if (options_.speed > 0.0) {
          std::this_thread::sleep_until(wall0 +
                                        std::chrono::duration_cast<Clock::duration>(
                                            std::chrono::duration<double>(t / options_.speed)));
        } else if (options_.max_rate > 0.0) {
          // As fast as possible, yet no faster than readers take samples in: a burst of
          // best-effort samples overwrites itself in a reader's keep-last history (on
          // loopback, 5 000 scans/s lost some; 1 000/s none).
          std::this_thread::sleep_until(
              wall0 + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(
                          static_cast<double>(stats.published) / options_.max_rate)));
        }
        Publisher& p = *publishers_.at(m.channel->topic);
        p.write(m.message);
        ++stats.published;
        ++stats.per_topic[published_name_.at(m.channel->topic)];
        if (options_.progress_s > 0.0 && Clock::now() >= next_progress) {
          next_progress = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                             std::chrono::duration<double>(options_.progress_s));
          std::fprintf(stderr, "replay: %7.1f / %.1f s of the recording, %llu messages\n", t,
                       span_s, static_cast<unsigned long long>(stats.published));
        }
        return true;
      });
  stats.undecodable += played.undecodable;
  if (played.undecodable > 0)
    spdlog::warn("skipped {} undecodable messages; first: {}", played.undecodable,
                 played.first_error);
  if (stats.loops == 0) {  // once, not every loop
    stats.scanned_files = played.scanned_files;
    stats.damaged_chunks = played.damaged_chunks;
    for (const std::string& line : recording::damage_warnings(played)) spdlog::warn("{}", line);
  }
  return !stop.load();
}

ReplayStats Replayer::run(const std::atomic<bool>& stop) {
  ReplayStats stats;
  const uint64_t base = reader_.start_time_ns();
  const uint64_t start_ns = base + to_ns(options_.start_s);
  const uint64_t end_rel = to_ns(options_.end_s);
  const uint64_t end_ns =
      end_rel == std::numeric_limits<uint64_t>::max() ? end_rel : base + end_rel;
  if (options_.wait_for_readers > 0) {
    const auto deadline =
        Clock::now() + std::chrono::duration_cast<Clock::duration>(
                           std::chrono::duration<double>(options_.wait_timeout_s));
    auto matched = [&] {
      int32_t n = 0;
      for (const auto& [t, p] : publishers_) n += p->matched_readers();
      return n;
    };
    while (matched() < options_.wait_for_readers && Clock::now() < deadline && !stop.load())
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    if (matched() < options_.wait_for_readers)
      spdlog::warn("only {} of {} readers matched after {} s; replaying anyway", matched(),
                   options_.wait_for_readers, options_.wait_timeout_s);
  }
  do {
    stats.latched_at_start += publish_latched_before(start_ns, stop);
    if (!play_once(start_ns, end_ns, stop, stats)) break;
    ++stats.loops;
  } while (options_.loop && !stop.load());
  return stats;
}

}  // namespace sensornet::record
