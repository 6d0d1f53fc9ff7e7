// SCIP 2.0 codec: known values from the protocol specification and a hand-built GD answer.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "sensornet/lidar/scip_codec.hpp"

namespace scip = sensornet::lidar::scip;

TEST(LidarScipCodec, DecodesSpecExamples) {
  // The specification's examples: "CB" (2-char) is 1234, "1Dh" (3-char) is 5432.
  EXPECT_EQ(scip::decode("CB"), 1234U);
  EXPECT_EQ(scip::decode("1Dh"), 5432U);
  EXPECT_EQ(scip::decode("00"), 0U);
  EXPECT_EQ(scip::decode("oo"), 4095U);
  EXPECT_EQ(scip::decode("ooo"), 262143U);
  // 4-char timestamp: 0x123456 = 1193046 ms.
  EXPECT_EQ(scip::decode("4SAF"), 1193046U);
}

TEST(LidarScipCodec, RejectsCharsOutsideTheScipRange) {
  EXPECT_FALSE(scip::decode("/0"));  // 0x2F, below 0x30
  EXPECT_FALSE(scip::decode("0p"));  // 0x70, above 0x6F
  EXPECT_FALSE(scip::decode(""));
  EXPECT_FALSE(scip::decode("00000"));
  EXPECT_FALSE(scip::decode_values("1Dh0C", 3));  // not a multiple of 3
}

TEST(LidarScipCodec, EncodeIsTheInverseOfDecode) {
  EXPECT_EQ(scip::encode(1234, 2), "CB");
  EXPECT_EQ(scip::encode(5432, 3), "1Dh");
  EXPECT_EQ(scip::encode(1193046, 4), "4SAF");
  for (uint32_t v : {0U, 1U, 19U, 20U, 4095U, 4096U, 5600U, 262143U}) {
    EXPECT_EQ(scip::decode(scip::encode(v, 3)), v);
  }
  const auto values = scip::decode_values("1Dh0CB000", 3);
  ASSERT_TRUE(values);
  EXPECT_EQ(*values, (std::vector<uint32_t>{5432, 1234, 0}));
}

TEST(LidarScipCodec, SumsOfKnownLines) {
  // Status lines and PP/VV lines as printed in the specification.
  EXPECT_EQ(scip::checksum("00"), 'P');
  EXPECT_EQ(scip::checksum("99"), 'b');
  EXPECT_TRUE(scip::check_line("00P"));
  EXPECT_TRUE(scip::check_line("99b"));
  EXPECT_EQ(scip::checksum("DMIN:20"), '4');
  EXPECT_EQ(scip::checksum("DMAX:5600"), '_');
  EXPECT_EQ(scip::checksum("SCAN:600"), 'e');
  EXPECT_EQ(scip::checksum("VEND:Hokuyo Automatic Co.,Ltd."), '[');
  EXPECT_FALSE(scip::check_line("00Q"));
  EXPECT_FALSE(scip::check_line(""));
  EXPECT_EQ(scip::with_checksum("99"), "99b");
}

TEST(LidarScipCodec, ParsesKeyValueFields) {
  auto f = scip::parse_field("DMIN:20;4");
  ASSERT_TRUE(f);
  EXPECT_EQ(f->first, "DMIN");
  EXPECT_EQ(f->second, "20");
  auto vend = scip::parse_field("VEND:Hokuyo Automatic Co.,Ltd.;[");
  ASSERT_TRUE(vend);
  EXPECT_EQ(vend->second, "Hokuyo Automatic Co.,Ltd.");
  EXPECT_FALSE(scip::parse_field("DMIN:20;5"));  // wrong sum
  EXPECT_FALSE(scip::parse_field("DMIN20;4"));   // no colon
  EXPECT_FALSE(scip::parse_field("DMIN:20"));    // no ';' before the sum
  // Some firmware sums the ';' too: accepted.
  const std::string with_semicolon = std::string("DMIN:20;") + scip::checksum("DMIN:20;");
  EXPECT_TRUE(scip::parse_field(with_semicolon));
}

TEST(LidarScipCodec, EncodesScanCommands) {
  scip::ScanRequest r;
  r.start_step = 44;
  r.end_step = 725;
  EXPECT_EQ(scip::continuous_command(r), "MD0044072501000\n");
  EXPECT_EQ(scip::single_command(r), "GD0044072501\n");
  r.cluster = 3;
  r.interval = 2;
  r.scans = 15;
  r.encoding = scip::Encoding::kTwoChar;
  EXPECT_EQ(scip::continuous_command(r), "MS0044072503215\n");
  EXPECT_EQ(scip::single_command(r), "GS0044072503\n");
  EXPECT_EQ(scip::value_count(r), 228U);  // ceil(682 / 3)
  r.cluster = 100;
  EXPECT_THROW(scip::continuous_command(r), std::invalid_argument);

  auto echo = scip::parse_scan_echo("MD0044072503215");
  ASSERT_TRUE(echo);
  EXPECT_EQ(echo->command, "MD");
  EXPECT_EQ(echo->request.start_step, 44);
  EXPECT_EQ(echo->request.end_step, 725);
  EXPECT_EQ(echo->request.cluster, 3);
  EXPECT_EQ(echo->request.interval, 2);
  EXPECT_EQ(echo->request.scans, 15);
  EXPECT_FALSE(scip::parse_scan_echo("MD00440725032"));
  EXPECT_FALSE(scip::parse_scan_echo("XX0044072503215"));
}

TEST(LidarScipCodec, LineSplitterHandlesCrLfAndPartialInput) {
  scip::LineSplitter s;
  s.feed("VV\r\n00");
  EXPECT_EQ(s.next_line(), "VV");
  EXPECT_FALSE(s.next_line());
  s.feed("P\n\n");
  EXPECT_EQ(s.next_line(), "00P");
  EXPECT_EQ(s.next_line(), "");
  EXPECT_FALSE(s.next_line());
  EXPECT_EQ(s.pending_bytes(), 0U);
}

// A GD answer built by hand (sums computed outside this code base): steps 44..73,
// cluster 1, timestamp 0x123456, 30 values over two data lines (64 + 26 chars).
TEST(LidarScipCodec, ParsesHandBuiltGdResponse) {
  const std::string answer =
      "GD0044007301\n"
      "00P\n"
      "4SAF>\n"
      "1Dh0CB00000C00D1GP0oo100ooo0?X00701[03?04c06G07k09O0;30<W0>;0?_0O\n"
      "AC0Bg0DK0Eo0GS0I70J[0L?0McZ\n"
      "\n";
  const std::vector<uint32_t> expected = {
      5432, 1234, 0,   19,  20,  5600, 4095, 4096, 262143, 1000, 7,    107,  207,  307,  407,
      507,  607,  707, 807, 907, 1007, 1107, 1207, 1307,   1407, 1507, 1607, 1707, 1807, 1907};

  scip::FrameSplitter frames;
  frames.expect("GD0044007301");
  frames.feed(answer);
  auto frame = frames.next();
  ASSERT_TRUE(frame);
  EXPECT_FALSE(frame->truncated);
  EXPECT_EQ(frames.take_resyncs(), 0U);
  std::string error;
  auto response = scip::parse_response(frame->lines, error);
  ASSERT_TRUE(response) << error;
  EXPECT_EQ(response->echo, "GD0044007301");
  EXPECT_EQ(response->status, "00");
  ASSERT_EQ(response->body.size(), 3U);

  scip::ScanRequest r;
  r.start_step = 44;
  r.end_step = 73;
  auto data = scip::parse_scan_body(response->body, scip::Encoding::kThreeChar,
                                    scip::value_count(r), error);
  ASSERT_TRUE(data) << error;
  EXPECT_EQ(data->timestamp_ms, 0x123456U);
  EXPECT_EQ(data->values, expected);

  // The same body builds back to the same lines.
  EXPECT_EQ(scip::build_scan_body(0x123456, expected, scip::Encoding::kThreeChar), response->body);
}

TEST(LidarScipCodec, ScanBodyErrorsAreReported) {
  std::string error;
  const std::vector<uint32_t> values(30, 1000);
  auto body = scip::build_scan_body(7, values, scip::Encoding::kThreeChar);
  ASSERT_EQ(body.size(), 3U);

  auto ok = scip::parse_scan_body(body, scip::Encoding::kThreeChar, 30, error);
  ASSERT_TRUE(ok) << error;
  EXPECT_EQ(ok->timestamp_ms, 7U);

  EXPECT_FALSE(scip::parse_scan_body(body, scip::Encoding::kThreeChar, 31, error));
  EXPECT_NE(error.find("expected 31"), std::string::npos);

  auto bad_sum = body;
  bad_sum[1].back() = static_cast<char>(bad_sum[1].back() == '0' ? '1' : '0');
  EXPECT_FALSE(scip::parse_scan_body(bad_sum, scip::Encoding::kThreeChar, 30, error));
  EXPECT_NE(error.find("sum"), std::string::npos);

  auto short_first = body;  // a short line that is not the last one
  short_first[1] = scip::with_checksum(short_first[1].substr(0, 30));
  EXPECT_FALSE(scip::parse_scan_body(short_first, scip::Encoding::kThreeChar, 0, error));

  EXPECT_FALSE(scip::parse_scan_body({}, scip::Encoding::kThreeChar, 0, error));
}

TEST(LidarScipCodec, FrameSplitterSkipsGarbageAndDetectsTruncation) {
  const std::string echo = "MD0044072501000";
  const std::vector<uint32_t> values(40, 1500);
  std::string frame = echo + "\n99b\n";
  for (const auto& l : scip::build_scan_body(100, values, scip::Encoding::kThreeChar)) {
    frame += l + "\n";
  }
  frame += "\n";

  scip::FrameSplitter s;
  s.expect(echo);
  // Garbage with and without LFs before a frame: one resync, the frame intact.
  s.feed("\x01\x7f junk\nmore junk" + frame);
  auto f = s.next();
  ASSERT_TRUE(f);
  EXPECT_FALSE(f->truncated);
  EXPECT_EQ(f->lines.front(), echo);
  EXPECT_EQ(f->lines.size(), 5U);  // echo, status, timestamp, 2 data lines
  EXPECT_EQ(s.take_resyncs(), 1U);

  // A frame cut mid-line, followed by a full frame: one truncated, then the good one.
  s.feed(frame.substr(0, frame.size() / 2) + frame);
  auto cut = s.next();
  ASSERT_TRUE(cut);
  EXPECT_TRUE(cut->truncated);
  auto good = s.next();
  ASSERT_TRUE(good);
  EXPECT_FALSE(good->truncated);
  EXPECT_EQ(good->lines, f->lines);
  EXPECT_EQ(s.take_resyncs(), 0U);
  EXPECT_FALSE(s.next());
}

TEST(LidarScipCodec, FrameSplitterDropsLongRunsWithoutLineFeed) {
  const std::string echo = "GD0044004601";
  const std::string frame = echo + "\n00P\n" + scip::with_checksum(scip::encode(5, 4)) + "\n" +
                            scip::with_checksum("1Dh0CB000") + "\n\n";
  scip::FrameSplitter s;
  s.expect(echo);
  s.feed(std::string(scip::FrameSplitter::kMaxPendingBytes + 1, 'x'));
  EXPECT_FALSE(s.next());
  s.feed(frame);
  auto f = s.next();
  ASSERT_TRUE(f);
  EXPECT_FALSE(f->truncated);
  EXPECT_EQ(s.take_resyncs(), 1U);
  std::string error;
  auto r = scip::parse_response(f->lines, error);
  ASSERT_TRUE(r) << error;
  auto data = scip::parse_scan_body(r->body, scip::Encoding::kThreeChar, 3, error);
  ASSERT_TRUE(data) << error;
  EXPECT_EQ(data->timestamp_ms, 5U);
  EXPECT_EQ(data->values, (std::vector<uint32_t>{5432, 1234, 0}));
}

TEST(LidarScipCodec, StatusLineSumIsChecked) {
  std::string error;
  const std::vector<std::string> good = {"VV", "00P"};
  const std::vector<std::string> bad = {"VV", "00Q"};
  auto r = scip::parse_response(good, error);
  ASSERT_TRUE(r) << error;
  EXPECT_EQ(r->status, "00");
  EXPECT_TRUE(r->body.empty());
  EXPECT_FALSE(scip::parse_response(bad, error));
  EXPECT_NE(error.find("status"), std::string::npos);
  EXPECT_EQ(scip::parse_status("0"), "0");  // SCIP 1.1 style, no sum
}
