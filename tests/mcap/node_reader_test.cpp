// Independent reader check: our files read by @mcap/core (McapIndexedReader with CRC checks, and
// McapStreamReader) give the topics, counts, first/last log times, schema names, encodings,
// channel metadata and payloads we wrote. The packages come from deploy/install-npm-deps.sh
// (the ctest fixture mcap_npm_setup runs it); without node or the packages the tests skip.

#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "mcap_test_util.hpp"
#include "sensornet/messages/cdr.hpp"
#include "sensornet/record/recorder.hpp"
#include "sensornet/testing/fixtures.hpp"
#include "sensornet/testing/test_domain.hpp"

namespace sensornet::mcap {
namespace {

std::uint32_t fnv1a(const Bytes& data) {
  std::uint32_t h = 0x811c9dc5u;
  for (const std::uint8_t b : data) {
    h ^= b;
    h *= 0x01000193u;
  }
  return h;
}

// Runs a node script; returns its stdout, or "" (and says why) when it fails.
std::string run_node(const std::string& script, const std::vector<std::string>& args,
                     std::string& why) {
  std::string command =
      "NODE_PATH='" + std::string(SENSORNET_NPM_DIR) + "/node_modules' node '" + script + "'";
  for (const std::string& arg : args) command += " '" + arg + "'";
  command += " 2>&1";
  FILE* pipe = ::popen(command.c_str(), "r");
  if (pipe == nullptr) {
    why = "popen failed";
    return "";
  }
  std::string out;
  std::array<char, 4096> buffer{};
  std::size_t n = 0;
  while ((n = std::fread(buffer.data(), 1, buffer.size(), pipe)) > 0) out.append(buffer.data(), n);
  const int status = ::pclose(pipe);
  if (status != 0) {
    why = command + " failed (status " + std::to_string(status) + "):\n" + out;
    return "";
  }
  return out;
}

bool node_ready(std::string& why) {
  if (std::system("command -v node >/dev/null 2>&1") != 0) {
    why = "node is not installed";
    return false;
  }
  const std::filesystem::path core =
      std::filesystem::path(SENSORNET_NPM_DIR) / "node_modules" / "@mcap" / "core";
  if (!std::filesystem::exists(core)) {
    why = "@mcap/core is not installed in " + std::string(SENSORNET_NPM_DIR) +
          " (npm missing or the install failed; run deploy/install-npm-deps.sh " +
          SENSORNET_NPM_DIR + ")";
    return false;
  }
  return true;
}

class McapNodeReader : public ::testing::TestWithParam<Compression> {};

TEST_P(McapNodeReader, AgreesWithWhatWasWritten) {
  std::string why;
  if (!node_ready(why)) GTEST_SKIP() << why;
  const test::ScratchDir dir("node");
  const auto file = dir / "check.mcap";
  const test::Recording r = test::make_recording(1500, 6, /*jitter=*/true);
  WriterOptions options;
  options.compression = GetParam();
  options.chunk_size = 8 * 1024;
  options.profile = "sensornet";
  test::write_recording(file, r, options);

  struct Expect {
    std::uint64_t count = 0;
    Timestamp first = ~Timestamp{0};
    Timestamp last = 0;
    std::uint64_t bytes = 0;
    std::uint32_t hash = 0;
  };
  std::map<std::string, Expect> want;
  for (const Message& m : r.messages) {
    Expect& e = want[r.channels[m.channel_id - 1u].topic];
    ++e.count;
    e.first = std::min(e.first, m.log_time);
    e.last = std::max(e.last, m.log_time);
    e.bytes += m.data.size();
    e.hash += fnv1a(m.data);
  }

  const std::string out = run_node(SENSORNET_MCAP_JS, {file.string()}, why);
  ASSERT_FALSE(out.empty()) << why;
  const nlohmann::json got = nlohmann::json::parse(out);
  for (const char* view : {"indexed", "stream"}) {
    SCOPED_TRACE(view);
    const nlohmann::json& v = got.at(view);
    EXPECT_EQ(v.at("message_count").get<std::uint64_t>(), r.messages.size());
    ASSERT_EQ(v.at("topics").size(), want.size());
    for (const auto& [topic, e] : want) {
      SCOPED_TRACE(topic);
      const nlohmann::json& t = v.at("topics").at(topic);
      EXPECT_EQ(t.at("count").get<std::uint64_t>(), e.count);
      EXPECT_EQ(t.at("first_log_time").get<std::string>(), std::to_string(e.first));
      EXPECT_EQ(t.at("last_log_time").get<std::string>(), std::to_string(e.last));
      EXPECT_EQ(t.at("bytes").get<std::uint64_t>(), e.bytes);
      EXPECT_EQ(t.at("hash").get<std::uint32_t>(), e.hash);
      EXPECT_EQ(t.at("message_encoding").get<std::string>(), "cdr");
      const Channel* channel = nullptr;
      for (const Channel& c : r.channels) {
        if (c.topic == topic) channel = &c;
      }
      ASSERT_NE(channel, nullptr);
      EXPECT_EQ(t.at("schema").get<std::string>(), r.schemas[channel->schema_id - 1u].name);
      using StringMap = std::map<std::string, std::string>;
      EXPECT_EQ(t.at("metadata").get<StringMap>(), channel->metadata);
    }
  }
  const nlohmann::json& indexed = got.at("indexed");
  EXPECT_TRUE(indexed.at("in_log_time_order").get<bool>());
  EXPECT_EQ(indexed.at("profile").get<std::string>(), "sensornet");
  const Reader ours(file);
  EXPECT_EQ(indexed.at("chunk_count").get<std::size_t>(), ours.chunk_indexes().size());
  const nlohmann::json& st = indexed.at("statistics");
  EXPECT_EQ(st.at("message_count").get<std::string>(), std::to_string(r.messages.size()));
  EXPECT_EQ(st.at("channel_count").get<std::uint32_t>(), r.channels.size());
  EXPECT_EQ(st.at("schema_count").get<std::uint32_t>(), r.schemas.size());
  EXPECT_EQ(st.at("message_start_time").get<std::string>(),
            std::to_string(ours.statistics().message_start_time));
  EXPECT_EQ(st.at("message_end_time").get<std::string>(),
            std::to_string(ours.statistics().message_end_time));
  EXPECT_TRUE(got.at("stream").at("done").get<bool>());
  EXPECT_EQ(got.at("stream").at("records").at("Footer").get<int>(), 1);
  EXPECT_EQ(got.at("stream").at("records").at("DataEnd").get<int>(), 1);
}

// The reverse direction: files written by @mcap/core's McapWriter, read by ours.
class McapNodeWriter : public ::testing::TestWithParam<std::string> {};

TEST_P(McapNodeWriter, OurReaderReadsItsFiles) {
  std::string why;
  if (!node_ready(why)) GTEST_SKIP() << why;
  const test::ScratchDir dir("nodew");
  const auto file = dir / "foreign.mcap";
  run_node(SENSORNET_MCAP_WRITE_JS, {file.string(), GetParam()}, why);
  ASSERT_TRUE(why.empty()) << why;

  // What write_mcap.cjs writes (see its header).
  std::vector<Message> want;
  for (std::uint32_t i = 0; i < 600; ++i) {
    Message m;
    m.sequence = i;
    m.log_time = 1'000'000'000ull + i * 1'000'000ull - (i % 10 == 0 ? 5'000'000ull : 0ull);
    m.publish_time = m.log_time - 7;
    for (std::uint32_t k = 0; k < 4 + i % 50; ++k) {
      m.data.push_back(static_cast<std::uint8_t>((31 * i + k) & 0xffu));
    }
    want.push_back(m);
  }
  Reader reader(file);
  ASSERT_EQ(reader.channels().size(), 3u);
  ASSERT_EQ(reader.schemas().size(), 3u);
  EXPECT_EQ(reader.statistics().message_count, 600u);
  for (const auto& [id, channel] : reader.channels()) {
    const char letter = channel.topic.back();
    EXPECT_EQ(reader.schemas().at(channel.schema_id).name,
              std::string("foreign::") + static_cast<char>(letter - 'a' + 'A'));
    EXPECT_EQ(channel.metadata.at("index"), std::to_string(letter - 'a'));
  }
  const auto got = reader.read_messages();
  const auto sorted = test::time_ordered(want);
  ASSERT_EQ(got.size(), sorted.size());
  for (std::size_t i = 0; i < got.size(); ++i) {
    EXPECT_EQ(got[i].sequence, sorted[i].sequence) << i;
    EXPECT_EQ(got[i].log_time, sorted[i].log_time) << i;
    EXPECT_EQ(got[i].publish_time, sorted[i].publish_time) << i;
    EXPECT_EQ(got[i].data, sorted[i].data) << i;
    EXPECT_EQ(reader.channels().at(got[i].channel_id).topic,
              std::string("foreign/") + "abc"[sorted[i].sequence % 3])
        << i;
  }
  std::size_t n = 0;
  const RecoverResult rec = recover(file, [&](const Message&) { ++n; });
  EXPECT_TRUE(rec.complete) << rec.error;
  EXPECT_EQ(n, 600u);
}

INSTANTIATE_TEST_SUITE_P(All, McapNodeWriter, ::testing::Values("zstd", "none", "unchunked"));

INSTANTIATE_TEST_SUITE_P(All, McapNodeReader, test::kCompressions, test::compression_case);

// What sensornet-record wrote from live DDS traffic (Fast DDS publisher, Cyclone recorder),
// as @mcap/core reads it: the topics, counts, first/last log times and payloads recorded.
TEST(McapNodeReaderRecording, AgreesWithWhatTheRecorderRecorded) {
  std::string why;
  if (!node_ready(why)) GTEST_SKIP() << why;
  const test::ScratchDir dir("node-recording");
  const testing::DomainLease domain;
  auto on = [&](dds::Vendor v) {
    dds::ParticipantOptions o = testing::loopback_options(v, domain.id());
    return o;
  };
  std::map<std::string, std::uint32_t> hashes;  // of the samples published, by topic
  std::map<std::string, std::uint64_t> published;
  {
    dds::Participant pub(on(dds::Vendor::kFastDds));
    dds::Participant rec(on(dds::Vendor::kCycloneDds));
    record::RecorderOptions ro;
    ro.output = dir / "recorded.mcap";
    ro.topics = {"sensornet/robot/odom", "sensornet/sensor/*"};
    ro.exclude = {"*/scan"};
    ro.mcap.chunk_size = 16 * 1024;
    record::Recorder recorder(rec, ro);
    auto odometry = pub.create_writer(topics::kRobotOdometry);
    auto maps = pub.create_writer(topics::kSensorMap);
    auto motion = pub.create_writer(topics::kSensorMotion);
    ASSERT_TRUE(odometry.wait_for_matched(1, std::chrono::seconds(20)));
    ASSERT_TRUE(maps.wait_for_matched(1, std::chrono::seconds(20)));
    ASSERT_TRUE(motion.wait_for_matched(1, std::chrono::seconds(20)));
    // Matched on the writers' side is not discovered on the reader's: a volatile sample sent
    // before the recorder knows its writer is lost to it.
    const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(20);
    while (recorder.matched_writers() < 3 && std::chrono::steady_clock::now() < until)
      recorder.spin_once(std::chrono::milliseconds(20));
    ASSERT_EQ(recorder.matched_writers(), 3);
    for (int i = 0; i < 40; ++i) {
      auto o = testing::make_fixture<Odometry>("robot");
      o.pose.pose.x = i;
      odometry.write(o);
      hashes["sensornet/robot/odom"] += fnv1a(cdr::encode(o));
      ++published["sensornet/robot/odom"];
      if (i % 10 == 0) {
        auto m = testing::make_fixture<OccupancyGrid>("s" + std::to_string(i),
                                                      {.grid_width = 120, .grid_height = 90});
        maps.write(m);
        hashes["sensornet/sensor/local_map"] += fnv1a(cdr::encode(m));
        ++published["sensornet/sensor/local_map"];
        auto e = testing::make_fixture<MotionEvent>("s" + std::to_string(i));
        motion.write(e);
        hashes["sensornet/sensor/motion"] += fnv1a(cdr::encode(e));
        ++published["sensornet/sensor/motion"];
      }
    }
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
    while (recorder.messages() < 48 && std::chrono::steady_clock::now() < deadline)
      recorder.spin_once(std::chrono::milliseconds(50));
    ASSERT_EQ(recorder.messages(), 48U);
    recorder.close();
  }
  const Reader ours(dir / "recorded.mcap");
  std::map<std::string, std::pair<Timestamp, Timestamp>> span;
  for (const Message& m : Reader(dir / "recorded.mcap").read_messages()) {
    auto& s =
        span.try_emplace(ours.channels().at(m.channel_id).topic, ~Timestamp{0}, 0).first->second;
    s.first = std::min(s.first, m.log_time);
    s.second = std::max(s.second, m.log_time);
  }
  const std::string out = run_node(SENSORNET_MCAP_JS, {(dir / "recorded.mcap").string()}, why);
  ASSERT_FALSE(out.empty()) << why;
  const nlohmann::json got = nlohmann::json::parse(out);
  for (const char* view : {"indexed", "stream"}) {
    SCOPED_TRACE(view);
    const nlohmann::json& v = got.at(view);
    ASSERT_EQ(v.at("topics").size(), published.size());
    for (const auto& [topic, count] : published) {
      SCOPED_TRACE(topic);
      const nlohmann::json& t = v.at("topics").at(topic);
      EXPECT_EQ(t.at("count").get<std::uint64_t>(), count);
      EXPECT_EQ(t.at("hash").get<std::uint32_t>(), hashes.at(topic));
      EXPECT_EQ(t.at("message_encoding").get<std::string>(), "cdr");
      EXPECT_EQ(t.at("first_log_time").get<std::string>(), std::to_string(span.at(topic).first));
      EXPECT_EQ(t.at("last_log_time").get<std::string>(), std::to_string(span.at(topic).second));
      EXPECT_EQ(t.at("metadata").at("reliability").get<std::string>(), "reliable");
    }
  }
}

}  // namespace
}  // namespace sensornet::mcap
