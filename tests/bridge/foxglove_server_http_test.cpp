// The Foxglove server's plain HTTP side (the browser page's files): a GET of a file answers it
// with its type, HEAD its headers only, an unknown path 404, another method 405; each answer
// closes its connection and is counted; the WebSocket side is not disturbed by them.

#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <string>

#include "sensornet/bridge/foxglove_server.hpp"
#include "sensornet/bridge/web_page.hpp"

namespace sensornet {
namespace {

// One request on a fresh connection; everything the server sent until it closed.
std::string request(uint16_t port, const std::string& text) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  EXPECT_GE(fd, 0);
  sockaddr_in at{};
  at.sin_family = AF_INET;
  at.sin_port = htons(port);
  at.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  EXPECT_EQ(::connect(fd, reinterpret_cast<const sockaddr*>(&at), sizeof at), 0);
  EXPECT_EQ(::send(fd, text.data(), text.size(), 0), static_cast<ssize_t>(text.size()));
  std::string out;
  char buf[4096];
  for (ssize_t n; (n = ::recv(fd, buf, sizeof buf, 0)) > 0;)
    out.append(buf, static_cast<size_t>(n));
  ::close(fd);
  return out;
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
