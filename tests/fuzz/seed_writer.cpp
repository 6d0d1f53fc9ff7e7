// Writes the seed inputs of every fuzz target into OUT/<name>/seed-*: valid inputs made by the
// project's own writers (cdr::encode, mcap::Writer, save_map, the SCIP body builder), the first
// lines of a real CARMEN log, the shipped configs, and fixed pseudo-random bytes for the node
// cores (any bytes decode to messages there). bench/fuzz/run-fuzz.sh runs it before fuzzing;
// tests/fuzz/corpus/ keeps them with what fuzzing added.
//
//   fuzz_seed_writer OUT_DIR REPO_DIR

#include <unistd.h>
#include <zlib.h>

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

#include "sensornet/lidar/scip_codec.hpp"
#include "sensornet/mapping/map_io.hpp"
#include "sensornet/mcap/writer.hpp"
#include "sensornet/messages/cdr.hpp"

namespace fs = std::filesystem;
using namespace sensornet;
namespace scip = sensornet::lidar::scip;

namespace {

fs::path g_out;

void put(const std::string& target, const std::string& name, const std::string& bytes) {
  const fs::path dir = g_out / target;
  fs::create_directories(dir);
  std::ofstream(dir / ("seed-" + name), std::ios::binary) << bytes;
}
void put(const std::string& target, const std::string& name, const std::vector<uint8_t>& bytes) {
  put(target, name, std::string(bytes.begin(), bytes.end()));
}
std::string slurp(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

LaserScan a_scan(std::size_t beams) {
  LaserScan s;
  s.header = {Time{100, 5}, "laser"};
  s.sensor_id = "s1";
  s.angle_min = -1.57F;
  s.angle_increment = 0.0175F;
  s.time_increment = 1e-5F;
  s.scan_time = 0.1F;
  s.range_min = 0.1F;
  s.range_max = 30.0F;
  for (std::size_t i = 0; i < beams; ++i) s.ranges.push_back(2.0F + 0.01F * static_cast<float>(i));
  s.intensities.assign(beams / 4, 1.0F);
  return s;
}
OccupancyGrid a_grid(uint32_t w, uint32_t h) {
  OccupancyGrid g;
  g.header = {Time{100, 0}, "map"};
  g.map_id = "s1";
  g.resolution = 0.05;
  g.width = w;
  g.height = h;
  g.origin = {-1.0, -0.5, 0.1};
  g.data.assign(std::size_t{w} * h, OccupancyGrid::kFree);
  for (uint32_t x = 0; x < w; ++x) g.data[x] = OccupancyGrid::kOccupied;
  for (std::size_t i = 0; i < g.data.size(); i += 7) g.data[i] = OccupancyGrid::kUnknown;
  return g;
}

void cdr_seeds() {
  auto with_type = [](uint8_t type, std::vector<uint8_t> bytes) {
    bytes.insert(bytes.begin(), type);
    return bytes;
  };
  put("cdr", "scan", with_type(0, cdr::encode(a_scan(12))));
  put("cdr", "grid", with_type(1, cdr::encode(a_grid(6, 4))));
  Odometry o;
  o.header = {Time{1, 2}, "odom"};
  o.robot_id = "robot";
  o.pose.pose = {1, 2, 0.5};
  o.pose.covariance[0] = 0.01;
  o.twist = {0.3, 0, 0.1};
  put("cdr", "odometry", with_type(2, cdr::encode(o)));
  RobotPose p;
  p.robot_id = "robot";
  p.pose.pose = {3, 4, 1};
  put("cdr", "robot_pose", with_type(3, cdr::encode(p)));
  Trajectory t;
  t.robot_id = "robot";
  t.poses = {{Time{1, 0}, {0, 0, 0}}, {Time{2, 0}, {1, 0, 0.1}}};
  put("cdr", "trajectory", with_type(4, cdr::encode(t)));
  SensorPoseEstimate e;
  e.sensor_id = "s1";
  e.fit_score = 0.9;
  e.overlap = 0.5;
  e.state = RegistrationState::kLocked;
  e.reason = "locked";
  put("cdr", "estimate", with_type(5, cdr::encode(e)));
  NodeStatus st;
  st.node_id = "sensor_s1";
  st.role = "sensor";
  st.version = "0.1.0";
  st.vendor = "fastdds";
  st.health = HealthLevel::kWarn;
  st.counters = {{"scans", 10}, {"dropped", 1}};
  st.last_error = "none";
  put("cdr", "status", with_type(6, cdr::encode(st)));
  MotionEvent m;
  m.sensor_id = "s1";
  m.point_count = 2;
  m.points = {{1, 2}, {3, 4}};
  put("cdr", "motion", with_type(7, cdr::encode(m)));
  RobotGraph g;
  g.header.frame_id = "map";
  g.robot_id = "robot";
  g.revision = 3;
  g.nodes = {{{0, 0, 0}, 1, true}, {{1, 0, 0.1}, 2, false}, {{2, 0, 0.2}, 1, false}};
  GraphEdge ge;
  ge.information = {100, 0, 0, 0, 100, 0, 0, 0, 400};
  ge.to = 1;
  ge.measured = {1, 0, 0.1};
  g.edges.push_back(ge);
  ge.from = 1;
  ge.to = 2;
  ge.loss = 2;
  ge.loss_scale = 5;
  ge.active = false;
  g.edges.push_back(ge);
  g.submap_nodes = {1};
  put("cdr", "graph", with_type(8, cdr::encode(g)));
}

void mcap_seeds(const fs::path& tmp) {
  const mcap::Compression kinds[] = {mcap::Compression::kNone, mcap::Compression::kZstd,
                                     mcap::Compression::kLz4};
  const char* names[] = {"none", "zstd", "lz4"};
  for (int k = 0; k < 3; ++k) {
    const fs::path file = tmp / "seed.mcap";
    {
      mcap::WriterOptions options;
      options.compression = kinds[k];
      options.chunk_size = 600;  // a few chunks
      mcap::Writer w(file, options);
      const auto schema = w.add_schema("sensornet::LaserScan", "omgidl", "struct LaserScan {};");
      const auto scans = w.add_channel(schema, "/scan", "cdr", {{"sensor", "s1"}});
      const auto grids = w.add_channel(0, "/map", "cdr");
      for (uint32_t i = 0; i < 6; ++i) {
        w.write(scans, i, 1000 + 100 * i, 1000 + 100 * i, cdr::encode(a_scan(8)));
        if (i % 3 == 0) w.write(grids, i, 1050 + 100 * i, 1050, cdr::encode(a_grid(4, 3)));
      }
      w.close();
    }
    const std::string bytes = slurp(file);
    put("mcap", names[k], bytes);
    if (k == 1) {
      put("mcap", "truncated", bytes.substr(0, bytes.size() * 2 / 3));  // no summary: recover
      mcap::WriterOptions options;
      options.compression = mcap::Compression::kNone;
      mcap::Writer w(file, options);
      const auto ch = w.add_channel(0, "/scan", "cdr");
      w.write(ch, 0, 5, 5, cdr::encode(a_scan(3)));
      w.flush();  // a chunk on disk, no summary yet
      put("mcap", "unclosed", slurp(file));
    }
  }
}

void carmen_seeds(const fs::path& repo, const fs::path& tmp) {
  // The first lines of two real logs (one FLASER, one with ODOM and PARAM lines).
  const char* logs[] = {"data/carmen/orebro-noisy.log.gz", "data/carmen/intel-noisy.log.gz"};
  int n = 0;
  for (const char* log : logs) {
    gzFile in = gzopen((repo / log).c_str(), "rb");
    if (in == nullptr) {
      std::fprintf(stderr, "%s: cannot open\n", log);
      continue;
    }
    std::string text;
    char line[1 << 16];
    int kept = 0;
    while (kept < 12 && gzgets(in, line, sizeof line) != nullptr) {
      text += line;
      ++kept;
    }
    gzclose(in);
    put("carmen", "log" + std::to_string(n), text);
    // The same lines gzip'ed (the reader detects the magic).
    const fs::path gz = tmp / "seed.log.gz";
    gzFile out = gzopen(gz.c_str(), "wb");
    gzwrite(out, text.data(), static_cast<unsigned>(text.size()));
    gzclose(out);
    put("carmen", "log" + std::to_string(n) + ".gz", slurp(gz));
    ++n;
  }
  put("carmen", "types",
      "# a comment\n\n"
      "PARAM robot_frontlaser_offset -0.04 0.0 host 0.0\n"
      "ODOM 0.0 0.0 0.0 0.1 0.0 0.0 1.0 host 1.0\n"
      "FLASER 5 1.0 2.0 3.0 81.9 2.5 0.0 0.0 0.0 0.0 0.0 0.0 1.1 host 1.1\n"
      "ROBOTLASER1 0 -1.5708 3.1416 0.7854 30.0 0.01 0 5 1.0 2.0 3.0 4.0 5.0 0 0.1 0.0 0.0 "
      "0.0 0.0 0.0 0.3 0.1 0.5 0.5 0.0 1.2 host 1.2\n"
      "RAWLASER1 ignored\nSYNC x\n");
}

void scip_seeds() {
  auto frame = [](const std::string& echo, const std::string& status,
                  const std::vector<std::string>& body) {
    std::string s = echo + "\n" + scip::with_checksum(status) + "\n";
    for (const auto& line : body) s += line + "\n";
    return s + "\n";
  };
  std::vector<uint32_t> values;
  for (uint32_t i = 0; i < 100; ++i) values.push_back(500 + 7 * i);
  const std::string md = "MD0000009901000";
  std::string stream = frame(md, "00", {});
  for (uint32_t k = 0; k < 2; ++k)
    stream += frame(md, "99", scip::build_scan_body(1000 + k, values, scip::Encoding::kThreeChar));
  // Options byte 0: three-char values, any count.
  put("scip", "md3", std::string{0, 7} + md + "\n" + stream);
  const std::string gs = "GS0000009901";
  put("scip", "gs2",
      std::string{1 | 2, 3} + gs + "\ngarbage\n" +
          frame(gs, "00", scip::build_scan_body(77, values, scip::Encoding::kTwoChar)));
  auto field = [](const std::string& k, const std::string& v) {
    return k + ":" + v + ";" + scip::checksum(k + ":" + v);
  };
  put("scip", "vv",
      std::string{2, 1} + "VV\n" +
          frame("VV", "00",
                {field("VEND", "Hokuyo"), field("PROD", "URG-04LX"), field("FIRM", "3.4"),
                 field("PROT", "SCIP 2.0"), field("SERI", "H123")}) +
          "VV\r\n" + scip::with_checksum("00") + "\r\n\r\n");
}

void config_seeds(const fs::path& repo) {
  for (const char* name : {"fusion", "robot", "sensor-hokuyo", "sensor-log", "sensor-sim"})
    put("config", name, slurp(repo / "deploy/config" / (std::string(name) + ".yaml")));
  put("config", "generic",
      "a: 1.5\nb: x\nnode_id: s1\nmap: {a: 2, pose: [1, 2, 0.5], list: [1, 2, 3]}\n"
      "path: file.log\nlist: [{a: 1}, {b: y}]\npose: [0, 0, .nan]\n");
}

void map_seeds(const fs::path& tmp) {
  OccupancyGrid g = a_grid(9, 7);
  g.data[10] = 55;
  mapping::save_map(g, tmp / "seed.yaml");
  const std::string pgm = slurp(tmp / "seed.pgm");
  std::string yaml = slurp(tmp / "seed.yaml");
  const std::string::size_type at = yaml.find("seed.pgm");
  if (at != std::string::npos) yaml.replace(at, 8, "map.pgm");
  put("map", "exact", yaml + '\0' + pgm);
  const std::string plain =
      "image: map.pgm\nresolution: 0.1\norigin: [-1.0, -2.0, 0.0]\nnegate: 0\n"
      "occupied_thresh: 0.65\nfree_thresh: 0.196\n";
  put("map", "trinary", plain + '\0' + pgm);
  put("map", "scale", plain + "mode: scale\n" + '\0' + pgm);
  put("map", "raw_negate",
      plain + "mode: raw\nnegate: 1\n" + '\0' + "P5\n# c\n3 2\n255\n" +
          std::string("\x00\x32\x64\xff\xcd\x10", 6));
}

// Fixed pseudo-random bytes (any bytes are an input there).
void random_seeds(const std::string& target, uint32_t seed) {
  uint32_t x = seed;
  for (int k = 0; k < 6; ++k) {
    std::string bytes;
    const std::size_t n = 256U << (k % 4);
    for (std::size_t i = 0; i < n; ++i) {
      x = x * 1664525U + 1013904223U;
      bytes.push_back(static_cast<char>(x >> 24));
    }
    put(target, "random" + std::to_string(k), bytes);
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: %s OUT_DIR REPO_DIR\n", argv[0]);
    return 2;
  }
  g_out = argv[1];
  const fs::path repo = argv[2];
  const fs::path tmp = fs::temp_directory_path() / ("sensornet-seeds-" + std::to_string(getpid()));
  fs::create_directories(tmp);
  cdr_seeds();
  mcap_seeds(tmp);
  carmen_seeds(repo, tmp);
  scip_seeds();
  config_seeds(repo);
  map_seeds(tmp);
  random_seeds("fusion_driver", 17);
  random_seeds("robot_core", 29);
  fs::remove_all(tmp);
  std::printf("seeds written to %s\n", g_out.c_str());
  return 0;
}
