#include "sensornet/mapping/map_io.hpp"
#include "sensornet/mapping/map_png.hpp"

#include <gtest/gtest.h>

#include <unistd.h>
#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <random>
#include <string>
#include <vector>

namespace sensornet::mapping {
namespace {

namespace fs = std::filesystem;

// A fresh directory per test (pid + counter + time), removed afterwards, so the ctest
// cases can run in parallel.
class MappingMapIo : public ::testing::Test {
 protected:
  void SetUp() override {
    static std::atomic<int> counter{0};
    const auto now = std::chrono::steady_clock::now().time_since_epoch().count();
    dir_ = fs::temp_directory_path() / ("sensornet_mapio_" + std::to_string(::getpid()) + "_" +
                                        std::to_string(counter++) + "_" + std::to_string(now));
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  void write(const fs::path& name, const std::string& bytes) const {
    std::ofstream out(dir_ / name, std::ios::binary);
    out << bytes;
  }
  // map_server YAML for `image` with the standard keys, plus `extra` lines.
  void write_yaml(const fs::path& name, const std::string& image,
                  const std::string& extra = "") const {
    write(name, "image: " + image +
                    "\nresolution: 0.1\norigin: [-1.0, 2.0, 0.0]\nnegate: 0\n"
                    "occupied_thresh: 0.65\nfree_thresh: 0.196\n" +
                    extra);
  }
  std::string error_of(const fs::path& yaml) const {
    try {
      (void)load_map(dir_ / yaml, &opencv_image_codec());
    } catch (const MapFileError& e) {
      return e.what();
    }
    return "<no error>";
  }
  fs::path dir_;
};

OccupancyGrid every_value_plus_random(uint32_t width, uint32_t height) {
  OccupancyGrid g;
  g.resolution = 0.05;
  g.width = width;
  g.height = height;
  g.origin = {-12.345, 6.789, 0.1};
  std::mt19937 rng(3);
  std::uniform_int_distribution<int> value(-1, 100);
  for (std::size_t i = 0; i < std::size_t{width} * height; ++i) {
    g.data.push_back(static_cast<int8_t>(i < 102 ? static_cast<int>(i) - 1 : value(rng)));
  }
  return g;
}

TEST_F(MappingMapIo, PixelCodeIsInvertibleAndKeepsMapServerLevels) {
  EXPECT_EQ(occupancy_to_pixel(0), 254);
  EXPECT_EQ(occupancy_to_pixel(100), 0);
  EXPECT_EQ(occupancy_to_pixel(-1), 205);
  EXPECT_EQ(occupancy_to_pixel(19), 206);
  EXPECT_EQ(occupancy_to_pixel(20), 203);
  for (int v = -1; v <= 100; ++v) {
    const uint8_t px = occupancy_to_pixel(static_cast<int8_t>(v));
    if (v >= 0) {
      EXPECT_NE(px, 205) << v;
    }
    EXPECT_EQ(pixel_to_occupancy(px), v) << "value " << v << " pixel " << int{px};
    // Read by a plain map_server in trinary mode, the classes are still right.
    const double p = (255.0 - px) / 255.0;
    if (v >= 0 && v <= 19) {
      EXPECT_LT(p, 0.196) << v;
    }
    if (v >= 65) {
      EXPECT_GT(p, 0.65) << v;
    }
  }
}

TEST_F(MappingMapIo, SaveLoadPgmIsIdentical) {
  const OccupancyGrid g = every_value_plus_random(37, 23);
  save_map(g, dir_ / "office.yaml");
  ASSERT_TRUE(fs::exists(dir_ / "office.pgm"));
  EXPECT_EQ(load_map(dir_ / "office.yaml"), g);
}

TEST_F(MappingMapIo, SaveLoadPngIsIdentical) {
  const OccupancyGrid g = every_value_plus_random(40, 31);
  save_map(g, dir_ / "office.yaml", {MapImageFormat::kPng, &opencv_image_codec()});
  ASSERT_TRUE(fs::exists(dir_ / "office.png"));
  EXPECT_EQ(load_map(dir_ / "office.yaml", &opencv_image_codec()), g);
}

// Without a codec (the sensor node's build): PGM only, and the error says so.
TEST_F(MappingMapIo, WithoutCodecPngIsRefusedWithTheFileNamed) {
  const OccupancyGrid g = every_value_plus_random(8, 5);
  try {
    save_map(g, dir_ / "p.yaml", {MapImageFormat::kPng});
    FAIL() << "PNG written without a codec";
  } catch (const MapFileError& e) {
    EXPECT_NE(std::string(e.what()).find("p.png"), std::string::npos) << e.what();
  }
  save_map(g, dir_ / "q.yaml", {MapImageFormat::kPng, &opencv_image_codec()});
  try {
    (void)load_map(dir_ / "q.yaml");
    FAIL() << "PNG read without a codec";
  } catch (const MapFileError& e) {
    EXPECT_NE(std::string(e.what()).find("q.png"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("binary PGM"), std::string::npos) << e.what();
  }
  EXPECT_EQ(load_map(dir_ / "q.yaml", &opencv_image_codec()), g);
}

TEST_F(MappingMapIo, SavedFilesFollowMapServerLayout) {
  OccupancyGrid g;
  g.resolution = 0.05;
  g.width = 2;
  g.height = 2;
  g.origin = {1.5, -2.25, 0.0};
  g.data = {0, 100, -1, 50};  // row y=0: free, occupied; row y=1: unknown, 50
  save_map(g, dir_ / "m.yaml");
  std::ifstream pgm(dir_ / "m.pgm", std::ios::binary);
  const std::string bytes{std::istreambuf_iterator<char>(pgm), {}};
  // top image row = highest y: (unknown 205, 50 -> 127), then (free 254, occupied 0)
  EXPECT_EQ(bytes, std::string("P5\n2 2\n255\n") + std::string("\xCD\x7F\xFE\x00", 4));
  std::ifstream yaml(dir_ / "m.yaml");
  const std::string text{std::istreambuf_iterator<char>(yaml), {}};
  EXPECT_NE(text.find("image: m.pgm\n"), std::string::npos) << text;
  EXPECT_NE(text.find("resolution: 0.05\n"), std::string::npos) << text;
  EXPECT_NE(text.find("origin: [1.5, -2.25, 0]\n"), std::string::npos) << text;
  EXPECT_NE(text.find("negate: 0\n"), std::string::npos) << text;
  EXPECT_NE(text.find("occupied_thresh: 0.65\n"), std::string::npos) << text;
  EXPECT_NE(text.find("free_thresh: 0.196\n"), std::string::npos) << text;
}

TEST_F(MappingMapIo, HandWrittenMapServerPairLoads) {
  // 3 x 2 image, top row first: top row is grid y = 1.
  //   top:    254 (free)  0 (occupied)  205 (unknown)
  //   bottom: 255 (free)  100 (p = 0.608: unknown in trinary)  10 (p = 0.96: occupied)
  write("hand.pgm",
        std::string("P5\n# made by hand\n3 2\n255\n") + std::string("\xFE\x00\xCD\xFF\x64\x0A", 6));
  write_yaml("hand.yaml", "hand.pgm");
  const OccupancyGrid g = load_map(dir_ / "hand.yaml");
  EXPECT_EQ(g.width, 3U);
  EXPECT_EQ(g.height, 2U);
  EXPECT_EQ(g.resolution, 0.1);
  EXPECT_EQ(g.origin, (Pose2D{-1.0, 2.0, 0.0}));
  EXPECT_EQ(g.data, (std::vector<int8_t>{0, -1, 100, 0, 100, -1}));
}

TEST_F(MappingMapIo, NegateAndYawAndAbsoluteImagePath) {
  write("neg.pgm", std::string("P5\n2 1\n255\n") + std::string("\xFE\x00", 2));
  write("neg.yaml", "image: " + (dir_ / "neg.pgm").string() +
                        "\nresolution: 0.05\norigin: [0.5, 0.25, 1.5707963267948966]\n"
                        "negate: 1\noccupied_thresh: 0.65\nfree_thresh: 0.196\n");
  const OccupancyGrid g = load_map(dir_ / "neg.yaml");
  EXPECT_EQ(g.data, (std::vector<int8_t>{100, 0}));  // negated: 254 is occupied, 0 free
  EXPECT_EQ(g.origin, (Pose2D{0.5, 0.25, std::numbers::pi / 2}));
}

TEST_F(MappingMapIo, ScaleAndRawModes) {
  write("s.pgm", std::string("P5\n3 1\n255\n") + std::string("\xFE\x7F\x00", 3));
  write_yaml("scale.yaml", "s.pgm", "mode: scale\n");
  // 127 -> p = 0.50196 -> round(100 * (0.50196 - 0.196) / 0.454) = round(67.39) = 67
  EXPECT_EQ(load_map(dir_ / "scale.yaml").data, (std::vector<int8_t>{0, 67, 100}));
  write_yaml("raw.yaml", "s.pgm", "mode: raw\n");
  EXPECT_EQ(load_map(dir_ / "raw.yaml").data, (std::vector<int8_t>{-1, -1, 0}));
}

TEST_F(MappingMapIo, MissingImageNamesTheFile) {
  write_yaml("m.yaml", "nowhere.pgm");
  const std::string e = error_of("m.yaml");
  EXPECT_NE(e.find("nowhere.pgm"), std::string::npos) << e;
  EXPECT_NE(e.find("missing"), std::string::npos) << e;
}

TEST_F(MappingMapIo, UnknownKeyNamesTheKeyAndFile) {
  write("a.pgm", std::string("P5\n1 1\n255\n\xFE", 12));
  write_yaml("m.yaml", "a.pgm", "resolutoin: 0.05\n");
  const std::string e = error_of("m.yaml");
  EXPECT_NE(e.find("m.yaml"), std::string::npos) << e;
  EXPECT_NE(e.find("unknown key 'resolutoin'"), std::string::npos) << e;
}

TEST_F(MappingMapIo, MissingAndBadKeys) {
  write("a.pgm", std::string("P5\n1 1\n255\n\xFE", 12));
  write("nokey.yaml",
        "image: a.pgm\nresolution: 0.1\nnegate: 0\n"
        "occupied_thresh: 0.65\nfree_thresh: 0.196\n");
  EXPECT_NE(error_of("nokey.yaml").find("missing key 'origin'"), std::string::npos)
      << error_of("nokey.yaml");
  write("badres.yaml",
        "image: a.pgm\nresolution: -0.1\norigin: [0, 0, 0]\nnegate: 0\n"
        "occupied_thresh: 0.65\nfree_thresh: 0.196\n");
  EXPECT_NE(error_of("badres.yaml").find("'resolution'"), std::string::npos)
      << error_of("badres.yaml");
  write("badorigin.yaml",
        "image: a.pgm\nresolution: 0.1\norigin: [0, zero, 0]\nnegate: 0\n"
        "occupied_thresh: 0.65\nfree_thresh: 0.196\n");
  EXPECT_NE(error_of("badorigin.yaml").find("'origin'"), std::string::npos)
      << error_of("badorigin.yaml");
  write_yaml("badmode.yaml", "a.pgm", "mode: fancy\n");
  EXPECT_NE(error_of("badmode.yaml").find("'mode'"), std::string::npos) << error_of("badmode.yaml");
  write("syntax.yaml", "image: [a.pgm\n");
  EXPECT_NE(error_of("syntax.yaml").find("syntax.yaml"), std::string::npos);
  EXPECT_NE(error_of("absent.yaml").find("absent.yaml"), std::string::npos);
}

TEST_F(MappingMapIo, TruncatedPgmNamesTheFileAndSizes) {
  write("t.pgm", std::string("P5\n4 3\n255\n") + std::string(7, '\xFE'));
  write_yaml("t.yaml", "t.pgm");
  const std::string e = error_of("t.yaml");
  EXPECT_NE(e.find("t.pgm"), std::string::npos) << e;
  EXPECT_NE(e.find("truncated"), std::string::npos) << e;
  EXPECT_NE(e.find("needs 12 bytes"), std::string::npos) << e;
  EXPECT_NE(e.find("found 7"), std::string::npos) << e;
}

TEST_F(MappingMapIo, UndecodableImageNamesTheFile) {
  write("junk.png", "not a png at all");
  write_yaml("j.yaml", "junk.png");
  const std::string e = error_of("j.yaml");
  EXPECT_NE(e.find("junk.png"), std::string::npos) << e;
}

TEST_F(MappingMapIo, SaveRejectsInconsistentGrid) {
  OccupancyGrid g = every_value_plus_random(4, 4);
  g.data.pop_back();
  EXPECT_THROW(save_map(g, dir_ / "x.yaml"), MapFileError);
  g = every_value_plus_random(4, 4);
  g.data[5] = -7;
  try {
    save_map(g, dir_ / "x.yaml");
    FAIL() << "no throw";
  } catch (const MapFileError& e) {
    EXPECT_NE(std::string(e.what()).find("(1, 1) has value -7"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace sensornet::mapping
