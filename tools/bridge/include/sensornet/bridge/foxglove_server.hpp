#pragma once
// A server of the Foxglove WebSocket protocol (foxglove.websocket.v1, the protocol Foxglove
// and Lichtblick open live connections with): serverInfo and advertise on connect,
// subscribe/unsubscribe, one binary MessageData frame per message (0x01, subscription id,
// receive time, payload). Latched channels keep their newest message per key (as a DDS
// topic keeps one per instance) and give them to a new subscriber at once. Each client has
// a bounded queue: a client that reads too slowly loses message frames (counted), never
// the others' time. A client that sends what the protocol does not know is closed. No DDS:
// the bridge (bridge.hpp) feeds it. Boost.Beast over Asio, on a thread of its own.
// The same port answers plain HTTP GETs with the files it was given (the browser page,
// web_page.hpp), so a browser needs nothing but the address.

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace sensornet::bridge {

// A file served over plain HTTP at its path ("/", "/app.js").
struct StaticFile {
  std::string content_type;  // e.g. "text/html; charset=utf-8"
  std::string body;
};

struct ServerOptions {
  std::string address = "127.0.0.1";
  uint16_t port = 8765;  // 0: any free port (port() says which)
  std::string name = "sensornet-bridge";
  // Bytes of message frames a client may have waiting; past them, new ones are dropped for
  // it. A global map is ~1 MB: this holds a few seconds of everything at the demo's rates.
  std::size_t client_queue_bytes = 64u << 20;
  // Path -> file, answered to GET and HEAD; any other path is 404, any other method 405.
  std::map<std::string, StaticFile> files;
  void validate() const;  // throws std::invalid_argument naming the field
};

struct ChannelInfo {
  std::string topic;
  std::string encoding;         // the messages': "cdr"
  std::string schema_name;      // e.g. "nav_msgs/msg/OccupancyGrid"
  std::string schema;           // its text
  std::string schema_encoding;  // "ros2msg", "omgidl"
  bool latched = false;
};

struct ServerStats {
  uint64_t clients_accepted = 0;
  uint64_t clients_connected = 0;
  uint64_t clients_refused = 0;     // handshakes without the protocol, or broken
  uint64_t http_requests = 0;       // plain HTTP requests answered (files, 404, 405)
  uint64_t clients_closed_bad = 0;  // closed for sending what the protocol does not know
  uint64_t frames_sent = 0;
  uint64_t frames_dropped = 0;  // queued past a client's client_queue_bytes
  uint64_t channels = 0;
};

class FoxgloveServer {
 public:
  // Listens at once; throws std::runtime_error naming the address when it cannot.
  explicit FoxgloveServer(ServerOptions options);
  ~FoxgloveServer();  // closes every connection
  FoxgloveServer(const FoxgloveServer&) = delete;
  FoxgloveServer& operator=(const FoxgloveServer&) = delete;

  uint16_t port() const;

  // Thread-safe. A new channel, advertised to every client now connected and every later one.
  uint32_t add_channel(const ChannelInfo& channel);
  // Thread-safe. `key`: a latched channel keeps one message per key.
  void publish(uint32_t channel, uint64_t time_ns,
               std::shared_ptr<const std::vector<uint8_t>> payload, const std::string& key = "");
  ServerStats stats() const;
  // Thread-safe: subscriptions held by all clients. 0: a message of a channel that is not
  // latched would go nowhere (the bridge then spares itself encoding it).
  uint64_t subscriptions() const;

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace sensornet::bridge
