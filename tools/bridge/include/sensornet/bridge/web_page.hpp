#pragma once
// The browser page the bridge serves beside the WebSocket (tools/bridge/web/: plain HTML, CSS
// and JavaScript over the same foxglove.websocket.v1 connection, docs/foxglove.md#the-page).
// Embedded in the binary at build time, since a device has no source tree; read from a folder
// instead when someone works on the page (--web-root).

#include <filesystem>
#include <map>
#include <string>

#include "sensornet/bridge/foxglove_server.hpp"

namespace sensornet::bridge {

// The page as built into this binary: "/" and "/index.html", "/app.js", ...
std::map<std::string, StaticFile> embedded_web_page();

// Every regular file of `dir` at "/<name>", index.html also at "/". Throws
// std::runtime_error naming the folder when it cannot be read or holds no index.html.
std::map<std::string, StaticFile> web_page_from(const std::filesystem::path& dir);

// The Content-Type a file is served with, by its name's extension.
std::string content_type_for(const std::string& name);

}  // namespace sensornet::bridge
