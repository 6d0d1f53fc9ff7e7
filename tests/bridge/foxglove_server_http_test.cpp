// The Foxglove server's plain HTTP side (the browser page's files): a GET of a file answers it
// with its type, HEAD its headers only, an unknown path 404, another method 405; each answer
// closes its connection and is counted; the WebSocket side is not disturbed by them. And on
// the WebSocket side, read frame by frame: a map goes out as one frame (Beast's default
// auto_fragment would cut it into frames of 4 kB, 3-7x slower: bench/ws_libs).

#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "sensornet/bridge/foxglove_server.hpp"
#include "sensornet/bridge/web_page.hpp"

namespace sensornet {
namespace {

int connect_to(uint16_t port) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  EXPECT_GE(fd, 0);
  sockaddr_in at{};
  at.sin_family = AF_INET;
  at.sin_port = htons(port);
  at.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  EXPECT_EQ(::connect(fd, reinterpret_cast<const sockaddr*>(&at), sizeof at), 0);
  return fd;
}

// One request on a fresh connection; everything the server sent until it closed.
std::string request(uint16_t port, const std::string& text) {
  const int fd = connect_to(port);
  EXPECT_EQ(::send(fd, text.data(), text.size(), 0), static_cast<ssize_t>(text.size()));
  std::string out;
  char buf[4096];
  for (ssize_t n; (n = ::recv(fd, buf, sizeof buf, 0)) > 0;)
    out.append(buf, static_cast<size_t>(n));
  ::close(fd);
  return out;
}

// Exactly n bytes (false if the connection closed first).
bool read_exact(int fd, uint8_t* out, std::size_t n) {
  for (std::size_t got = 0; got < n;) {
    const ssize_t r = ::recv(fd, out + got, n - got, 0);
    if (r <= 0) return false;
    got += static_cast<std::size_t>(r);
  }
  return true;
}

// One WebSocket frame as RFC 6455 puts it on the wire (server frames are not masked).
struct Frame {
  bool fin = false;
  int opcode = -1;
  std::vector<uint8_t> payload;
};

Frame read_frame(int fd) {
  Frame f;
  uint8_t h[2];
  if (!read_exact(fd, h, 2)) return f;
  f.fin = (h[0] & 0x80) != 0;
  f.opcode = h[0] & 0x0f;
  uint64_t len = h[1] & 0x7f;
  if (len >= 126) {
    uint8_t ext[8];
    const std::size_t n = len == 126 ? 2 : 8;
    if (!read_exact(fd, ext, n)) return {};
    len = 0;
    for (std::size_t i = 0; i < n; ++i) len = len << 8 | ext[i];
  }
  f.payload.resize(len);
  if (!read_exact(fd, f.payload.data(), len)) return {};
  return f;
}

// A client's text frame: masked, as RFC 6455 requires of clients (a zero mask is a mask).
void send_text(int fd, const std::string& text) {
  std::vector<uint8_t> f = {0x81};
  if (text.size() < 126) {
    f.push_back(static_cast<uint8_t>(0x80 | text.size()));
  } else {
    f.push_back(0x80 | 126);
    f.push_back(static_cast<uint8_t>(text.size() >> 8));
    f.push_back(static_cast<uint8_t>(text.size() & 0xff));
  }
  f.insert(f.end(), {0, 0, 0, 0});
  f.insert(f.end(), text.begin(), text.end());
  ASSERT_EQ(::send(fd, f.data(), f.size(), 0), static_cast<ssize_t>(f.size()));
}

std::string get(uint16_t port, const std::string& method, const std::string& path) {
  return request(port, method + " " + path + " HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n");
}

TEST(FoxgloveServerHttp, ServesItsFilesAndRefusesTheRestNamingWhy) {
  bridge::ServerOptions o;
  o.port = 0;
  o.files["/"] = {"text/html; charset=utf-8", "<html>page</html>"};
  o.files["/app.js"] = {"text/javascript; charset=utf-8", "let x = 1;"};
  bridge::FoxgloveServer server(o);

  const std::string page = get(server.port(), "GET", "/?ws=ws://127.0.0.1:1");
  EXPECT_EQ(page.rfind("HTTP/1.1 200 OK\r\n", 0), 0U) << page;
  EXPECT_NE(page.find("Content-Type: text/html; charset=utf-8\r\n"), std::string::npos) << page;
  EXPECT_NE(page.find("Cache-Control: no-cache\r\n"), std::string::npos) << page;
  EXPECT_EQ(page.substr(page.size() - 17), "<html>page</html>");

  const std::string js = get(server.port(), "GET", "/app.js");
  EXPECT_NE(js.find("Content-Type: text/javascript"), std::string::npos) << js;
  EXPECT_EQ(js.substr(js.size() - 10), "let x = 1;");

  const std::string head = get(server.port(), "HEAD", "/app.js");
  EXPECT_EQ(head.rfind("HTTP/1.1 200 OK\r\n", 0), 0U) << head;
  EXPECT_NE(head.find("Content-Length: 10\r\n"), std::string::npos) << head;
  EXPECT_EQ(head.find("let x"), std::string::npos) << head;

  const std::string missing = get(server.port(), "GET", "/secret.txt");
  EXPECT_EQ(missing.rfind("HTTP/1.1 404 Not Found\r\n", 0), 0U) << missing;
  EXPECT_NE(missing.find("/secret.txt is not served here"), std::string::npos) << missing;

  const std::string post = get(server.port(), "POST", "/");
  EXPECT_EQ(post.rfind("HTTP/1.1 405 Method Not Allowed\r\n", 0), 0U) << post;
  EXPECT_NE(post.find("Allow: GET, HEAD\r\n"), std::string::npos) << post;

  // Garbage that is not HTTP: the connection closes, the server goes on.
  request(server.port(), std::string("\x16\x03\x01\x02\x00\x01", 6));
  EXPECT_EQ(get(server.port(), "GET", "/").rfind("HTTP/1.1 200 OK", 0), 0U);

  const bridge::ServerStats s = server.stats();
  EXPECT_EQ(s.http_requests, 6U);
  EXPECT_EQ(s.clients_accepted, 0U);  // none of them was a WebSocket client
}

TEST(FoxgloveServerFrames, AMapGoesOutAsOneFrame) {
  bridge::ServerOptions o;
  o.port = 0;
  bridge::FoxgloveServer server(o);
  const uint32_t channel =
      server.add_channel({"/map", "cdr", "nav_msgs/msg/OccupancyGrid", "", "ros2msg", true});
  const auto map = std::make_shared<const std::vector<uint8_t>>(1u << 20, uint8_t{7});
  server.publish(channel, 42, map, "fusion");  // latched: a later subscriber gets it at once

  const int fd = connect_to(server.port());
  const std::string handshake =
      "GET / HTTP/1.1\r\nHost: 127.0.0.1\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n"
      "Sec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\nSec-WebSocket-Version: 13\r\n"
      "Sec-WebSocket-Protocol: foxglove.websocket.v1\r\n\r\n";
  ASSERT_EQ(::send(fd, handshake.data(), handshake.size(), 0),
            static_cast<ssize_t>(handshake.size()));
  std::string response;
  for (uint8_t c; response.find("\r\n\r\n") == std::string::npos && read_exact(fd, &c, 1);)
    response += static_cast<char>(c);
  ASSERT_EQ(response.rfind("HTTP/1.1 101", 0), 0U) << response;

  // serverInfo, then the advertise that names the channel; subscribe to it.
  bool advertised = false;
  while (!advertised) {
    const Frame f = read_frame(fd);
    ASSERT_EQ(f.opcode, 1) << "a text frame before the subscription";
    const auto j = nlohmann::json::parse(f.payload.begin(), f.payload.end());
    advertised = j["op"] == "advertise" && j["channels"][0]["id"] == channel;
  }
  send_text(fd, R"({"op":"subscribe","subscriptions":[{"id":5,"channelId":)" +
                    std::to_string(channel) + "}]}");
  const Frame data = read_frame(fd);
  ::close(fd);
  EXPECT_EQ(data.opcode, 2);  // binary
  EXPECT_TRUE(data.fin) << "the map was cut into frames: the first holds " << data.payload.size()
                        << " bytes";
  ASSERT_EQ(data.payload.size(), 13 + map->size());  // MessageData header + the map, whole
  EXPECT_EQ(data.payload[0], 0x01);
  EXPECT_EQ(data.payload[1], 5);  // our subscription id, little-endian
  EXPECT_EQ(data.payload.back(), 7);
}

TEST(WebPage, TheBuiltInPageHasItsIndexAndEveryFileItLoads) {
  const auto files = bridge::embedded_web_page();
  ASSERT_TRUE(files.count("/")) << "no index.html embedded";
  EXPECT_EQ(files.at("/").body, files.at("/index.html").body);
  EXPECT_EQ(files.at("/").content_type, "text/html; charset=utf-8");
  // Every script and stylesheet the page names is served too.
  const std::string& html = files.at("/").body;
  for (const std::string attr : {"src=\"", "href=\""}) {
    for (auto at = html.find(attr); at != std::string::npos; at = html.find(attr, at + 1)) {
      const auto start = at + attr.size();
      const std::string name = html.substr(start, html.find('"', start) - start);
      if (name.rfind("data:", 0) == 0) continue;  // inline (the empty icon)
      if (name.find("://") != std::string::npos) {
        ADD_FAILURE() << "the page loads " << name << " from elsewhere (the machine is offline)";
        continue;
      }
      EXPECT_TRUE(files.count("/" + name)) << name << " is named by index.html but not embedded";
    }
  }
}

TEST(WebPage, AFolderWithoutAnIndexIsRefusedNamingIt) {
  const auto dir = std::filesystem::temp_directory_path() / "sensornet_web_page_test";
  std::filesystem::create_directories(dir);
  try {
    bridge::web_page_from(dir);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(dir.string()), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("no index.html"), std::string::npos) << e.what();
  }
  EXPECT_THROW(bridge::web_page_from(dir / "absent"), std::runtime_error);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace sensornet
