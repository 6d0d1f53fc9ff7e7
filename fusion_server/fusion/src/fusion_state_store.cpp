#include "sensornet/fusion/fusion_state_store.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <ctime>
#include <fstream>
#include <iterator>
#include <map>
#include <optional>
#include <set>
#include <stdexcept>
#include <system_error>

#include "sensornet/io/atomic_file.hpp"
#include "sensornet/mapping/map_io.hpp"

namespace fs = std::filesystem;

namespace sensornet::fusion {
namespace {

constexpr const char* kFormat = "sensornet-fusion-state-1";
constexpr const char* kCurrent = "state.yaml";
constexpr const char* kPrevious = "state.prev.yaml";
constexpr const char* kTmp = ".tmp";
constexpr const char* kGenPrefix = "gen-";

// ---- I/O: every call checked, every failure naming its file.

[[noreturn]] void fail(const fs::path& file, const std::string& what, const std::error_code& ec) {
  throw std::runtime_error(file.string() + ": " + what + ": " + ec.message());
}

void remove_checked(const fs::path& p) {
  std::error_code ec;
  fs::remove_all(p, ec);
  if (ec) fail(p, "cannot remove", ec);
}

std::optional<std::string> read_bytes(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) return std::nullopt;
  std::string bytes{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  if (in.bad()) return std::nullopt;
  return bytes;
}

// ---- Names.

// Ids become file names: keep them to a safe alphabet.
std::string file_stem(const std::string& id) {
  std::string out;
  for (char c : id) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '-' || c == '_' || c == '.';
    out += ok ? c : '_';
  }
  return out.empty() ? "_" : out;
}

std::string gen_name(uint64_t n) { return kGenPrefix + std::to_string(n); }

// The N of "gen-N" (not of "gen-N.tmp").
std::optional<uint64_t> gen_number(const std::string& name) {
  const std::string_view prefix = kGenPrefix;
  if (name.size() <= prefix.size() || name.compare(0, prefix.size(), prefix) != 0)
    return std::nullopt;
  uint64_t n = 0;
  const char* first = name.data() + prefix.size();
  const char* last = name.data() + name.size();
  const auto res = std::from_chars(first, last, n);
  if (res.ec != std::errc{} || res.ptr != last || n == 0) return std::nullopt;
  return n;
}

// Generation 0 is the layout from before generations: maps directly under maps/.
fs::path maps_of(const fs::path& dir, uint64_t generation) {
  return generation == 0 ? dir / "maps" : dir / "maps" / gen_name(generation);
}

// ---- Reading one generation.

RegistrationState state_from(const std::string& s, const std::string& where) {
  for (RegistrationState st : {RegistrationState::kUnregistered, RegistrationState::kSearching,
                               RegistrationState::kLocked, RegistrationState::kDisplaced}) {
    if (to_string(st) == s) return st;
  }
  throw std::runtime_error(where + ": unknown state '" + s + "'");
}

Pose2D read_pose(const YAML::Node& n, const std::string& where) {
  if (!n.IsSequence() || n.size() != 3)
    throw std::runtime_error(where + ": expected [x, y, theta]");
  Pose2D p{n[0].as<double>(), n[1].as<double>(), n[2].as<double>()};
  if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.theta))
    throw std::runtime_error(where + ": not finite");
  return p;
}

std::string entry_where(const fs::path& file, std::size_t i, const YAML::Node& n) {
  std::string where = file.string() + ": sensors[" + std::to_string(i) + "]";
  if (n.IsMap() && n["id"] && n["id"].IsScalar()) where += " (" + n["id"].Scalar() + ")";
  return where;
}

FusionCore::Persisted read_entry(const fs::path& dir, const YAML::Node& n,
                                 const std::string& where) {
  if (!n.IsMap()) throw std::runtime_error(where + ": not a mapping");
  FusionCore::Persisted p;
  if (!n["id"] || !n["id"].IsScalar() || n["id"].Scalar().empty())
    throw std::runtime_error(where + ": no id");
  p.id = n["id"].Scalar();
  if (!n["state"]) throw std::runtime_error(where + ": no state");
  p.state = state_from(n["state"].as<std::string>(), where + ".state");
  if (n["pose"]) {
    p.has_estimate = true;
    p.estimate.pose = read_pose(n["pose"], where + ".pose");
    const YAML::Node cov = n["covariance"];
    if (!cov || !cov.IsSequence() || cov.size() != 9)
      throw std::runtime_error(where + ".covariance: expected 9 numbers");
    for (std::size_t k = 0; k < 9; ++k) {
      p.estimate.covariance[k] = cov[k].as<double>();
      if (!std::isfinite(p.estimate.covariance[k]))
        throw std::runtime_error(where + ".covariance: not finite");
    }
  }
  p.fit_score = n["fit_score"] ? n["fit_score"].as<double>() : 0.0;
  p.overlap = n["overlap"] ? n["overlap"].as<double>() : 0.0;
  if (n["locked_at"]) p.locked_at = n["locked_at"].as<double>();
  if (n["guess"]) p.guess = read_pose(n["guess"], where + ".guess");
  if (n["joint_pose"]) {
    p.joint_pose = read_pose(n["joint_pose"], where + ".joint_pose");
    p.joint_edges = n["joint_edges"] ? n["joint_edges"].as<std::size_t>() : 0;
  }
  if (n["map"]) {
    try {
      p.map = mapping::load_map(dir / n["map"].as<std::string>());
    } catch (const mapping::MapFileError& e) {
      throw std::runtime_error(where + ".map: " + e.what());
    }
    p.map->map_id = p.id;
  }
  return p;
}

struct EntryDamage {
  std::string id;  // empty when the entry has none
  std::string what;
};

struct Generation {
  fs::path file;
  bool exists = false;
  std::string problem;  // the whole file is unreadable: why
  // Its number: read, or (in an unreadable file) found in the text.
  std::optional<uint64_t> number;
  std::vector<FusionCore::Persisted> sensors;  // the readable entries
  std::vector<EntryDamage> damaged;            // the others
  bool clean() const { return exists && problem.empty() && damaged.empty(); }
};

// A file cut short may still hold its "generation: N" line: its maps can then go aside too.
std::optional<uint64_t> generation_in_text(const std::string& text) {
  const std::string key = "\ngeneration: ";
  const auto at = text.find(key);
  if (at == std::string::npos) return std::nullopt;
  const std::size_t from = at + key.size();
  const std::size_t to = text.find('\n', from);
  if (to == std::string::npos) return std::nullopt;
  uint64_t n = 0;
  const auto res = std::from_chars(text.data() + from, text.data() + to, n);
  if (res.ec != std::errc{} || res.ptr != text.data() + to) return std::nullopt;
  return n;
}

// The top level, checked; nullopt and g.problem set when the file cannot be used at all.
std::optional<YAML::Node> read_top(Generation& g) {
  const std::string name = g.file.string();
  const auto text = read_bytes(g.file);
  if (!text) {
    g.problem = name + ": cannot read";
    return std::nullopt;
  }
  g.number = generation_in_text(*text);
  YAML::Node root;
  try {
    root = YAML::Load(*text);
  } catch (const YAML::Exception& e) {
    g.problem = name + ": not YAML: " + e.what();
    return std::nullopt;
  }
  const YAML::Node& top = root;  // const: operator[] must not insert keys
  if (top.IsNull()) {
    g.problem = name + ": empty";
    return std::nullopt;
  }
  const YAML::Node format = top.IsMap() ? top["format"] : YAML::Node();
  if (!format || !format.IsScalar() || format.Scalar() != kFormat) {
    g.problem = name + ": not a sensornet fusion state (no 'format: " + kFormat + "')";
    return std::nullopt;
  }
  g.number = 0;
  if (const YAML::Node n = top["generation"]) {
    const auto number = n.IsScalar() ? gen_number(kGenPrefix + n.Scalar()) : std::nullopt;
    if (!number) {
      g.problem = name + ": generation: expected a whole number >= 1";
      return std::nullopt;
    }
    g.number = number;
  }
  if (!top["sensors"] || !top["sensors"].IsSequence()) {
    g.problem = name + ": sensors: expected a list";
    return std::nullopt;
  }
  return root;
}

Generation read_generation(const fs::path& file) {
  Generation g;
  g.file = file;
  std::error_code ec;
  g.exists = fs::exists(file, ec) || ec;  // a file that cannot even be looked at is damage
  if (!g.exists) return g;
  const auto root = read_top(g);
  if (!root) return g;
  const YAML::Node& top = *root;
  const YAML::Node list = top["sensors"];
  // Written last: without it the file was cut short, within its last entry (which may
  // still parse, with a number cut to fewer digits).
  std::size_t whole = list.size();
  if (*g.number > 0) {
    const YAML::Node count = top["sensor_count"];
    if (!count && list.size() == 0) {
      g.problem = file.string() + ": cut short (no sensor_count)";
      return g;
    }
    if (!count) {
      whole = list.size() - 1;
    } else if (!count.IsScalar() || count.Scalar() != std::to_string(list.size())) {
      g.problem = file.string() + ": sensor_count " + (count.IsScalar() ? count.Scalar() : "?") +
                  " but " + std::to_string(list.size()) + " entries";
      return g;
    }
  }
  const fs::path dir = file.parent_path();
  std::set<std::string> seen;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const YAML::Node n = list[i];
    const std::string where = entry_where(file, i, n);
    const std::string id = n.IsMap() && n["id"] && n["id"].IsScalar() ? n["id"].Scalar() : "";
    try {
      if (i >= whole) throw std::runtime_error(where + ": the file ends within it (cut short)");
      if (!id.empty() && !seen.insert(id).second)
        throw std::runtime_error(where + ": a second entry for it");
      g.sensors.push_back(read_entry(dir, n, where));
    } catch (const YAML::Exception& e) {
      g.damaged.push_back({id, where + ": " + e.what()});
    } catch (const std::runtime_error& e) {
      g.damaged.push_back({id, e.what()});
    }
  }
  return g;
}

// What save_state needs of the files it rotates: their number, or nullopt when unreadable.
std::optional<uint64_t> readable_number(const fs::path& file) {
  Generation g;
  g.file = file;
  return read_top(g) ? g.number : std::nullopt;
}

// ---- Setting aside.

std::string utc_now() {
  const std::time_t t = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y%m%dT%H%M%SZ", &tm);
  return buf;
}

fs::path make_aside_dir(const fs::path& dir) {
  const std::string base = "damaged-" + utc_now();
  for (int k = 1;; ++k) {
    const fs::path p = dir / (k == 1 ? base : base + "-" + std::to_string(k));
    std::error_code ec;
    if (fs::create_directory(p, ec)) return p;
    if (ec) fail(p, "cannot create", ec);
  }
}

void move_into(const fs::path& from, const fs::path& to) {
  std::error_code ec;
  fs::create_directories(to.parent_path(), ec);
  if (ec) fail(to.parent_path(), "cannot create", ec);
  io::rename_durably(from, to);
}

struct Damaged {
  fs::path file;
  std::optional<uint64_t> maps;  // the generation whose maps go with it; none: the file alone
};

// Moves the files and their maps into `aside` (made on first use), keeping the layout.
void set_aside(const fs::path& dir, const std::vector<Damaged>& damaged, fs::path& aside) {
  std::set<uint64_t> moved;
  for (const auto& [file, number] : damaged) {
    if (aside.empty()) aside = make_aside_dir(dir);
    move_into(file, aside / file.filename());
    if (!number || !moved.insert(*number).second) continue;
    const fs::path maps = maps_of(dir, *number);
    std::error_code ec;
    if (*number > 0) {
      if (fs::is_directory(maps, ec)) move_into(maps, aside / "maps" / maps.filename());
      continue;
    }
    std::vector<fs::path> files;  // listed first: nothing moves out of a directory being read
    for (const auto& e : fs::directory_iterator(maps, ec))
      if (e.is_regular_file()) files.push_back(e.path());
    for (const fs::path& f : files) move_into(f, aside / "maps" / f.filename());
  }
}

// ---- Writing one generation.

YAML::Node pose_node(const Pose2D& p) {
  YAML::Node n(YAML::NodeType::Sequence);
  n.push_back(p.x);
  n.push_back(p.y);
  n.push_back(p.theta);
  n.SetStyle(YAML::EmitterStyle::Flow);
  return n;
}

YAML::Node entry_node(const FusionCore::Persisted& p) {
  YAML::Node n;
  n["id"] = p.id;
  n["state"] = std::string(to_string(p.state));
  if (p.has_estimate) {
    n["pose"] = pose_node(p.estimate.pose);
    YAML::Node cov(YAML::NodeType::Sequence);
    for (double v : p.estimate.covariance) cov.push_back(v);
    cov.SetStyle(YAML::EmitterStyle::Flow);
    n["covariance"] = cov;
  }
  n["fit_score"] = p.fit_score;
  n["overlap"] = p.overlap;
  if (p.locked_at) n["locked_at"] = *p.locked_at;
  if (p.guess) n["guess"] = pose_node(*p.guess);
  if (p.joint_pose) {
    n["joint_pose"] = pose_node(*p.joint_pose);
    n["joint_edges"] = p.joint_edges;
  }
  return n;
}

// Writes the maps into maps/gen-N.tmp and renames it whole; returns each sensor's map path
// (relative to dir; empty for a sensor without a map).
std::vector<std::string> write_maps(const fs::path& dir, uint64_t number,
                                    const std::vector<FusionCore::Persisted>& sensors) {
  const fs::path final_dir = maps_of(dir, number);
  const fs::path tmp = final_dir.string() + kTmp;
  std::error_code ec;
  fs::create_directories(tmp, ec);
  if (ec) fail(tmp, "cannot create", ec);
  std::vector<std::string> names;
  std::set<std::string> stems;
  for (const FusionCore::Persisted& p : sensors) {
    if (!p.map) {
      names.emplace_back();
      continue;
    }
    // Two ids may sanitise to one stem ("a/b", "a_b"): number the later ones.
    std::string stem = file_stem(p.id);
    for (int k = 2; !stems.insert(stem).second; ++k)
      stem = file_stem(p.id) + "-" + std::to_string(k);
    mapping::save_map(*p.map, tmp / (stem + ".yaml"));
    io::sync_path(tmp / (stem + ".yaml"));
    io::sync_path(tmp / (stem + ".pgm"));
    names.push_back("maps/" + gen_name(number) + "/" + stem + ".yaml");
  }
  io::sync_path(tmp);
  io::rename_durably(tmp, final_dir);
  return names;
}

std::string state_text(uint64_t number, const std::vector<FusionCore::Persisted>& sensors,
                       const std::vector<std::string>& map_names) {
  YAML::Emitter out;
  out << YAML::BeginMap << YAML::Key << "format" << YAML::Value << kFormat;
  out << YAML::Key << "generation" << YAML::Value << number;
  out << YAML::Key << "sensors" << YAML::Value << YAML::BeginSeq;
  for (std::size_t i = 0; i < sensors.size(); ++i) {
    YAML::Node n = entry_node(sensors[i]);
    if (!map_names[i].empty()) n["map"] = map_names[i];
    out << n;
  }
  out << YAML::EndSeq;
  out << YAML::Key << "sensor_count" << YAML::Value << sensors.size() << YAML::EndMap;
  if (!out.good()) throw std::runtime_error("state.yaml: cannot format: " + out.GetLastError());
  return std::string(out.c_str()) + "\n";
}

// What a crash mid-save leaves: temporaries, and maps of a generation never named.
void remove_leftovers(const fs::path& dir) {
  // Older versions' temporaries (state.yaml.tmp) and io::write_file's.
  std::error_code ec;
  for (const char* f : {kCurrent, kPrevious}) remove_checked(dir / (std::string(f) + kTmp));
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    if ((name.starts_with(kCurrent) || name.starts_with(kPrevious)) && io::is_temporary(name))
      remove_checked(e.path());
  }
  if (ec) fail(dir, "cannot list", ec);
  for (const auto& e : fs::directory_iterator(dir / "maps", ec)) {
    const std::string name = e.path().filename().string();
    if (name.size() > 4 && name.ends_with(kTmp)) remove_checked(e.path());
  }
  if (ec) fail(dir / "maps", "cannot list", ec);
}

uint64_t highest_map_generation(const fs::path& dir) {
  uint64_t n = 0;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir / "maps", ec))
    n = std::max(n, gen_number(e.path().filename().string()).value_or(0));
  if (ec) fail(dir / "maps", "cannot list", ec);
  return n;
}

// Everything under maps/ but the two kept generations' maps.
void prune(const fs::path& dir, const std::set<uint64_t>& keep) {
  std::error_code ec;
  std::vector<fs::path> doomed;
  for (const auto& e : fs::directory_iterator(dir / "maps", ec)) {
    const auto number = gen_number(e.path().filename().string());
    const bool legacy_file = !number && e.is_regular_file();
    if ((number && keep.count(*number) == 0) || (legacy_file && keep.count(0) == 0))
      doomed.push_back(e.path());
  }
  if (ec) fail(dir / "maps", "cannot list", ec);
  for (const fs::path& p : doomed) remove_checked(p);
}

}  // namespace

void save_state(const fs::path& dir, const std::vector<FusionCore::Persisted>& sensors) {
  std::error_code ec;
  fs::create_directories(dir / "maps", ec);
  if (ec) fail(dir / "maps", "cannot create", ec);
  remove_leftovers(dir);

  // A file that does not read as a state is someone's evidence: moved aside, not rotated.
  const fs::path current = dir / kCurrent;
  const fs::path previous = dir / kPrevious;
  std::optional<uint64_t> cur = readable_number(current);
  std::optional<uint64_t> prev = readable_number(previous);
  std::vector<Damaged> unreadable;
  if (!cur && fs::exists(current)) unreadable.push_back({current, std::nullopt});
  if (!prev && fs::exists(previous)) unreadable.push_back({previous, std::nullopt});
  fs::path aside;
  set_aside(dir, unreadable, aside);

  const uint64_t number =
      1 + std::max({cur.value_or(0), prev.value_or(0), highest_map_generation(dir)});
  const std::vector<std::string> map_names = write_maps(dir, number, sensors);
  // The previous generation first: a crash between the two leaves both naming the old one.
  if (cur) {
    const auto bytes = read_bytes(current);
    if (!bytes) throw std::runtime_error(current.string() + ": cannot read");
    io::write_file(previous, *bytes);
    prev = cur;
  }
  io::write_file(current, state_text(number, sensors, map_names));

  std::set<uint64_t> keep{number};
  if (prev) keep.insert(*prev);
  prune(dir, keep);
}

LoadedState load_state(const fs::path& dir) {
  LoadedState out;
  const Generation cur = read_generation(dir / kCurrent);
  if (cur.clean()) {
    out.sensors = cur.sensors;
    return out;
  }
  const Generation prev = read_generation(dir / kPrevious);
  if (!cur.exists && !prev.exists) return out;

  // Each sensor from the newest generation with a readable entry for it.
  std::map<std::string, fs::path> source;
  for (const Generation* g : {&cur, &prev}) {
    for (const FusionCore::Persisted& p : g->sensors) {
      if (!source.emplace(p.id, g->file).second) continue;
      out.sensors.push_back(p);
    }
  }
  auto fate = [&](const std::string& id) {
    const auto it = source.find(id);
    if (id.empty()) return std::string(" (lost)");
    if (it == source.end()) return " (" + id + " lost)";
    return " (" + id + " taken from " + it->second.string() + ")";
  };
  std::size_t from_prev = 0;
  for (const auto& [id, file] : source) from_prev += file == prev.file;
  const std::string fallback =
      prev.exists && prev.problem.empty()
          ? " (" + std::to_string(from_prev) + " sensors taken from " + prev.file.string() + ")"
          : " (no readable previous generation)";

  std::vector<Damaged> damaged;
  for (const Generation* g : {&cur, &prev}) {
    if (!g->exists || g->clean()) continue;
    if (!g->problem.empty()) out.problems.push_back(g->problem + (g == &cur ? fallback : ""));
    for (const EntryDamage& d : g->damaged) out.problems.push_back(d.what + fate(d.id));
    // Maps a clean generation also names stay (both files may name one generation after a
    // crash between the two renames of a save).
    const Generation& other = g == &cur ? prev : cur;
    const bool shared = other.clean() && other.number == g->number;
    damaged.push_back({g->file, shared ? std::nullopt : g->number});
  }
  if (!cur.exists) out.problems.push_back(cur.file.string() + ": missing" + fallback);
  try {
    set_aside(dir, damaged, out.set_aside);
  } catch (const std::runtime_error& e) {
    out.problems.push_back(std::string("not set aside, a save may replace it: ") + e.what());
  }
  return out;
}

}  // namespace sensornet::fusion
