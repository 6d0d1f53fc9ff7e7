#include "sensornet/testing/exchange.hpp"

#include <poll.h>
#include <unistd.h>

#include <map>
#include <set>
#include <tuple>

namespace sensornet::testing {
namespace {

using namespace std::chrono_literals;

// One topic per type, so that every type travels with the QoS it has in the system.
constexpr auto kTopics =
    std::make_tuple(topics::kSensorScan, topics::kSensorMap, topics::kRobotOdometry,
                    topics::kRobotPose, topics::kRobotTrajectory, topics::kSensorPose,
                    topics::kStatus, topics::kSensorMotion, topics::kRobotGraph);

template <class T>
std::string key_of(const T& s) {
  if constexpr (requires { s.sensor_id; })
    return s.sensor_id;
  else if constexpr (requires { s.map_id; })
    return s.map_id;
  else if constexpr (requires { s.robot_id; })
    return s.robot_id;
  else
    return s.node_id;
}

bool readable(int fd, std::chrono::milliseconds timeout) {
  pollfd p{fd, POLLIN, 0};
  return ::poll(&p, 1, static_cast<int>(timeout.count())) > 0;
}

}  // namespace

std::string run_writer(dds::Participant& participant, const ExchangeOptions& options, int done_fd,
                       std::string* done_line) {
  auto writers = std::apply(
      [&](const auto&... topic) { return std::make_tuple(participant.create_writer(topic)...); },
      kTopics);
  const auto deadline = std::chrono::steady_clock::now() + options.timeout;

  // Volatile samples can be lost while discovery is one-sided (the writer matched the
  // reader, not yet the other way round), reliable or not; so they are repeated.
  auto publish = [&](bool volatile_only) {
    [&]<std::size_t... I>(std::index_sequence<I...>) {
      (
          [&] {
            const auto& topic = std::get<I>(kTopics);
            using T = typename std::remove_cvref_t<decltype(topic)>::Type;
            if (volatile_only && dds::qos_settings(topic.qos).transient_local) return;
            for (const auto& key : options.keys) {
              std::get<I>(writers).write(make_fixture<T>(key, options.fixture));
            }
          }(),
          ...);
    }
    (std::make_index_sequence<std::tuple_size_v<decltype(kTopics)>>{});
  };

  bool matched = std::apply(
      [&](auto&... w) { return (w.wait_for_matched(1, options.timeout) && ...); }, writers);
  if (!matched) return "writer: no reader matched every topic";
  publish(false);
  while (!readable(done_fd, 100ms)) {
    if (std::chrono::steady_clock::now() > deadline) return "writer: no done signal";
    publish(true);
  }
  std::string line;
  char c = 0;
  while (::read(done_fd, &c, 1) == 1 && c != '\n') line.push_back(c);
  if (done_line != nullptr) *done_line = line;
  return "";
}

std::string run_reader(dds::Participant& participant, const ExchangeOptions& options,
                       int report_fd) {
  std::set<std::pair<std::string_view, std::string>> missing;
  std::string failure;
  auto readers = std::apply(
      [&](const auto&... topic) { return std::make_tuple(participant.create_reader(topic)...); },
      kTopics);
  [&]<std::size_t... I>(std::index_sequence<I...>) {
    (
        [&] {
          using T = typename std::remove_cvref_t<decltype(std::get<I>(kTopics))>::Type;
          for (const auto& key : options.keys) missing.emplace(dds::TypeTraits<T>::kName, key);
          std::get<I>(readers).on_sample([&](const dds::Sample<T>& s) {
            const std::string key = key_of(s.data);
            if (s.data == make_fixture<T>(key, options.fixture)) {
              missing.erase({dds::TypeTraits<T>::kName, key});
            } else if (failure.empty()) {
              failure = std::string(dds::TypeTraits<T>::kName) + " '" + key +
                        "' differs from what was sent";
            }
          });
        }(),
        ...);
  }
  (std::make_index_sequence<std::tuple_size_v<decltype(kTopics)>>{});

  const auto deadline = std::chrono::steady_clock::now() + options.timeout;
  while (!missing.empty() && failure.empty() && std::chrono::steady_clock::now() < deadline) {
    participant.spin_once(100ms);
  }
  std::string result = "ok";
  if (!failure.empty()) {
    result = "fail: " + failure;
  } else if (!missing.empty()) {
    const auto& [type, key] = *missing.begin();
    result = "fail: " + std::to_string(missing.size()) +
             " samples never arrived (first: " + std::string(type) + " '" + key + "')";
  }
  if (report_fd >= 0) {
    const std::string line = result + "\n";
    (void)::write(report_fd, line.data(), line.size());
  }
  return result;
}

}  // namespace sensornet::testing
