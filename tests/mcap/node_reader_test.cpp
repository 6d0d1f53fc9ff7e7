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

INSTANTIATE_TEST_SUITE_P(All, McapNodeReader,
                         ::testing::Values(Compression::kZstd, Compression::kLz4,
                                           Compression::kNone),
                         [](const auto& param_info) {
                           return std::string(param_info.param == Compression::kNone
                                                  ? "none"
                                                  : compression_name(param_info.param));
                         });

}  // namespace
}  // namespace sensornet::mcap
