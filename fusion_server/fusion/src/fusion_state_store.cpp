#include "sensornet/fusion/fusion_state_store.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <stdexcept>
#include <system_error>

#include "sensornet/mapping/map_io.hpp"

namespace fs = std::filesystem;

namespace sensornet::fusion {
namespace {

RegistrationState state_from(const std::string& s, const std::string& where) {
  for (RegistrationState st : {RegistrationState::kUnregistered, RegistrationState::kSearching,
                               RegistrationState::kLocked, RegistrationState::kDisplaced}) {
    if (to_string(st) == s) return st;
  }
  throw std::runtime_error(where + ": unknown state '" + s + "'");
}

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

YAML::Node pose_node(const Pose2D& p) {
  YAML::Node n(YAML::NodeType::Sequence);
  n.push_back(p.x);
  n.push_back(p.y);
  n.push_back(p.theta);
  n.SetStyle(YAML::EmitterStyle::Flow);
  return n;
}

Pose2D read_pose(const YAML::Node& n, const std::string& where) {
  if (!n.IsSequence() || n.size() != 3)
    throw std::runtime_error(where + ": expected [x, y, theta]");
  Pose2D p{n[0].as<double>(), n[1].as<double>(), n[2].as<double>()};
  if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.theta))
    throw std::runtime_error(where + ": not finite");
  return p;
}

void replace_file(const fs::path& tmp, const fs::path& final_path) {
  std::error_code ec;
  fs::rename(tmp, final_path, ec);
  if (ec) throw std::runtime_error(final_path.string() + ": cannot write: " + ec.message());
}

}  // namespace

void save_state(const fs::path& dir, const std::vector<FusionCore::Persisted>& sensors) {
  fs::create_directories(dir / "maps");
  YAML::Emitter out;
  out << YAML::BeginMap << YAML::Key << "format" << YAML::Value << "sensornet-fusion-state-1";
  out << YAML::Key << "sensors" << YAML::Value << YAML::BeginSeq;
  for (const FusionCore::Persisted& p : sensors) {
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
    if (p.map) {
      const std::string stem = file_stem(p.id);
      // map_io writes <stem>.pgm next to the YAML: both under temporary names first.
      const fs::path tmp_yaml = dir / "maps" / (stem + ".tmp.yaml");
      mapping::save_map(*p.map, tmp_yaml);
      replace_file(dir / "maps" / (stem + ".tmp.pgm"), dir / "maps" / (stem + ".pgm"));
      std::ifstream in(tmp_yaml);
      std::string yaml((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
      in.close();
      const std::string from = stem + ".tmp.pgm";
      if (const auto at = yaml.find(from); at != std::string::npos)
        yaml.replace(at, from.size(), stem + ".pgm");
      {
        std::ofstream fixed(tmp_yaml, std::ios::trunc);
        fixed << yaml;
      }
      replace_file(tmp_yaml, dir / "maps" / (stem + ".yaml"));
      n["map"] = "maps/" + stem + ".yaml";
    }
    out << n;
  }
  out << YAML::EndSeq << YAML::EndMap;
  const fs::path tmp = dir / "state.yaml.tmp";
  {
    std::ofstream f(tmp, std::ios::trunc);
    f << out.c_str() << "\n";
    if (!f) throw std::runtime_error(tmp.string() + ": cannot write");
  }
  replace_file(tmp, dir / "state.yaml");
}

std::vector<FusionCore::Persisted> load_state(const fs::path& dir) {
  const fs::path file = dir / "state.yaml";
  std::vector<FusionCore::Persisted> out;
  if (!fs::exists(file)) return out;
  YAML::Node root;
  try {
    root = YAML::LoadFile(file.string());
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(file.string() + ": " + e.what());
  }
  if (!root["format"] || root["format"].as<std::string>() != "sensornet-fusion-state-1")
    throw std::runtime_error(file.string() + ": not a sensornet fusion state (format key)");
  const YAML::Node list = root["sensors"];
  for (std::size_t i = 0; list && i < list.size(); ++i) {
    const YAML::Node n = list[i];
    const std::string where = file.string() + ": sensors[" + std::to_string(i) + "]" +
                              (n["id"] ? " (" + n["id"].as<std::string>() + ")" : std::string());
    try {
      FusionCore::Persisted p;
      if (!n["id"]) throw std::runtime_error(where + ": no id");
      p.id = n["id"].as<std::string>();
      p.state = state_from(n["state"].as<std::string>(), where);
      if (n["pose"]) {
        p.has_estimate = true;
        p.estimate.pose = read_pose(n["pose"], where + ".pose");
        const YAML::Node cov = n["covariance"];
        if (!cov || cov.size() != 9)
          throw std::runtime_error(where + ".covariance: expected 9 numbers");
        for (std::size_t k = 0; k < 9; ++k) p.estimate.covariance[k] = cov[k].as<double>();
      }
      p.fit_score = n["fit_score"] ? n["fit_score"].as<double>() : 0.0;
      p.overlap = n["overlap"] ? n["overlap"].as<double>() : 0.0;
      if (n["locked_at"]) p.locked_at = n["locked_at"].as<double>();
      if (n["guess"]) p.guess = read_pose(n["guess"], where + ".guess");
      if (n["map"]) p.map = mapping::load_map(dir / n["map"].as<std::string>());
      if (p.map) p.map->map_id = p.id;
      out.push_back(std::move(p));
    } catch (const YAML::Exception& e) {
      throw std::runtime_error(where + ": " + e.what());
    } catch (const mapping::MapFileError& e) {
      throw std::runtime_error(where + ": " + e.what());
    }
  }
  return out;
}

}  // namespace sensornet::fusion
