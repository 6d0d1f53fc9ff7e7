#include "sensornet/bridge/web_page.hpp"

#include <fstream>
#include <sstream>
#include <stdexcept>

namespace sensornet::bridge {

std::string content_type_for(const std::string& name) {
  // The same table as cmake/embed_files.cmake, which embeds the page.
  const auto ext = std::filesystem::path(name).extension().string();
  if (ext == ".html") return "text/html; charset=utf-8";
  if (ext == ".js") return "text/javascript; charset=utf-8";
  if (ext == ".css") return "text/css; charset=utf-8";
  if (ext == ".svg") return "image/svg+xml";
  if (ext == ".png") return "image/png";
  return "application/octet-stream";
}

std::map<std::string, StaticFile> web_page_from(const std::filesystem::path& dir) {
  std::map<std::string, StaticFile> files;
  std::error_code ec;
  std::filesystem::directory_iterator it(dir, ec);
  if (ec) throw std::runtime_error("web root " + dir.string() + ": " + ec.message());
  for (const auto& entry : it) {
    if (!entry.is_regular_file()) continue;
    const std::string name = entry.path().filename().string();
    std::ifstream in(entry.path(), std::ios::binary);
    std::ostringstream body;
    body << in.rdbuf();
    if (!in) throw std::runtime_error("web root " + dir.string() + ": cannot read " + name);
    StaticFile f{content_type_for(name), body.str()};
    if (name == "index.html") files["/"] = f;
    files["/" + name] = std::move(f);
  }
  if (!files.count("/")) throw std::runtime_error("web root " + dir.string() + ": no index.html");
  return files;
}

}  // namespace sensornet::bridge
