// fusion_server's state directory (issue 17, "state survives anything"): each damage
// reported from the field, made here on a saved state, costs only what it hit; the rest is
// restored exactly, the loss is named (file and entry), the damaged files are kept aside
// byte for byte, and the saves after it keep everything. A crash mid-save leaves the last
// whole generation loadable.

#include "sensornet/fusion/fusion_state_store.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "sensornet/mapping/map_io.hpp"

namespace sensornet::fusion {
namespace {

namespace fs = std::filesystem;
using Persisted = FusionCore::Persisted;

// A directory of this test's own, gone at the end.
class StateDir {
 public:
  StateDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string name = std::string(info->test_suite_name()) + "-" + info->name();
    std::replace(name.begin(), name.end(), '/', '-');
    path_ = fs::temp_directory_path() /
            ("sensornet-state-store-" + std::to_string(::getpid()) + "-" + name);
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~StateDir() { fs::remove_all(path_); }
  StateDir(const StateDir&) = delete;
  StateDir& operator=(const StateDir&) = delete;
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

std::string read_bytes(const fs::path& f) {
  std::ifstream in(f, std::ios::binary);
  EXPECT_TRUE(in) << f;
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void write_bytes(const fs::path& f, const std::string& bytes) {
  std::ofstream out(f, std::ios::binary | std::ios::trunc);
  out << bytes;
  ASSERT_TRUE(out) << f;
}

// Every file under `dir` (relative path -> bytes).
std::map<std::string, std::string> tree(const fs::path& dir) {
  std::map<std::string, std::string> out;
  if (!fs::exists(dir)) return out;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (e.is_regular_file()) out[fs::relative(e.path(), dir).string()] = read_bytes(e.path());
  }
  return out;
}

OccupancyGrid small_map(const std::string& id, int seed) {
  OccupancyGrid g;
  g.map_id = id;
  g.resolution = 0.05;
  g.width = 7;
  g.height = 5;
  g.origin = {-1.0 / 3.0, 0.1 * seed, 0.2};
  g.data.resize(std::size_t{g.width} * g.height);
  for (std::size_t i = 0; i < g.data.size(); ++i) {
    const auto v = static_cast<int>((i * 37 + static_cast<std::size_t>(seed) * 11) % 103);
    g.data[i] = static_cast<int8_t>(v > 100 ? -1 : v);
  }
  return g;
}

// Four sensors whose every number differs with `generation`, in digits a short print would
// lose (so that "exact" means all 17).
std::vector<Persisted> sensors(int generation) {
  std::vector<Persisted> out;
  for (int i = 0; i < 4; ++i) {
    Persisted p;
    p.id = "s" + std::to_string(i);
    const double g = generation + 0.1 * i;
    p.state = i == 3 ? RegistrationState::kSearching : RegistrationState::kLocked;
    if (i != 3) {
      p.has_estimate = true;
      p.estimate.pose = {g / 3.0, -g / 7.0, 0.1 * g / 9.0};
      for (std::size_t k = 0; k < 9; ++k) p.estimate.covariance[k] = (k % 4 == 0) ? g / 1e3 : 0.0;
      p.locked_at = 100.0 + g / 11.0;
    }
    p.fit_score = 0.7 + g / 1e3;
    p.overlap = 0.9 + g / 1e4;
    if (i == 1) p.guess = Pose2D{1.0 + g, 2.0 / g, 0.5};
    if (i == 0) {
      p.joint_pose = Pose2D{-1.0 / g, 3.0 + g / 7.0, -0.25};
      p.joint_edges = 3 + static_cast<std::size_t>(generation);
    }
    p.map = small_map(p.id, generation * 10 + i);
    out.push_back(p);
  }
  return out;
}

const Persisted* find(const std::vector<Persisted>& v, const std::string& id) {
  for (const Persisted& p : v)
    if (p.id == id) return &p;
  return nullptr;
}

void expect_exact(const Persisted& got, const Persisted& want) {
  EXPECT_EQ(got.id, want.id);
  EXPECT_EQ(got.state, want.state) << want.id;
  EXPECT_EQ(got.has_estimate, want.has_estimate) << want.id;
  EXPECT_EQ(got.estimate, want.estimate) << want.id;
  EXPECT_EQ(got.fit_score, want.fit_score) << want.id;
  EXPECT_EQ(got.overlap, want.overlap) << want.id;
  EXPECT_EQ(got.locked_at, want.locked_at) << want.id;
  EXPECT_EQ(got.guess, want.guess) << want.id;
  EXPECT_EQ(got.joint_pose, want.joint_pose) << want.id;
  EXPECT_EQ(got.joint_edges, want.joint_edges) << want.id;
  EXPECT_EQ(got.map, want.map) << want.id;
}

void expect_all_exact(const std::vector<Persisted>& got, const std::vector<Persisted>& want) {
  ASSERT_EQ(got.size(), want.size());
  for (const Persisted& w : want) {
    const Persisted* g = find(got, w.id);
    ASSERT_NE(g, nullptr) << w.id;
    expect_exact(*g, w);
  }
}

bool any_names(const std::vector<std::string>& problems, const std::vector<std::string>& words) {
  return std::any_of(problems.begin(), problems.end(), [&](const std::string& p) {
    return std::all_of(words.begin(), words.end(),
                       [&](const std::string& w) { return p.find(w) != std::string::npos; });
  });
}

std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (const std::string& x : v) s += x + "\n";
  return s;
}

// ---- The layout and the round trip.

TEST(FusionStateStore, RoundTripIsExactAndKeepsTwoGenerations) {
  StateDir d;
  const fs::path dir = d.path();
  save_state(dir, sensors(1));
  EXPECT_TRUE(fs::exists(dir / "maps/gen-1/s0.yaml"));
  EXPECT_TRUE(fs::exists(dir / "maps/gen-1/s0.pgm"));
  EXPECT_FALSE(fs::exists(dir / "state.prev.yaml"));
  const std::string first = read_bytes(dir / "state.yaml");
  LoadedState loaded = load_state(dir);
  EXPECT_TRUE(loaded.problems.empty()) << joined(loaded.problems);
  EXPECT_TRUE(loaded.set_aside.empty());
  expect_all_exact(loaded.sensors, sensors(1));

  save_state(dir, sensors(2));
  EXPECT_EQ(read_bytes(dir / "state.prev.yaml"), first);  // the previous generation, whole
  EXPECT_TRUE(fs::exists(dir / "maps/gen-1/s0.pgm"));     // and the maps it names
  expect_all_exact(load_state(dir).sensors, sensors(2));

  save_state(dir, sensors(3));  // generation 1 is now older than the previous: gone
  EXPECT_FALSE(fs::exists(dir / "maps/gen-1"));
  EXPECT_TRUE(fs::exists(dir / "maps/gen-2/s3.yaml"));
  EXPECT_TRUE(fs::exists(dir / "maps/gen-3/s3.yaml"));
  loaded = load_state(dir);
  EXPECT_TRUE(loaded.problems.empty()) << joined(loaded.problems);
  expect_all_exact(loaded.sensors, sensors(3));
}

TEST(FusionStateStore, IdsBecomeSafeDistinctFileStems) {
  StateDir d;
  std::vector<Persisted> v = sensors(1);
  v[0].id = "a/b";
  v[0].map->map_id = "a/b";
  v[1].id = "a_b";
  v[1].map->map_id = "a_b";
  save_state(d.path(), v);
  EXPECT_TRUE(fs::exists(d.path() / "maps/gen-1/a_b.yaml"));
  EXPECT_TRUE(fs::exists(d.path() / "maps/gen-1/a_b-2.yaml"));
  expect_all_exact(load_state(d.path()).sensors, v);
}

TEST(FusionStateStore, NoStateIsNoProblem) {
  StateDir d;
  const LoadedState loaded = load_state(d.path() / "never-written");
  EXPECT_TRUE(loaded.sensors.empty());
  EXPECT_TRUE(loaded.problems.empty());
}

// ---- The reported damage, each made on a saved state.

struct Damage {
  const char* name;
  // Spoils DIR's current generation (2; generation 1 is the previous one, when kept).
  void (*spoil)(const fs::path& dir);
  bool whole_file;  // the file cannot be read at all (else: the entries listed are lost)
  std::vector<std::string> lost;   // sensors whose entry in the current generation is lost
  std::vector<std::string> named;  // what the problem must name (besides the file)
  bool maps_aside;                 // the current generation's maps go aside too
};

// The text up to `extra` characters past the first `marker` from `from`.
std::string cut_after(const std::string& text, std::size_t from, const std::string& marker,
                      std::size_t extra) {
  const auto at = text.find(marker, from);
  EXPECT_NE(at, std::string::npos) << marker;
  return text.substr(0, at + marker.size() + extra);
}

const std::vector<Damage> kDamages = {
    {"truncated_in_a_number",  // the cut entry still parses: the missing end tells
     [](const fs::path& dir) {
       const std::string t = read_bytes(dir / "state.yaml");
       write_bytes(dir / "state.yaml", cut_after(t, t.find("id: s2"), "fit_score: ", 3));
     },
     false,
     {"s2", "s3"},
     {"sensors[2] (s2)", "cut short"},
     true},
    {"truncated_in_a_list",  // YAML no more: the whole file
     [](const fs::path& dir) {
       const std::string t = read_bytes(dir / "state.yaml");
       write_bytes(dir / "state.yaml", cut_after(t, t.find("id: s1"), "pose: [", 3));
     },
     true,
     {},
     {"not YAML"},
     true},
    {"empty",
     [](const fs::path& dir) { write_bytes(dir / "state.yaml", ""); },
     true,
     {},
     {"empty"},
     false},
    {"not_yaml",
     [](const fs::path& dir) {
       write_bytes(dir / "state.yaml",
                   "\x7f"
                   "ELF\x02\x01 {[ }: ]]\n");
     },
     true,
     {},
     {"not YAML"},
     false},
    {"another_format",
     [](const fs::path& dir) {
       write_bytes(dir / "state.yaml", "format: something-else-2\nsensors: []\n");
     },
     true,
     {},
     {"not a sensornet fusion state"},
     false},
    {"nan_pose",
     [](const fs::path& dir) {
       std::string t = read_bytes(dir / "state.yaml");
       const auto at = t.find("pose: [", t.find("id: s2")) + 7;
       t.replace(at, t.find(',', at) - at, ".nan");
       write_bytes(dir / "state.yaml", t);
     },
     false,
     {"s2"},
     {"sensors[2] (s2).pose: not finite"},
     true},
    {"missing_map_pgm",
     [](const fs::path& dir) { fs::remove(dir / "maps/gen-2/s1.pgm"); },
     false,
     {"s1"},
     {"sensors[1] (s1).map", "s1.pgm", "missing"},
     true},
};

struct Case {
  const Damage* damage;
  bool with_previous;  // a previous generation to fall back on
};

std::vector<Case> cases() {
  std::vector<Case> out;
  for (const Damage& d : kDamages) {
    out.push_back({&d, true});
    out.push_back({&d, false});
  }
  return out;
}

class FusionStateStoreDamage : public ::testing::TestWithParam<Case> {};

fs::path only_aside_dir(const fs::path& dir) {
  std::vector<fs::path> found;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().filename().string().rfind("damaged-", 0) == 0) found.push_back(e.path());
  EXPECT_EQ(found.size(), 1U);
  return found.empty() ? fs::path() : found.front();
}

TEST_P(FusionStateStoreDamage, CostsOnlyWhatItHitAndIsKeptAside) {
  const Damage& damage = *GetParam().damage;
  const bool with_previous = GetParam().with_previous;
  StateDir d;
  const fs::path dir = d.path();
  save_state(dir, sensors(1));
  save_state(dir, sensors(2));
  if (!with_previous) {
    fs::remove(dir / "state.prev.yaml");
    fs::remove_all(dir / "maps/gen-1");
  }
  const std::vector<Persisted> current = sensors(2);
  const std::vector<Persisted> previous = sensors(1);
  damage.spoil(dir);
  const std::string damaged_bytes = read_bytes(dir / "state.yaml");
  const auto damaged_maps = tree(dir / "maps/gen-2");

  const LoadedState loaded = load_state(dir);

  // What it restored: the current generation's readable entries exactly, and the others
  // from the previous generation when there is one.
  std::vector<Persisted> expected;
  for (const Persisted& p : current) {
    const bool lost = damage.whole_file ||
                      std::find(damage.lost.begin(), damage.lost.end(), p.id) != damage.lost.end();
    if (!lost) {
      expected.push_back(p);
    } else if (with_previous) {
      expected.push_back(*find(previous, p.id));
    }
  }
  expect_all_exact(loaded.sensors, expected);

  // What it could not, named with the file and the entry.
  std::vector<std::string> words = damage.named;
  words.push_back((dir / "state.yaml").string());
  EXPECT_TRUE(any_names(loaded.problems, words)) << joined(loaded.problems);
  if (with_previous) {
    EXPECT_TRUE(any_names(loaded.problems, {"taken from " + (dir / "state.prev.yaml").string()}))
        << joined(loaded.problems);
  }

  // The damaged files, aside byte for byte; the previous generation stays in place.
  const fs::path aside = only_aside_dir(dir);
  EXPECT_EQ(loaded.set_aside, aside);
  EXPECT_FALSE(fs::exists(dir / "state.yaml"));
  EXPECT_EQ(read_bytes(aside / "state.yaml"), damaged_bytes);
  if (damage.maps_aside) {
    EXPECT_EQ(tree(aside / "maps/gen-2"), damaged_maps);
  }
  const auto aside_files = tree(aside);
  EXPECT_EQ(fs::exists(dir / "state.prev.yaml"), with_previous);

  // The saves after it keep what was restored, and the copy aside.
  save_state(dir, loaded.sensors);
  save_state(dir, loaded.sensors);
  const LoadedState again = load_state(dir);
  EXPECT_TRUE(again.problems.empty()) << joined(again.problems);
  expect_all_exact(again.sensors, loaded.sensors);
  EXPECT_EQ(tree(aside), aside_files);
  EXPECT_EQ(only_aside_dir(dir), aside);
}

INSTANTIATE_TEST_SUITE_P(Reported, FusionStateStoreDamage, ::testing::ValuesIn(cases()),
                         [](const ::testing::TestParamInfo<Case>& p) {
                           return std::string(p.param.damage->name) +
                                  (p.param.with_previous ? "_with_previous" : "_alone");
                         });

// ---- Crashes and fall-backs.

TEST(FusionStateStore, ACrashMidSaveLeavesTheLastGenerationLoadable) {
  StateDir d;
  const fs::path dir = d.path();
  save_state(dir, sensors(1));
  save_state(dir, sensors(2));
  // A save of generation 3 killed at every stage at once: half a state.yaml temporary, half
  // a maps temporary, a renamed maps generation that no state.yaml names yet, and half a
  // copy to state.prev.yaml.
  write_bytes(dir / "state.yaml.tmp", read_bytes(dir / "state.yaml").substr(0, 100));
  fs::create_directories(dir / "maps/gen-4.tmp");
  write_bytes(dir / "maps/gen-4.tmp/s0.pgm", "P5\n7 5\n255\n\x01");
  fs::copy(dir / "maps/gen-2", dir / "maps/gen-3");
  write_bytes(dir / "state.prev.yaml.tmp", "format: sensornet-fu");
  // The same, as io::write_file names its temporaries.
  write_bytes(dir / "state.yaml.tmp.4242.0.yaml", read_bytes(dir / "state.yaml").substr(0, 90));
  write_bytes(dir / "state.prev.yaml.tmp.4242.1.yaml", "format: sens");

  LoadedState loaded = load_state(dir);
  EXPECT_TRUE(loaded.problems.empty()) << joined(loaded.problems);
  expect_all_exact(loaded.sensors, sensors(2));

  save_state(dir, sensors(5));  // and the next save clears the leftovers
  EXPECT_FALSE(fs::exists(dir / "state.yaml.tmp"));
  EXPECT_FALSE(fs::exists(dir / "state.prev.yaml.tmp"));
  EXPECT_FALSE(fs::exists(dir / "state.yaml.tmp.4242.0.yaml"));
  EXPECT_FALSE(fs::exists(dir / "state.prev.yaml.tmp.4242.1.yaml"));
  EXPECT_FALSE(fs::exists(dir / "maps/gen-4.tmp"));
  EXPECT_FALSE(fs::exists(dir / "maps/gen-3"));
  EXPECT_TRUE(fs::exists(dir / "maps/gen-2"));  // the previous generation's
  loaded = load_state(dir);
  EXPECT_TRUE(loaded.problems.empty()) << joined(loaded.problems);
  expect_all_exact(loaded.sensors, sensors(5));
}

TEST(FusionStateStore, ACrashBetweenTheTwoRenamesLeavesTwoCopiesOfOneGeneration) {
  StateDir d;
  const fs::path dir = d.path();
  save_state(dir, sensors(1));
  save_state(dir, sensors(2));
  fs::copy_file(dir / "state.yaml", dir / "state.prev.yaml", fs::copy_options::overwrite_existing);
  expect_all_exact(load_state(dir).sensors, sensors(2));
  save_state(dir, sensors(3));
  EXPECT_TRUE(fs::exists(dir / "maps/gen-2"));
  expect_all_exact(load_state(dir).sensors, sensors(3));
}

TEST(FusionStateStore, TheDamagedCurrentDoesNotTakeTheMapsOfAPreviousOfTheSameGeneration) {
  StateDir d;
  const fs::path dir = d.path();
  save_state(dir, sensors(1));
  fs::copy_file(dir / "state.yaml", dir / "state.prev.yaml");  // as after such a crash
  write_bytes(dir / "state.yaml", read_bytes(dir / "state.yaml").substr(0, 120));
  const LoadedState loaded = load_state(dir);
  expect_all_exact(loaded.sensors, sensors(1));
  EXPECT_TRUE(fs::exists(dir / "maps/gen-1/s0.pgm"));
  save_state(dir, loaded.sensors);
  expect_all_exact(load_state(dir).sensors, sensors(1));
}

TEST(FusionStateStore, AMissingCurrentFallsBackToThePrevious) {
  StateDir d;
  const fs::path dir = d.path();
  save_state(dir, sensors(1));
  save_state(dir, sensors(2));
  fs::remove(dir / "state.yaml");
  const LoadedState loaded = load_state(dir);
  expect_all_exact(loaded.sensors, sensors(1));
  EXPECT_TRUE(any_names(loaded.problems,
                        {(dir / "state.yaml").string(), "missing", "4 sensors taken from"}))
      << joined(loaded.problems);
}

TEST(FusionStateStore, APreviousDamagedToo) {
  StateDir d;
  const fs::path dir = d.path();
  save_state(dir, sensors(1));
  save_state(dir, sensors(2));
  write_bytes(dir / "state.yaml", "");
  const std::string prev = read_bytes(dir / "state.prev.yaml");
  fs::remove(dir / "maps/gen-1/s3.pgm");
  const LoadedState loaded = load_state(dir);
  const std::vector<Persisted> one = sensors(1);
  expect_all_exact(loaded.sensors, {one[0], one[1], one[2]});
  EXPECT_TRUE(any_names(loaded.problems, {(dir / "state.prev.yaml").string(), "(s3).map", "lost"}))
      << joined(loaded.problems);
  EXPECT_EQ(read_bytes(loaded.set_aside / "state.prev.yaml"), prev);
  EXPECT_EQ(read_bytes(loaded.set_aside / "state.yaml"), "");
  EXPECT_TRUE(fs::exists(loaded.set_aside / "maps/gen-1/s0.pgm"));
}

// save_state on its own (a run that does not resume) never rotates away a file it cannot read.
TEST(FusionStateStore, SavingOverAnUnreadableStateSetsItAside) {
  StateDir d;
  const fs::path dir = d.path();
  save_state(dir, sensors(1));
  save_state(dir, sensors(2));
  const std::string prev = read_bytes(dir / "state.prev.yaml");
  write_bytes(dir / "state.yaml", "sensors: [");
  save_state(dir, sensors(3));
  EXPECT_EQ(read_bytes(only_aside_dir(dir) / "state.yaml"), "sensors: [");
  EXPECT_EQ(read_bytes(dir / "state.prev.yaml"), prev);
  expect_all_exact(load_state(dir).sensors, sensors(3));
}

// A state dir from before generations: read as generation 0, its maps kept while it is the
// previous generation.
TEST(FusionStateStore, TheLayoutFromBeforeGenerationsIsRead) {
  StateDir d;
  const fs::path dir = d.path();
  const std::vector<Persisted> v = sensors(1);
  fs::create_directories(dir / "maps");
  for (const Persisted& p : v) mapping::save_map(*p.map, dir / "maps" / (p.id + ".yaml"));
  save_state(dir / "scratch", v);  // the entries' text, then pointed at the old map names
  std::string t = read_bytes(dir / "scratch/state.yaml");
  t = t.substr(t.find("sensors:"));
  t = t.substr(0, t.find("sensor_count:"));
  for (std::size_t at; (at = t.find("maps/gen-1/")) != std::string::npos;)
    t.replace(at, 11, "maps/");
  write_bytes(dir / "state.yaml", "format: sensornet-fusion-state-1\n" + t);
  fs::remove_all(dir / "scratch");

  LoadedState loaded = load_state(dir);
  EXPECT_TRUE(loaded.problems.empty()) << joined(loaded.problems);
  expect_all_exact(loaded.sensors, v);
  save_state(dir, sensors(2));
  EXPECT_TRUE(fs::exists(dir / "maps/s0.pgm"));  // the previous generation's maps
  expect_all_exact(load_state(dir).sensors, sensors(2));
  save_state(dir, sensors(3));
  EXPECT_FALSE(fs::exists(dir / "maps/s0.pgm"));
  expect_all_exact(load_state(dir).sensors, sensors(3));
}

TEST(FusionStateStore, AFailedWriteThrowsNamingTheFile) {
  StateDir d;
  write_bytes(d.path() / "maps", "a file where the maps directory goes");
  try {
    save_state(d.path(), sensors(1));
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find((d.path() / "maps").string()), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace sensornet::fusion
