// WebSocket libraries as the server of sensornet-bridge's workload, in one run: Boost.Beast
// (what tools/bridge/src/foxglove_server.cpp uses: the baseline) against websocketpp 0.8.2
// and libwebsockets 4.1.6 (Debian 12's).
//
//   sensornet-ws-libs-bench [--runs 5] [--quick] [--beast-client] [--verbose]
//
// The workload is the bridge's: one server thread sends binary frames (the 13-byte Foxglove
// MessageData header + a payload shared by every client) to several clients, each with a
// bounded queue of its own. Only the server differs between the rows: the clients are the
// same for every library, all on one thread of their own (the machine has 2 cores: one for
// the server thread, one for the clients); Beast does their handshakes.
//  - Throughput: every client gets a fixed number of frames, as fast as the server sends
//    them, for 1 and 8 clients and payloads of 3 kB (a scan) and 1 MB (a global map).
//    Messages/s and MB/s are what all clients together received; MB = 10^6 bytes of
//    header + payload. Server CPU is the server thread's CPU time (user + system, the
//    thread's CPU clock, the same counter as getrusage(RUSAGE_THREAD)), per MB sent: it
//    includes the kernel's loopback TCP work done inside that thread's send calls (the
//    copy into the receiver's socket, waking it). The clients read raw frames by default
//    (FrameCounter: its cost hardly depends on a server's framing, so the figures are the
//    server's); --beast-client makes them Beast websocket streams (a real client's work).
//  - Latency: round trip of a small text frame (client sends, server echoes), one client
//    per server, the servers in turn by blocks of 100 back-to-back round trips.
// Each figure is the median of --runs repetitions; the libraries alternate within a
// repetition, so that a slow moment of the machine is spread over all of them.
//
// Build: websocketpp 0.8.2's headers do not compile as C++20 (template-id constructors,
// rejected since DR 2237 / GCC 11), so its server is this same file compiled a second time,
// as C++17, with SENSORNET_WS_LIBS_WEBSOCKETPP_PART defined (CMakeLists.txt does it). The two
// parts share only the declarations up to the first #if below. The main part takes
// SENSORNET_WS_LIBS_HAVE_WEBSOCKETPP / SENSORNET_WS_LIBS_HAVE_LWS for the libraries found.

#include <pthread.h>
#include <time.h>

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <memory>
#include <thread>
#include <vector>

namespace sensornet::bench {

inline constexpr const char* kSubprotocol = "foxglove.websocket.v1";
inline constexpr std::size_t kHeaderBytes = 13;  // 0x01, subscription id, receive time

// The bridge's MessageData header. Its time field carries the frame's sequence number here,
// so that the client can check that every frame came, in order.
inline void write_header(uint8_t* out, uint32_t subscription, uint64_t seq) {
  out[0] = 0x01;
  std::memcpy(out + 1, &subscription, 4);  // little-endian hosts, as the bridge
  std::memcpy(out + 5, &seq, 8);
}

inline double clock_seconds(clockid_t clock) {
  timespec t{};
  clock_gettime(clock, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// The CPU clock of a thread, so that it can be read from another one.
inline clockid_t cpu_clock_of(std::thread& t) {
  clockid_t c{};
  pthread_getcpuclockid(t.native_handle(), &c);
  return c;
}

// One library's server: a thread of its own, echoing text frames, streaming binary ones.
class WsServer {
 public:
  virtual ~WsServer() = default;
  virtual uint16_t port() const = 0;
  virtual std::size_t open_connections() const = 0;
  // From any thread: every open connection gets `count` frames of header + *payload, with at
  // most `window` of them waiting (queued or being written) at a time, as a bounded client
  // queue of the bridge's. The payload is shared, never copied by the caller.
  virtual void stream(std::shared_ptr<const std::vector<uint8_t>> payload, uint32_t count,
                      std::size_t window) = 0;
  virtual double cpu_seconds() const = 0;  // the server thread's, since it started
};

std::unique_ptr<WsServer> make_websocketpp_server();

}  // namespace sensornet::bench

#if defined(SENSORNET_WS_LIBS_WEBSOCKETPP_PART)
// ===================================================================== websocketpp (C++17)

#include <websocketpp/config/asio_no_tls.hpp>
#include <websocketpp/server.hpp>

#include <atomic>
#include <map>

namespace sensornet::bench {
namespace {

using Endpoint = websocketpp::server<websocketpp::config::asio>;
using Message = websocketpp::config::asio::message_type;
namespace frame = websocketpp::frame;

// The plain config (its locks included: what users of websocketpp get), logging off.
class WebsocketppServer final : public WsServer {
 public:
  WebsocketppServer() {
    ep_.clear_access_channels(websocketpp::log::alevel::all);
    ep_.clear_error_channels(websocketpp::log::elevel::all);
    ep_.init_asio();
    ep_.set_reuse_addr(true);
    // As for every server here (libwebsockets does it by itself): no Nagle delay.
    ep_.set_socket_init_handler([](websocketpp::connection_hdl, boost::asio::ip::tcp::socket& s) {
      boost::system::error_code ignore;
      s.set_option(boost::asio::ip::tcp::no_delay(true), ignore);
    });
    ep_.set_validate_handler([this](websocketpp::connection_hdl h) { return validate(h); });
    ep_.set_open_handler([this](websocketpp::connection_hdl h) {
      auto c = std::make_shared<Conn>();
      c->hdl = h;
      c->subscription = ++next_subscription_;
      conns_[h] = std::move(c);
      ++open_;
    });
    ep_.set_close_handler([this](websocketpp::connection_hdl h) {
      if (conns_.erase(h) > 0) --open_;
    });
    ep_.set_message_handler([this](websocketpp::connection_hdl h, Endpoint::message_ptr m) {
      if (m->get_opcode() != frame::opcode::text) return;
      websocketpp::lib::error_code ignore;
      ep_.send(h, m->get_payload(), m->get_opcode(), ignore);  // the usual echo
    });
    ep_.listen(boost::asio::ip::tcp::endpoint(boost::asio::ip::make_address("127.0.0.1"), 0));
    ep_.start_accept();
    websocketpp::lib::asio::error_code ec;
    port_ = ep_.get_local_endpoint(ec).port();
    thread_ = std::thread([this] { ep_.run(); });
    clock_ = cpu_clock_of(thread_);
  }

  ~WebsocketppServer() override {
    ep_.stop();
    thread_.join();
    // Before the endpoint (and its queued messages) go: their deleters find nothing then.
    conns_.clear();
  }

  uint16_t port() const override { return port_; }
  std::size_t open_connections() const override { return open_; }
  double cpu_seconds() const override { return clock_seconds(clock_); }

  void stream(std::shared_ptr<const std::vector<uint8_t>> payload, uint32_t count,
              std::size_t window) override {
    boost::asio::post(ep_.get_io_service(), [this, payload, count, window] {
      for (auto& [hdl, c] : conns_) {
        c->payload = payload;
        c->count = count;
        c->issued = 0;
        c->window = window;
        refill(c);
      }
    });
  }

 private:
  struct Conn {
    websocketpp::connection_hdl hdl;
    uint32_t subscription = 0;
    std::shared_ptr<const std::vector<uint8_t>> payload;
    uint32_t count = 0;
    uint32_t issued = 0;
    std::size_t window = 0;
    std::size_t in_flight = 0;  // sent to websocketpp and not yet written
    bool refill_posted = false;
  };

  bool validate(websocketpp::connection_hdl h) {
    const auto con = ep_.get_con_from_hdl(h);
    for (const std::string& p : con->get_requested_subprotocols()) {
      if (p == kSubprotocol) {
        con->select_subprotocol(p);
        return true;
      }
    }
    return false;
  }

  // websocketpp says nothing when a frame has been written, and it takes every queued message
  // into one gather write. What it does do is drop its last reference to a message once
  // written: the message's deleter is our completion signal (the window needs one).
  // The message is built ready for the wire (our own frame header, "prepared"): send() then
  // queues it as it is. Through the plain send(payload, size, op) the payload would be
  // copied twice (into a message, then again into the framed one) and the write would not be
  // observable, so this is websocketpp at its best, one copy per client and frame.
  void refill(const std::shared_ptr<Conn>& c) {
    websocketpp::lib::error_code ec;
    const auto con = ep_.get_con_from_hdl(c->hdl, ec);
    if (ec) return;
    while (c->in_flight < c->window && c->issued < c->count) {
      const std::size_t size = kHeaderBytes + c->payload->size();
      const std::weak_ptr<Conn> weak = c;
      Endpoint::message_ptr msg(
          new Message(Message::con_msg_man_ptr(), frame::opcode::binary, size),
          [this, weak](Message* m) {
            delete m;
            written(weak);
          });
      uint8_t header[kHeaderBytes];
      write_header(header, c->subscription, c->issued);
      msg->append_payload(header, kHeaderBytes);
      msg->append_payload(c->payload->data(), c->payload->size());
      msg->set_header(
          frame::prepare_header(frame::basic_header(frame::opcode::binary, size, true, false),
                                frame::extended_header(size)));
      msg->set_prepared(true);
      ++c->in_flight;
      ++c->issued;
      if (con->send(msg)) return;  // closing
    }
  }

  // In the write's completion (io thread), or as the endpoint goes (conns_ empty by then).
  void written(const std::weak_ptr<Conn>& weak) {
    const auto c = weak.lock();
    if (!c) return;
    --c->in_flight;
    if (c->refill_posted) return;  // one refill for a whole written batch
    c->refill_posted = true;
    // Not from inside websocketpp's write handler: it still holds its write flag there.
    boost::asio::post(ep_.get_io_service(), [this, weak] {
      if (const auto cc = weak.lock()) {
        cc->refill_posted = false;
        refill(cc);
      }
    });
  }

  Endpoint ep_;  // first: goes last
  std::map<websocketpp::connection_hdl, std::shared_ptr<Conn>,
           std::owner_less<websocketpp::connection_hdl>>
      conns_;  // io thread
  uint32_t next_subscription_ = 0;
  std::atomic<std::size_t> open_{0};
  uint16_t port_ = 0;
  std::thread thread_;
  clockid_t clock_{};
};

}  // namespace

std::unique_ptr<WsServer> make_websocketpp_server() {
  return std::make_unique<WebsocketppServer>();
}

}  // namespace sensornet::bench

#else
// ================================================================ the driver, Beast, lws

#if defined(SENSORNET_WS_LIBS_HAVE_LWS)
#include <libwebsockets.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <sys/socket.h>
#endif

#include <CLI/CLI.hpp>
#include <algorithm>
#include <array>
#include <atomic>
#include <boost/asio.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <deque>
#include <functional>
#include <future>
#include <mutex>
#include <stdexcept>
#include <string>
#include <string_view>

namespace sensornet::bench {
namespace {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
using tcp = asio::ip::tcp;
using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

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

// ----------------------------------------------------------------------------- Beast server

// The bridge's session, its write path as it is (one frame written at a time from a queue of
// header + shared payload, no copy) and its handshake; what it does not need here (the
// Foxglove ops, JSON, logging) left out. auto_fragment is Beast's option: on by default (the
// bridge's setting until this bench), a message then goes out as frames of Beast's 4 kB write
// buffer, each its own write; off (the bridge's setting since), as one frame in one gather
// write.
class BeastServer final : public WsServer {
 public:
  explicit BeastServer(bool auto_fragment)
      : auto_fragment_(auto_fragment), acceptor_(io_, {asio::ip::make_address("127.0.0.1"), 0}) {
    accept();
    thread_ = std::thread([this] { io_.run(); });
    clock_ = cpu_clock_of(thread_);
  }
  ~BeastServer() override {
    io_.stop();
    thread_.join();
  }

  uint16_t port() const override { return acceptor_.local_endpoint().port(); }
  std::size_t open_connections() const override { return open_; }
  double cpu_seconds() const override { return clock_seconds(clock_); }
  void stream(std::shared_ptr<const std::vector<uint8_t>> payload, uint32_t count,
              std::size_t window) override;

 private:
  class Session;
  void accept();

  asio::io_context io_;  // first: the sessions' pending operations go with it, last
  bool auto_fragment_;
  tcp::acceptor acceptor_;
  std::vector<std::weak_ptr<Session>> sessions_;  // io thread
  uint32_t next_subscription_ = 0;
  std::atomic<std::size_t> open_{0};
  std::thread thread_;
  clockid_t clock_{};
};

class BeastServer::Session : public std::enable_shared_from_this<Session> {
 public:
  Session(tcp::socket socket, BeastServer* server) : ws_(std::move(socket)), server_(server) {}

  void start() {
    http::async_read(
        ws_.next_layer(), buffer_, request_,
        [self = shared_from_this()](beast::error_code ec, std::size_t) { self->on_request(ec); });
  }

  bool open() const { return open_; }

  void stream(std::shared_ptr<const std::vector<uint8_t>> payload, uint32_t count,
              std::size_t window) {
    payload_ = std::move(payload);
    count_ = count;
    issued_ = 0;
    window_ = window;
    refill();
    write_next();
  }

 private:
  struct Frame {
    bool binary;
    std::array<uint8_t, kHeaderBytes> header;
    std::shared_ptr<const std::vector<uint8_t>> payload;
    std::string text;
  };

  void on_request(beast::error_code ec) {
    const auto offered = request_[http::field::sec_websocket_protocol];
    if (ec || !websocket::is_upgrade(request_) ||
        !offers(std::string_view(offered.data(), offered.size()), kSubprotocol)) {
      beast::error_code ignore;
      ws_.next_layer().socket().shutdown(tcp::socket::shutdown_both, ignore);
      return;
    }
    ws_.set_option(websocket::stream_base::decorator([](websocket::response_type& res) {
      res.set(http::field::sec_websocket_protocol, kSubprotocol);
    }));
    ws_.auto_fragment(server_->auto_fragment_);
    ws_.async_accept(request_,
                     [self = shared_from_this()](beast::error_code e) { self->on_accept(e); });
  }

  void on_accept(beast::error_code ec) {
    if (ec) return;
    open_ = true;
    subscription_ = ++server_->next_subscription_;
    ++server_->open_;
    std::erase_if(server_->sessions_, [](const std::weak_ptr<Session>& w) { return w.expired(); });
    server_->sessions_.push_back(weak_from_this());
    read();
  }

  void read() {
    ws_.async_read(
        in_, [self = shared_from_this()](beast::error_code ec, std::size_t) { self->on_read(ec); });
  }

  void on_read(beast::error_code ec) {
    if (ec) {
      gone();
      return;
    }
    if (ws_.got_text()) {
      queue_.push_back({false, {}, nullptr, beast::buffers_to_string(in_.data())});
      write_next();
    }
    in_.consume(in_.size());
    read();
  }

  void refill() {
    while (queued_ < window_ && issued_ < count_) {
      Frame f{true, {}, payload_, {}};
      write_header(f.header.data(), subscription_, issued_++);
      queue_.push_back(std::move(f));
      ++queued_;
    }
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
      ws_.async_write(asio::buffer(f.text), std::move(done));
    }
  }

  void on_write(beast::error_code ec) {
    writing_ = false;
    if (ec) {
      gone();
      return;
    }
    if (queue_.front().binary) --queued_;
    queue_.pop_front();
    refill();
    write_next();
  }

  void gone() {
    if (!open_) return;
    open_ = false;
    --server_->open_;
  }

  websocket::stream<beast::tcp_stream> ws_;
  BeastServer* server_;  // outlives every session: its io_context holds them
  beast::flat_buffer buffer_;
  http::request<http::string_body> request_;
  beast::flat_buffer in_;
  std::deque<Frame> queue_;
  std::shared_ptr<const std::vector<uint8_t>> payload_;
  uint32_t subscription_ = 0;
  uint32_t count_ = 0;
  uint32_t issued_ = 0;
  std::size_t window_ = 0;
  std::size_t queued_ = 0;  // binary frames queued or being written
  bool writing_ = false;
  bool open_ = false;
};

void BeastServer::accept() {
  acceptor_.async_accept([this](beast::error_code ec, tcp::socket socket) {
    if (ec) return;
    socket.set_option(tcp::no_delay(true), ec);
    std::make_shared<Session>(std::move(socket), this)->start();
    accept();
  });
}

void BeastServer::stream(std::shared_ptr<const std::vector<uint8_t>> payload, uint32_t count,
                         std::size_t window) {
  asio::post(io_, [this, payload = std::move(payload), count, window] {
    for (const auto& w : sessions_)
      if (const auto s = w.lock(); s && s->open()) s->stream(payload, count, window);
  });
}

// ---------------------------------------------------------------------- libwebsockets server

#if defined(SENSORNET_WS_LIBS_HAVE_LWS)
// lws's own model, as its documentation asks: its poll() loop on this thread; a frame is
// written only from the connection's WRITEABLE callback, one lws_write per callback, from a
// buffer with LWS_PRE bytes of room before it (lws writes the frame header there). So each
// frame is copied (header + payload) into that buffer, and a frame larger than the
// protocol's tx_packet_size goes out as fragments of it (larger single writes are what lws
// calls expensive: it buffers the rest). Nothing waits in a queue: the next frame is made
// when the connection can take it, so the window does not apply. Other threads reach the
// loop through lws_cancel_service (its documented wake-up).
class LwsServer final : public WsServer {
 public:
  explicit LwsServer(std::size_t fragment_bytes)
      : fragment_(fragment_bytes), stage_(LWS_PRE + std::max<std::size_t>(fragment_bytes, 4096)) {
    lws_set_log_level(LLL_ERR, nullptr);
    protocols_[0].name = kSubprotocol;
    protocols_[0].callback = &LwsServer::callback;
    protocols_[0].per_session_data_size = sizeof(PerSession);
    protocols_[0].rx_buffer_size = 4096;
    protocols_[0].tx_packet_size = fragment_;
    lws_context_creation_info info;
    std::memset(&info, 0, sizeof info);
    info.port = 0;  // the kernel picks
    info.iface = "127.0.0.1";
    info.protocols = protocols_.data();
    info.user = this;
    info.gid = -1;
    info.uid = -1;
    context_ = lws_create_context(&info);
    if (!context_) throw std::runtime_error("libwebsockets: cannot create the context");
    port_ = static_cast<uint16_t>(
        lws_get_vhost_listen_port(lws_get_vhost_by_name(context_, "default")));
    thread_ = std::thread([this] {
      while (!stop_) lws_service(context_, 0);
    });
    clock_ = cpu_clock_of(thread_);
  }

  ~LwsServer() override {
    stop_ = true;
    lws_cancel_service(context_);
    thread_.join();
    lws_context_destroy(context_);  // closes what is left (their CLOSED callbacks free them)
  }

  uint16_t port() const override { return port_; }
  std::size_t open_connections() const override { return open_; }
  double cpu_seconds() const override { return clock_seconds(clock_); }

  void stream(std::shared_ptr<const std::vector<uint8_t>> payload, uint32_t count,
              std::size_t /*window*/) override {
    {
      std::lock_guard lock(mutex_);
      commands_.push_back({std::move(payload), count});
    }
    lws_cancel_service(context_);
  }

 private:
  struct Conn {
    lws* wsi = nullptr;
    uint32_t subscription = 0;
    std::shared_ptr<const std::vector<uint8_t>> payload;
    uint32_t count = 0;
    uint32_t sent = 0;
    std::size_t offset = 0;  // of the current frame (header + payload), written
    std::string rx;
    std::string echo;
    bool echo_pending = false;
  };
  struct PerSession {  // lws's zeroed C allocation: a pointer only
    Conn* conn;
  };
  struct Command {
    std::shared_ptr<const std::vector<uint8_t>> payload;
    uint32_t count;
  };

  static int callback(lws* wsi, lws_callback_reasons reason, void* user, void* in, size_t len) {
    auto* self = static_cast<LwsServer*>(lws_context_user(lws_get_context(wsi)));
    auto* pss = static_cast<PerSession*>(user);
    switch (reason) {
      case LWS_CALLBACK_ESTABLISHED: {
        auto* c = new Conn;
        c->wsi = wsi;
        c->subscription = ++self->next_subscription_;
        const int one = 1;  // lws disables Nagle itself; said again, to be sure
        setsockopt(lws_get_socket_fd(wsi), IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
        pss->conn = c;
        self->conns_.push_back(c);
        ++self->open_;
        return 0;
      }
      case LWS_CALLBACK_CLOSED:
        if (pss && pss->conn) {
          std::erase(self->conns_, pss->conn);
          delete pss->conn;
          pss->conn = nullptr;
          --self->open_;
        }
        return 0;
      case LWS_CALLBACK_RECEIVE: {
        Conn& c = *pss->conn;
        c.rx.append(static_cast<const char*>(in), len);
        if (lws_is_final_fragment(wsi) && lws_remaining_packet_payload(wsi) == 0) {
          if (!lws_frame_is_binary(wsi)) {
            c.echo.swap(c.rx);
            c.echo_pending = true;
            lws_callback_on_writable(wsi);
          }
          c.rx.clear();
        }
        return 0;
      }
      case LWS_CALLBACK_SERVER_WRITEABLE: return pss && pss->conn ? self->writeable(*pss->conn) : 0;
      case LWS_CALLBACK_EVENT_WAIT_CANCELLED: self->take_commands(); return 0;
      default: return lws_callback_http_dummy(wsi, reason, user, in, len);
    }
  }

  void take_commands() {
    std::vector<Command> commands;
    {
      std::lock_guard lock(mutex_);
      commands.swap(commands_);
    }
    for (const Command& cmd : commands) {
      for (Conn* c : conns_) {
        c->payload = cmd.payload;
        c->count = cmd.count;
        c->sent = 0;
        c->offset = 0;
        lws_callback_on_writable(c->wsi);
      }
    }
  }

  // One lws_write: the echo first, else the next fragment of the current frame.
  int writeable(Conn& c) {
    unsigned char* out = stage_.data() + LWS_PRE;
    if (c.echo_pending) {
      if (stage_.size() < LWS_PRE + c.echo.size()) stage_.resize(LWS_PRE + c.echo.size());
      out = stage_.data() + LWS_PRE;
      std::memcpy(out, c.echo.data(), c.echo.size());
      c.echo_pending = false;
      if (lws_write(c.wsi, out, c.echo.size(), LWS_WRITE_TEXT) < 0) return -1;
    } else if (c.sent < c.count) {
      const std::size_t total = kHeaderBytes + c.payload->size();
      const std::size_t n = std::min(fragment_, total - c.offset);
      std::size_t at = c.offset;  // in the frame
      std::size_t w = 0;          // in `out`
      if (at < kHeaderBytes) {
        std::array<uint8_t, kHeaderBytes> header;
        write_header(header.data(), c.subscription, c.sent);
        w = std::min(kHeaderBytes - at, n);
        std::memcpy(out, header.data() + at, w);
        at += w;
      }
      std::memcpy(out + w, c.payload->data() + (at - kHeaderBytes), n - w);
      const int flags = lws_write_ws_flags(LWS_WRITE_BINARY, c.offset == 0, c.offset + n == total);
      if (lws_write(c.wsi, out, n, static_cast<lws_write_protocol>(flags)) < 0) return -1;
      c.offset += n;
      if (c.offset == total) {
        c.offset = 0;
        ++c.sent;
      }
    }
    if (c.echo_pending || c.sent < c.count) lws_callback_on_writable(c.wsi);
    return 0;
  }

  std::size_t fragment_;
  std::vector<unsigned char> stage_;  // lws_write sends it or copies the rest: reusable at once
  std::array<lws_protocols, 2> protocols_{};  // the second: the list's end
  lws_context* context_ = nullptr;
  std::vector<Conn*> conns_;  // service thread
  uint32_t next_subscription_ = 0;
  std::mutex mutex_;
  std::vector<Command> commands_;
  std::atomic<bool> stop_{false};
  std::atomic<std::size_t> open_{0};
  uint16_t port_ = 0;
  std::thread thread_;
  clockid_t clock_{};
};
#endif

// ----------------------------------------------------------------------------- the clients

void wait_until(const std::function<bool()>& done, const char* what) {
  const auto deadline = Clock::now() + 10s;
  while (!done()) {
    if (Clock::now() > deadline) throw std::runtime_error(std::string("timed out: ") + what);
    std::this_thread::sleep_for(1ms);
  }
}

using ClientStream = websocket::stream<beast::tcp_stream>;

// A Beast client connection, handshake done (synchronously, by the calling thread).
std::unique_ptr<ClientStream> connect(asio::io_context& io, uint16_t port) {
  auto ws = std::make_unique<ClientStream>(io);
  beast::get_lowest_layer(*ws).connect(tcp::endpoint(asio::ip::make_address("127.0.0.1"), port));
  beast::get_lowest_layer(*ws).socket().set_option(tcp::no_delay(true));
  ws->set_option(websocket::stream_base::decorator([](websocket::request_type& req) {
    req.set(http::field::sec_websocket_protocol, kSubprotocol);
  }));
  ws->handshake("127.0.0.1:" + std::to_string(port), "/");
  return ws;
}

struct ThroughputSample {
  double msgs_per_s = 0;
  double mb_per_s = 0;
  double server_ms_per_mb = 0;
  double client_ms_per_mb = 0;
};

// What the raw reader makes of a server's bytes: RFC 6455 frames, unmasked (a server's), a
// message = a binary frame and its continuations; of each message its size, its first bytes
// and its last byte are kept, nothing is copied. No syscall or allocation per frame: its cost
// hardly depends on how a server fragments, so that the figures are the server's.
class FrameCounter {
 public:
  static constexpr std::size_t kKept = kHeaderBytes + 1;  // the header and the payload's first

  // on_message(first kKept bytes, size, last byte) -> false to stop. False: not what a server
  // may send here (masked, text or control frames, a continuation of nothing).
  template <class OnMessage>
  bool feed(const uint8_t* p, std::size_t n, OnMessage&& on_message) {
    while (n > 0) {
      if (!in_frame_) {
        head_[head_have_++] = *p++;
        --n;
        if (head_have_ < 2) continue;
        if (head_[1] & 0x80) return false;
        const unsigned len7 = head_[1] & 0x7fu;
        const std::size_t need = 2 + (len7 == 126 ? 2 : len7 == 127 ? 8 : 0);
        if (head_have_ < need) continue;
        uint64_t len = len7;
        if (len7 >= 126) {
          len = 0;
          for (std::size_t i = 2; i < need; ++i) len = len << 8 | head_[i];
        }
        const unsigned op = head_[0] & 0x0fu;
        fin_ = (head_[0] & 0x80) != 0;
        if (op == 0x2 && !in_message_) {
          in_message_ = true;
          size_ = 0;
        } else if (op != 0x0 || !in_message_) {
          return false;
        }
        head_have_ = 0;
        frame_left_ = len;
        in_frame_ = true;
        if (frame_left_ == 0 && !end_frame(on_message)) return false;
        continue;
      }
      const auto k = static_cast<std::size_t>(std::min<uint64_t>(n, frame_left_));
      if (size_ < kKept)
        std::memcpy(first_.data() + size_, p, std::min<std::size_t>(kKept - size_, k));
      size_ += k;
      last_ = p[k - 1];
      p += k;
      n -= k;
      frame_left_ -= k;
      if (frame_left_ == 0 && !end_frame(on_message)) return false;
    }
    return true;
  }

 private:
  template <class OnMessage>
  bool end_frame(OnMessage& on_message) {
    in_frame_ = false;
    if (!fin_) return true;
    in_message_ = false;
    return on_message(first_, size_, last_);
  }

  std::array<uint8_t, 14> head_{};
  std::size_t head_have_ = 0;
  bool in_frame_ = false;
  bool fin_ = false;
  uint64_t frame_left_ = 0;
  bool in_message_ = false;
  uint64_t size_ = 0;
  std::array<uint8_t, kKept> first_{};
  uint8_t last_ = 0;
};

// The clients of the throughput runs: every connection on one io_context, on one thread.
// Handshake by Beast. Then either the raw reader (default): read_some of up to 256 kB into a
// buffer of the connection's, frames counted by FrameCounter; or Beast's websocket stream
// reading whole messages into a flat_buffer (--beast-client), a real client's work: it reads
// frame by frame, so a server's small fragments cost it syscalls.
class Clients {
 public:
  explicit Clients(bool beast_reader)
      : beast_reader_(beast_reader),
        guard_(asio::make_work_guard(io_)),
        thread_([this] { io_.run(); }) {
    clock_ = cpu_clock_of(thread_);
  }
  ~Clients() {
    guard_.reset();
    io_.stop();
    thread_.join();
  }

  ThroughputSample run(WsServer& server, std::size_t clients,
                       const std::shared_ptr<const std::vector<uint8_t>>& payload, uint32_t count,
                       std::size_t window) {
    conns_.clear();
    for (std::size_t i = 0; i < clients; ++i) {
      auto c = std::make_unique<Conn>();
      c->ws = connect(io_, server.port());
      if (!beast_reader_) {
        c->socket = std::make_unique<tcp::socket>(beast::get_lowest_layer(*c->ws).release_socket());
        c->ws.reset();
        c->chunk.resize(256u << 10);
      }
      conns_.push_back(std::move(c));
    }
    wait_until([&] { return server.open_connections() == clients; }, "server sees the clients");
    payload_ = payload.get();
    count_ = count;
    done_ = 0;
    failed_ = false;
    error_.clear();
    finished_ = std::promise<void>();
    auto finished = finished_.get_future();
    asio::post(io_, [this] {
      for (auto& c : conns_) read(*c);
    });

    const double server0 = server.cpu_seconds();
    const double client0 = clock_seconds(clock_);
    const auto t0 = Clock::now();
    server.stream(payload, count, window);
    if (finished.wait_for(60s) != std::future_status::ready)
      throw std::runtime_error("throughput: the frames did not all come within 60 s");
    const double wall = std::chrono::duration<double>(done_at_ - t0).count();
    const double server_cpu = server.cpu_seconds() - server0;
    const double client_cpu = clock_seconds(clock_) - client0;
    if (failed_) throw std::runtime_error("throughput: " + error_);

    close();
    wait_until([&] { return server.open_connections() == 0; }, "server sees the clients go");
    const double frames = static_cast<double>(clients) * count;
    const double mb = frames * static_cast<double>(kHeaderBytes + payload->size()) / 1e6;
    return {frames / wall, mb / wall, 1e3 * server_cpu / mb, 1e3 * client_cpu / mb};
  }

 private:
  struct Conn {
    std::unique_ptr<ClientStream> ws;     // the Beast reader's (and the handshake's)
    beast::flat_buffer buffer;            // the Beast reader's
    std::unique_ptr<tcp::socket> socket;  // the raw reader's
    std::vector<uint8_t> chunk;           // the raw reader's
    FrameCounter frames;
    uint32_t got = 0;
  };

  void read(Conn& c) {
    if (beast_reader_) {
      c.ws->async_read(c.buffer,
                       [this, &c](beast::error_code ec, std::size_t) { on_message(c, ec); });
    } else {
      c.socket->async_read_some(
          asio::buffer(c.chunk),
          [this, &c](beast::error_code ec, std::size_t n) { on_bytes(c, ec, n); });
    }
  }

  // Client thread, both readers: each message is checked cheaply (kind, size, header,
  // sequence, payload ends), so that a library framing it wrongly cannot look fast.
  bool check(Conn& c, const uint8_t* first, uint64_t size, uint8_t last) {
    uint64_t seq = 0;
    std::memcpy(&seq, first + 5, 8);
    if (size != kHeaderBytes + payload_->size() || first[0] != 0x01 || seq != c.got ||
        first[kHeaderBytes] != payload_->front() || last != payload_->back()) {
      fail("frame " + std::to_string(c.got) + " is not the one sent");
      return false;
    }
    if (++c.got < count_) return true;
    if (++done_ == conns_.size()) {
      done_at_ = Clock::now();
      finished_.set_value();
    }
    return false;  // this connection has them all
  }

  void on_message(Conn& c, beast::error_code ec) {
    if (failed_) return;
    if (ec) return fail("read: " + ec.message());
    const auto data = c.buffer.cdata();
    const auto* p = static_cast<const uint8_t*>(data.data());
    if (!c.ws->got_binary() || data.size() < FrameCounter::kKept)
      return fail("frame " + std::to_string(c.got) + " is not the one sent");
    const bool more = check(c, p, data.size(), p[data.size() - 1]);
    c.buffer.consume(c.buffer.size());
    if (more) read(c);
  }

  void on_bytes(Conn& c, beast::error_code ec, std::size_t n) {
    if (failed_) return;
    if (ec) return fail("read: " + ec.message());
    bool more = true;
    const bool ok =
        c.frames.feed(c.chunk.data(), n, [&](const auto& first, uint64_t size, uint8_t last) {
          return more = check(c, first.data(), size, last);
        });
    if (!ok && more)
      return fail("not a frame a server may send, before frame " + std::to_string(c.got));
    if (more) read(c);
  }

  void fail(const std::string& why) {
    if (failed_) return;
    failed_ = true;
    error_ = why;
    if (done_ < conns_.size()) finished_.set_value();
  }

  // Beast: a proper close handshake for every connection, from the client thread (a server
  // that does not answer in 2 s gets its socket closed). Raw: a close frame (masked, with a
  // zero key), then the socket closed without waiting for the answer.
  void close() {
    if (!beast_reader_) {
      static constexpr std::array<uint8_t, 8> kClose{0x88, 0x82, 0, 0, 0, 0, 0x03, 0xe8};  // 1000
      for (auto& c : conns_) {
        beast::error_code ignore;
        asio::write(*c->socket, asio::buffer(kClose), ignore);
        c->socket->close(ignore);
      }
      conns_.clear();
      return;
    }
    std::promise<void> closed;
    auto all_closed = closed.get_future();
    std::size_t pending = conns_.size();
    asio::post(io_, [&] {
      for (auto& c : conns_) {
        beast::get_lowest_layer(*c->ws).expires_after(2s);
        c->ws->async_close(websocket::close_code::normal, [&](beast::error_code) {
          if (--pending == 0) closed.set_value();
        });
      }
    });
    all_closed.wait();
    conns_.clear();
  }

  bool beast_reader_;
  asio::io_context io_;
  asio::executor_work_guard<asio::io_context::executor_type> guard_;
  std::thread thread_;
  clockid_t clock_{};
  std::vector<std::unique_ptr<Conn>> conns_;
  const std::vector<uint8_t>* payload_ = nullptr;
  uint32_t count_ = 0;
  std::size_t done_ = 0;
  bool failed_ = false;
  std::string error_;
  Clock::time_point done_at_;
  std::promise<void> finished_;
};

struct LatencySample {
  double p50_us = 0;
  double p99_us = 0;
};

// Nearest rank.
double percentile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  const auto rank = static_cast<std::size_t>(std::ceil(q * static_cast<double>(v.size())));
  return v[std::clamp<std::size_t>(rank, 1, v.size()) - 1];
}

// One client per server, synchronous, on the calling thread: write a text frame, read the
// echo, back to back. The servers take turns by blocks of kBlock round trips, each block's
// first ones not counted: within a block the two threads run as a steady ping-pong (a server
// thread asleep for longer, on this VM, wakes ~4x slower: that would be the hypervisor's
// figure, not the library's), and across blocks whatever else the machine does at a moment
// (others' processes took whole scheduler slices: a p99 of 3 ms instead of 50 us) falls on
// all the servers alike rather than on whichever was being measured.
std::vector<LatencySample> round_trips(const std::vector<WsServer*>& servers, int rounds) {
  constexpr int kBlock = 100;
  constexpr int kBlockWarmup = 10;
  asio::io_context io;
  std::vector<std::unique_ptr<ClientStream>> ws;
  for (WsServer* s : servers) {
    ws.push_back(connect(io, s->port()));
    ws.back()->text(true);
  }
  std::string ping = R"({"op":"ping","seq":000000})";  // a small Foxglove-like request
  beast::flat_buffer buffer;
  std::vector<std::vector<double>> rtt_us(servers.size());
  const int blocks = (rounds + kBlock - 1) / kBlock;
  for (int b = 0; b < blocks; ++b) {
    // Each block of turns starts at another server: none is always the first after a pause.
    for (std::size_t j = 0; j < ws.size(); ++j) {
      const std::size_t k = (static_cast<std::size_t>(b) + j) % ws.size();
      for (int i = 0; i < kBlockWarmup + kBlock; ++i) {
        // The number of the round trip into the six digits: each echo is told apart.
        for (std::size_t d = 0, v = static_cast<std::size_t>(i); d < 6; ++d, v /= 10)
          ping[24 - d] = static_cast<char>('0' + v % 10);
        const auto t0 = Clock::now();
        ws[k]->write(asio::buffer(ping));
        ws[k]->read(buffer);
        const auto t1 = Clock::now();
        if (!ws[k]->got_text() || beast::buffers_to_string(buffer.data()) != ping)
          throw std::runtime_error("latency: the echo is not what was sent");
        buffer.consume(buffer.size());
        if (i >= kBlockWarmup)
          rtt_us[k].push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
      }
    }
  }
  std::vector<LatencySample> out;
  for (std::size_t k = 0; k < ws.size(); ++k) {
    ws[k]->close(websocket::close_code::normal);
    wait_until([&] { return servers[k]->open_connections() == 0; }, "server sees the client go");
    out.push_back({percentile(rtt_us[k], 0.50), percentile(rtt_us[k], 0.99)});
  }
  return out;
}

bool pin_this_thread(std::size_t cpu) {
  cpu_set_t set;
  CPU_ZERO(&set);
  CPU_SET(cpu, &set);
  return pthread_setaffinity_np(pthread_self(), sizeof set, &set) == 0;
}

// The 1-minute load average: a figure taken while something else ran is marked by it.
std::string load_average() {
  std::FILE* f = std::fopen("/proc/loadavg", "r");
  if (!f) return "?";
  char s[64] = {};
  const bool got = std::fgets(s, sizeof s, f) != nullptr;
  std::fclose(f);
  if (!got) return "?";
  std::string out(s);
  return out.substr(0, out.find(' '));
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// ----------------------------------------------------------------------------- the driver

struct Library {
  std::string name;
  std::unique_ptr<WsServer> server;
  std::vector<std::vector<ThroughputSample>> throughput;  // per test, per run
  std::vector<LatencySample> latency;                     // per run
};

struct Test {
  const char* name;
  std::size_t payload_bytes;
  std::size_t clients;
  uint32_t frames_per_client;
};

std::string ratio(double value, double baseline) {
  char s[32];
  std::snprintf(s, sizeof s, "%.2fx", baseline > 0 ? value / baseline : 0.0);
  return s;
}

int run(int argc, char** argv) {
  CLI::App app{"WebSocket libraries as the bridge's server: Beast vs websocketpp vs libwebsockets"};
  int runs = 5;
  bool quick = false;
  std::size_t window_bytes = 1u << 20;
  std::size_t lws_fragment =
      256u << 10;  // the best of 16 kB..1 MB here (1 MB: best at 1 MB frames only)
  int rounds = 2000;
  bool beast_client = false;
  bool verbose = false;
  bool no_pin = false;
  std::string only;
  app.add_option("--runs", runs, "repetitions; each figure is their median")
      ->check(CLI::PositiveNumber);
  app.add_option(
      "--window-bytes", window_bytes,
      "payload bytes a client may have waiting (queued or being written); at least 2 frames");
  app.add_option("--lws-fragment", lws_fragment, "libwebsockets' fragment (tx_packet_size), bytes")
      ->check(CLI::Range(std::size_t{1024}, std::size_t{64u << 20}));
  app.add_option("--rounds", rounds, "round trips per latency run")->check(CLI::PositiveNumber);
  app.add_flag("--beast-client", beast_client,
               "throughput clients: Beast websocket streams reading whole messages (default: "
               "the raw frame-counting reader)");
  app.add_option("--only", only,
                 "the libraries whose name contains this, and beast (the baseline)");
  app.add_flag("--no-pin", no_pin, "leave the threads where the scheduler puts them");
  app.add_flag("--verbose", verbose, "every run's figures, on stderr");
  app.add_flag("--quick", quick,
               "1 run, a tenth of the frames (keeps the bench building and running)");
  CLI11_PARSE(app, argc, argv);
  const uint32_t scale = quick ? 10 : 1;
  if (quick) runs = 1, rounds = 200;

  // 40 000 frames of 3 kB or 320 of 1 MB per test, over all its clients: 0.1-0.6 s each (the
  // fastest 1 MB ones shorter than 0.1 s varied twice as much), ~25 s for 5 runs in all
  // (~40 s while other processes share the 2 cores).
  const std::vector<Test> tests = {
      {"3 kB -> 1 client", 3000, 1, 40000 / scale},
      {"3 kB -> 8 clients", 3000, 8, 5000 / scale},
      {"1 MB -> 1 client", 1000000, 1, 320 / scale},
      {"1 MB -> 8 clients", 1000000, 8, 40 / scale},
  };

  // Threads inherit their creator's CPU affinity: the servers' threads are made while this
  // thread is on core 0, then the clients' (and this one, the latency client) go to core 1.
  // Every server then has the same core to itself and the same neighbour: unpinned, with
  // other processes running, where the scheduler happened to leave each server's thread
  // decided its latency (p50 20 us on one, 70 us on another, in the same run).
  const bool pinned = !no_pin && std::thread::hardware_concurrency() >= 2 && pin_this_thread(0);
  std::vector<Library> libs;
  // The baseline always, the others unless --only leaves them out (then not even started).
  auto add = [&](std::string name, const std::function<std::unique_ptr<WsServer>()>& make) {
    if (libs.empty() || name.find(only) != std::string::npos)
      libs.push_back({std::move(name), make(), {}, {}});
  };
  add("beast, auto_fragment on (its default)", [] { return std::make_unique<BeastServer>(true); });
  add("beast, auto_fragment off (the bridge)", [] { return std::make_unique<BeastServer>(false); });
#if defined(SENSORNET_WS_LIBS_HAVE_WEBSOCKETPP)
  add("websocketpp 0.8.2", [] { return make_websocketpp_server(); });
#else
  std::printf("websocketpp: skipped (not found at build time: libwebsocketpp-dev)\n");
#endif
#if defined(SENSORNET_WS_LIBS_HAVE_LWS)
  add("libwebsockets " + std::string(lws_get_library_version()).substr(0, 5),
      [&] { return std::make_unique<LwsServer>(lws_fragment); });
#else
  std::printf("libwebsockets: skipped (not found at build time: libwebsockets-dev, pkg-config)\n");
#endif
  for (Library& l : libs) l.throughput.resize(tests.size());

  std::vector<std::shared_ptr<const std::vector<uint8_t>>> payloads;
  for (const Test& t : tests) {
    auto p = std::make_shared<std::vector<uint8_t>>(t.payload_bytes);
    for (std::size_t i = 0; i < p->size(); ++i) p->at(i) = static_cast<uint8_t>(i * 131 + 7);
    payloads.push_back(std::move(p));
  }

  const std::string load_before = load_average();
  const auto started = Clock::now();
  if (pinned) pin_this_thread(1);
  Clients clients(beast_client);
  for (int r = 0; r < runs; ++r) {
    std::fprintf(stderr, "run %d/%d\n", r + 1, runs);
    for (std::size_t t = 0; t < tests.size(); ++t) {
      const Test& test = tests[t];
      const std::size_t frame_bytes = kHeaderBytes + test.payload_bytes;
      const std::size_t window = std::max<std::size_t>(2, window_bytes / frame_bytes);
      for (Library& l : libs) {
        l.throughput[t].push_back(
            clients.run(*l.server, test.clients, payloads[t], test.frames_per_client, window));
        if (verbose)
          std::fprintf(stderr, "  %s | %s: %.1f MB/s, server %.3f ms/MB\n", test.name,
                       l.name.c_str(), l.throughput[t].back().mb_per_s,
                       l.throughput[t].back().server_ms_per_mb);
      }
    }
    std::vector<WsServer*> servers;
    for (Library& l : libs) servers.push_back(l.server.get());
    const auto latency = round_trips(servers, rounds);
    for (std::size_t k = 0; k < libs.size(); ++k) {
      libs[k].latency.push_back(latency[k]);
      if (verbose)
        std::fprintf(stderr, "  latency | %s: p50 %.1f us, p99 %.1f us\n", libs[k].name.c_str(),
                     latency[k].p50_us, latency[k].p99_us);
    }
  }
  const double elapsed = std::chrono::duration<double>(Clock::now() - started).count();

  std::printf(
      "\nThroughput: server -> clients, binary frames of a 13-byte header + the payload, "
      "a fixed number per client, median of %d runs. Ratios: the library / beast with its default "
      "auto_fragment (on) in this run (msgs/s, MB/s: higher is better; CPU: lower is better). "
      "Server "
      "CPU: the server thread's CPU clock (user + system, = getrusage RUSAGE_THREAD), per MB "
      "delivered (10^6 bytes of header + payload); client CPU likewise for the one client "
      "thread, whose clients are %s. Window: %zu payload bytes per client (>= 2 frames); "
      "libwebsockets fragment: %zu bytes.\n\n",
      runs, beast_client ? "Beast websocket streams" : "raw frame-counting readers", window_bytes,
      lws_fragment);
  std::printf(
      "| test | frames | server | msgs/s | MB/s | MB/s runs min-max | / beast | server CPU ms/MB "
      "| / beast | client CPU ms/MB |\n|---|---:|---|---:|---:|---:|---:|---:|---:|---:|\n");
  for (std::size_t t = 0; t < tests.size(); ++t) {
    auto med = [&](const Library& l, double ThroughputSample::*f) {
      std::vector<double> v;
      for (const auto& s : l.throughput[t]) v.push_back(s.*f);
      return median(v);
    };
    const double base_mb = med(libs[0], &ThroughputSample::mb_per_s);
    const double base_cpu = med(libs[0], &ThroughputSample::server_ms_per_mb);
    for (const Library& l : libs) {
      const double mb = med(l, &ThroughputSample::mb_per_s);
      const double cpu = med(l, &ThroughputSample::server_ms_per_mb);
      const auto [lo, hi] =
          std::minmax_element(l.throughput[t].begin(), l.throughput[t].end(),
                              [](const auto& a, const auto& b) { return a.mb_per_s < b.mb_per_s; });
      std::printf("| %s | %zu x %u | %s | %.0f | %.1f | %.0f-%.0f | %s | %.3f | %s | %.3f |\n",
                  tests[t].name, tests[t].clients, tests[t].frames_per_client, l.name.c_str(),
                  med(l, &ThroughputSample::msgs_per_s), mb, lo->mb_per_s, hi->mb_per_s,
                  ratio(mb, base_mb).c_str(), cpu, ratio(cpu, base_cpu).c_str(),
                  med(l, &ThroughputSample::client_ms_per_mb));
    }
  }

  std::printf(
      "\nLatency: round trip of a %d-byte text frame (client writes, server echoes, client "
      "reads), 1 client per server, %d round trips per run to each, the servers in turn by blocks "
      "of 100, median "
      "over %d runs of each run's percentile. Ratios: the library / beast (lower is "
      "better).\n\n",
      26, rounds, runs);
  std::printf("| server | p50 us | / beast | p99 us | / beast |\n|---|---:|---:|---:|---:|\n");
  auto lat = [](const Library& l, double LatencySample::*f) {
    std::vector<double> v;
    for (const auto& s : l.latency) v.push_back(s.*f);
    return median(v);
  };
  const double base50 = lat(libs[0], &LatencySample::p50_us);
  const double base99 = lat(libs[0], &LatencySample::p99_us);
  for (const Library& l : libs) {
    const double p50 = lat(l, &LatencySample::p50_us);
    const double p99 = lat(l, &LatencySample::p99_us);
    std::printf("| %s | %.1f | %s | %.1f | %s |\n", l.name.c_str(), p50, ratio(p50, base50).c_str(),
                p99, ratio(p99, base99).c_str());
  }
  std::printf("\n(%.1f s; load average %s before, %s after; %u cores; %s)\n", elapsed,
              load_before.c_str(), load_average().c_str(), std::thread::hardware_concurrency(),
              pinned ? "servers on core 0, clients on core 1" : "threads not pinned");
  return 0;
}

}  // namespace
}  // namespace sensornet::bench

int main(int argc, char** argv) {
  try {
    return sensornet::bench::run(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "sensornet-ws-libs-bench: %s\n", e.what());
    return 1;
  }
}

#endif
