#include "sensornet/bridge/foxglove_server.hpp"

#include <spdlog/spdlog.h>

#include <array>
#include <atomic>
#include <boost/asio.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <cstring>
#include <deque>
#include <map>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <thread>

namespace sensornet::bridge {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
using tcp = asio::ip::tcp;
using Json = nlohmann::json;

namespace {

constexpr std::string_view kSubprotocol = "foxglove.websocket.v1";
constexpr uint8_t kMessageData = 0x01;

// Whether a Sec-WebSocket-Protocol list ("a, b") offers the protocol.
bool offers(std::string_view list, std::string_view protocol) {
  while (!list.empty()) {
    const auto comma = list.find(',');
    std::string_view item = list.substr(0, comma);
    while (!item.empty() && item.front() == ' ') item.remove_prefix(1);
    while (!item.empty() && item.back() == ' ') item.remove_suffix(1);
    if (item == protocol) return true;
    if (comma == std::string_view::npos) break;
    list.remove_prefix(comma + 1);
  }
  return false;
}

struct Latched {
  uint64_t time_ns = 0;
  std::shared_ptr<const std::vector<uint8_t>> payload;
};

}  // namespace

void ServerOptions::validate() const {
  if (name.empty()) throw std::invalid_argument("bridge.name: must not be empty");
  if (client_queue_bytes < (1u << 20))
    throw std::invalid_argument("bridge.client_queue_bytes: must be >= 1 MiB (a map's size)");
}

class Session;

// Everything below lives on the io thread; the public methods post to it.
// Owned by the FoxgloveServer alone: its io_context holds the sessions' pending operations, and
// each session points back here (no ownership both ways, so that nothing outlives it).
struct FoxgloveServer::Impl {
  explicit Impl(ServerOptions o) : options(std::move(o)), acceptor(io) {}

  ServerOptions options;
  asio::io_context io;
  tcp::acceptor acceptor;
  std::thread thread;
  std::atomic<uint32_t> next_channel{1};
  std::map<uint32_t, ChannelInfo> channels;
  std::map<uint32_t, std::map<std::string, Latched>> latched;
  std::vector<std::weak_ptr<Session>> sessions;
  std::atomic<uint64_t> accepted{0}, connected{0}, refused{0}, closed_bad{0}, sent{0}, dropped{0},
      subscriptions{0}, http_requests{0};

  void accept();
  Json advertise(const std::vector<uint32_t>& ids) const;
  std::vector<std::shared_ptr<Session>> live_sessions();
};

class Session : public std::enable_shared_from_this<Session> {
 public:
  Session(tcp::socket socket, FoxgloveServer::Impl* server)
      : ws_(std::move(socket)), server_(server) {}

  void start() {
    http::async_read(
        ws_.next_layer(), buffer_, request_,
        [self = shared_from_this()](beast::error_code ec, std::size_t) { self->on_request(ec); });
  }

  // The io thread only, from here on.
  void send_text(const Json& j) {
    auto text = std::make_shared<const std::string>(j.dump());
    queue_.push_back({false, {}, nullptr, text});
    write_next();
  }

  void send_message(uint32_t channel, uint64_t time_ns,
                    const std::shared_ptr<const std::vector<uint8_t>>& payload) {
    for (const auto& [sub, ch] : subscriptions_)
      if (ch == channel) enqueue(sub, time_ns, payload);
    write_next();
  }

  bool open() const { return open_; }

  // After the write in flight, if one is (Beast allows one write operation at a time, and a
  // close is one).
  void close(websocket::close_code code, const std::string& why) {
    if (!open_) return;
    open_ = false;
    close_reason_ = websocket::close_reason(code, why);
    if (!writing_) send_close();
  }

 private:
  struct Frame {
    bool binary;
    std::array<uint8_t, 13> header;
    std::shared_ptr<const std::vector<uint8_t>> payload;
    std::shared_ptr<const std::string> text;
  };

  void enqueue(uint32_t sub, uint64_t time_ns,
               const std::shared_ptr<const std::vector<uint8_t>>& payload) {
    if (queued_bytes_ + payload->size() > server_->options.client_queue_bytes) {
      ++server_->dropped;
      if (dropped_++ == 0)
        spdlog::warn("client {} reads too slowly: dropping messages for it ({} bytes waiting)",
                     peer_, queued_bytes_);
      return;
    }
    Frame f{true, {}, payload, nullptr};
    f.header[0] = kMessageData;
    std::memcpy(&f.header[1], &sub, 4);  // little-endian hosts only (x86, arm64)
    std::memcpy(&f.header[5], &time_ns, 8);
    queued_bytes_ += payload->size();
    queue_.push_back(std::move(f));
  }

  void on_request(beast::error_code ec) {
    if (!ec && !websocket::is_upgrade(request_)) {
      serve_file();
      return;
    }
    if (ec || !offers(std::string(request_[http::field::sec_websocket_protocol]), kSubprotocol)) {
      ++server_->refused;
      beast::error_code ignore;
      ws_.next_layer().socket().shutdown(tcp::socket::shutdown_both, ignore);
      return;
    }
    // One frame per message, written in one gather write: Beast's default cuts a message into
    // frames of its 4 kB buffer, each its own write, which made a 1 MB map cost 3-7x the
    // time and 7x the CPU (bench/ws_libs, docs/benchmarks.md).
    ws_.auto_fragment(false);
    ws_.set_option(websocket::stream_base::decorator([](websocket::response_type& res) {
      res.set(http::field::sec_websocket_protocol, std::string(kSubprotocol));
      res.set(http::field::server, "sensornet-bridge");
    }));
    ws_.async_accept(request_,
                     [self = shared_from_this()](beast::error_code e) { self->on_accept(e); });
  }

  // A plain HTTP request: one of the server's files, then the connection is closed (a page's
  // few files do not need keep-alive, and a closed connection holds nothing).
  void serve_file() {
    ++server_->http_requests;
    auto res = std::make_shared<http::response<http::string_body>>();
    res->version(request_.version());
    res->set(http::field::server, "sensornet-bridge");
    res->keep_alive(false);
    const bool get = request_.method() == http::verb::get;
    const bool head = request_.method() == http::verb::head;
    std::string target(request_.target());
    target = target.substr(0, target.find('?'));
    const auto f = server_->options.files.find(target);
    if (!get && !head) {
      res->result(http::status::method_not_allowed);
      res->set(http::field::allow, "GET, HEAD");
      res->set(http::field::content_type, "text/plain");
      res->body() = "405: only GET and HEAD\n";
    } else if (f == server_->options.files.end()) {
      res->result(http::status::not_found);
      res->set(http::field::content_type, "text/plain");
      res->body() = "404: " + target + " is not served here\n";
    } else {
      res->result(http::status::ok);
      res->set(http::field::content_type, f->second.content_type);
      // Always the running bridge's page: a browser must not keep one of another version.
      res->set(http::field::cache_control, "no-cache");
      res->body() = f->second.body;
    }
    res->prepare_payload();
    if (head) res->body().clear();  // prepare_payload set the length of the GET's body
    http::async_write(
        ws_.next_layer(), *res, [self = shared_from_this(), res](beast::error_code, std::size_t) {
          beast::error_code ignore;
          self->ws_.next_layer().socket().shutdown(tcp::socket::shutdown_both, ignore);
        });
  }

  void on_accept(beast::error_code ec) {
    if (ec) {
      ++server_->refused;
      return;
    }
    open_ = true;
    beast::error_code ignore;
    const auto remote = ws_.next_layer().socket().remote_endpoint(ignore);
    peer_ = remote.address().to_string() + ":" + std::to_string(remote.port());
    spdlog::info("client {} connected", peer_);
    ++server_->accepted;
    ++server_->connected;
    server_->sessions.push_back(weak_from_this());
    send_text({{"op", "serverInfo"},
               {"name", server_->options.name},
               {"capabilities", Json::array()},
               {"supportedEncodings", Json::array()},
               {"metadata", Json::object()},
               {"sessionId", std::to_string(server_->accepted.load())}});
    std::vector<uint32_t> ids;
    for (const auto& [id, c] : server_->channels) ids.push_back(id);
    if (!ids.empty()) send_text(server_->advertise(ids));
    read();
  }

  void read() {
    ws_.async_read(
        in_, [self = shared_from_this()](beast::error_code ec, std::size_t) { self->on_read(ec); });
  }

  void on_read(beast::error_code ec) {
    if (ec) {
      gone(ec);
      return;
    }
    const bool text = ws_.got_text();
    const std::string data = beast::buffers_to_string(in_.data());
    in_.consume(in_.size());
    if (!text || !handle(data)) {
      ++server_->closed_bad;
      spdlog::warn("client {} sent what the protocol does not know: closed", peer_);
      close(websocket::close_code::policy_error, "not foxglove.websocket.v1");
      gone();
      return;
    }
    read();
  }

  // A client's request; false for anything the protocol does not know.
  bool handle(const std::string& data) {
    const Json j = Json::parse(data, nullptr, false);
    if (j.is_discarded() || !j.is_object() || !j.contains("op") || !j["op"].is_string())
      return false;
    const std::string op = j["op"];
    try {
      if (op == "subscribe") {
        for (const Json& s : j.at("subscriptions")) {
          const auto sub = s.at("id").get<uint32_t>();
          const auto channel = s.at("channelId").get<uint32_t>();
          if (!server_->channels.count(channel)) {
            status(2, "subscribe: no channel " + std::to_string(channel));
            continue;
          }
          if (subscriptions_.emplace(sub, channel).second) ++server_->subscriptions;
          subscriptions_[sub] = channel;
          // What a latched channel holds, at once (to this subscription only).
          const auto l = server_->latched.find(channel);
          if (l == server_->latched.end()) continue;
          for (const auto& [key, m] : l->second) enqueue(sub, m.time_ns, m.payload);
          write_next();
        }
        return true;
      }
      if (op == "unsubscribe") {
        for (const Json& id : j.at("subscriptionIds"))
          server_->subscriptions -= subscriptions_.erase(id.get<uint32_t>());
        return true;
      }
    } catch (const Json::exception&) {
      return false;  // a known op with the wrong shape
    }
    // An op of a capability this server does not announce (a newer client's): said, not fatal.
    status(1, "op '" + op + "' is not supported by sensornet-bridge");
    return true;
  }

  void status(int level, const std::string& message) {
    send_text({{"op", "status"}, {"level", level}, {"message", message}});
  }

  void write_next() {
    if (writing_ || queue_.empty() || !open_) return;
    writing_ = true;
    Frame& f = queue_.front();
    auto done = [self = shared_from_this()](beast::error_code ec, std::size_t) {
      self->on_write(ec);
    };
    ws_.binary(f.binary);
    if (f.binary) {
      ws_.async_write(
          std::array<asio::const_buffer, 2>{asio::buffer(f.header), asio::buffer(*f.payload)},
          std::move(done));
    } else {
      ws_.async_write(asio::buffer(*f.text), std::move(done));
    }
  }

  void on_write(beast::error_code ec) {
    writing_ = false;
    if (ec) {
      gone(ec);
      return;
    }
    const Frame& f = queue_.front();
    if (f.binary) {
      queued_bytes_ -= f.payload->size();
      ++server_->sent;
    }
    queue_.pop_front();
    if (!open_) {
      send_close();
      return;
    }
    write_next();
  }

  void send_close() {
    if (close_sent_) return;
    close_sent_ = true;
    ws_.async_close(close_reason_, [self = shared_from_this()](beast::error_code) {});
  }

  void gone(const beast::error_code& why = {}) {
    if (counted_gone_) return;
    counted_gone_ = true;
    server_->subscriptions -= subscriptions_.size();
    subscriptions_.clear();
    spdlog::info("client {} gone{} ({} messages dropped for it)", peer_,
                 why ? ": " + why.message() : std::string(), dropped_);
    open_ = false;
    if (server_->connected > 0) --server_->connected;
  }

  websocket::stream<beast::tcp_stream> ws_;
  FoxgloveServer::Impl* server_;  // outlives every session (see Impl)
  beast::flat_buffer buffer_;
  http::request<http::string_body> request_;
  beast::flat_buffer in_;
  std::map<uint32_t, uint32_t> subscriptions_;  // subscription id -> channel
  std::deque<Frame> queue_;
  std::size_t queued_bytes_ = 0;
  bool writing_ = false;
  bool open_ = false;
  bool counted_gone_ = false;
  bool close_sent_ = false;
  std::string peer_;
  uint64_t dropped_ = 0;
  websocket::close_reason close_reason_;
};

void FoxgloveServer::Impl::accept() {
  acceptor.async_accept([this](beast::error_code ec, tcp::socket socket) {
    if (ec) return;  // closed: the server is stopping
    std::make_shared<Session>(std::move(socket), this)->start();
    accept();
  });
}

Json FoxgloveServer::Impl::advertise(const std::vector<uint32_t>& ids) const {
  Json list = Json::array();
  for (const uint32_t id : ids) {
    const ChannelInfo& c = channels.at(id);
    list.push_back({{"id", id},
                    {"topic", c.topic},
                    {"encoding", c.encoding},
                    {"schemaName", c.schema_name},
                    {"schema", c.schema},
                    {"schemaEncoding", c.schema_encoding}});
  }
  return {{"op", "advertise"}, {"channels", list}};
}

std::vector<std::shared_ptr<Session>> FoxgloveServer::Impl::live_sessions() {
  std::vector<std::shared_ptr<Session>> out;
  std::erase_if(sessions, [&](const std::weak_ptr<Session>& w) {
    auto s = w.lock();
    if (!s || !s->open()) return true;
    out.push_back(std::move(s));
    return false;
  });
  return out;
}

FoxgloveServer::FoxgloveServer(ServerOptions options)
    : impl_(std::make_unique<Impl>((options.validate(), std::move(options)))) {
  Impl& im = *impl_;
  beast::error_code ec;
  const auto address = asio::ip::make_address(im.options.address, ec);
  if (ec) throw std::runtime_error("bridge: address '" + im.options.address + "': " + ec.message());
  const tcp::endpoint at(address, im.options.port);
  im.acceptor.open(at.protocol(), ec);
  if (!ec) im.acceptor.set_option(asio::socket_base::reuse_address(true), ec);
  if (!ec) im.acceptor.bind(at, ec);
  if (!ec) im.acceptor.listen(asio::socket_base::max_listen_connections, ec);
  if (ec) {
    throw std::runtime_error("bridge: cannot listen on " + im.options.address + ":" +
                             std::to_string(im.options.port) + ": " + ec.message());
  }
  im.accept();
  im.thread = std::thread([impl = impl_.get()] { impl->io.run(); });
}

FoxgloveServer::~FoxgloveServer() {
  asio::post(impl_->io, [impl = impl_.get()] {
    beast::error_code ignore;
    impl->acceptor.close(ignore);
    for (auto& s : impl->live_sessions()) s->close(websocket::close_code::going_away, "stopping");
  });
  // The closes have a moment on the io thread; then it stops whatever is left.
  asio::post(impl_->io, [impl = impl_.get()] { impl->io.stop(); });
  if (impl_->thread.joinable()) impl_->thread.join();
}

uint16_t FoxgloveServer::port() const { return impl_->acceptor.local_endpoint().port(); }

uint32_t FoxgloveServer::add_channel(const ChannelInfo& channel) {
  const uint32_t id = impl_->next_channel++;
  asio::post(impl_->io, [impl = impl_.get(), id, channel] {
    impl->channels[id] = channel;
    if (channel.latched) impl->latched[id];
    const Json ad = impl->advertise({id});
    for (auto& s : impl->live_sessions()) s->send_text(ad);
  });
  return id;
}

void FoxgloveServer::publish(uint32_t channel, uint64_t time_ns,
                             std::shared_ptr<const std::vector<uint8_t>> payload,
                             const std::string& key) {
  asio::post(impl_->io, [impl = impl_.get(), channel, time_ns, payload = std::move(payload), key] {
    const auto l = impl->latched.find(channel);
    if (l != impl->latched.end()) l->second[key] = {time_ns, payload};
    for (auto& s : impl->live_sessions()) s->send_message(channel, time_ns, payload);
  });
}

uint64_t FoxgloveServer::subscriptions() const { return impl_->subscriptions.load(); }

ServerStats FoxgloveServer::stats() const {
  const Impl& im = *impl_;
  ServerStats s;
  s.clients_accepted = im.accepted.load();
  s.clients_connected = im.connected.load();
  s.clients_refused = im.refused.load();
  s.http_requests = im.http_requests.load();
  s.clients_closed_bad = im.closed_bad.load();
  s.frames_sent = im.sent.load();
  s.frames_dropped = im.dropped.load();
  s.channels = im.next_channel.load() - 1;
  return s;
}

}  // namespace sensornet::bridge
