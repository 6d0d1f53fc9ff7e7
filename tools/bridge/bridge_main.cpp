// sensornet-bridge: the live system in Foxglove and Lichtblick. Joins the DDS domain, reads
// every sensornet topic and serves it over the Foxglove WebSocket protocol
// (foxglove.websocket.v1) with the visualisation channels made from it (docs/foxglove.md):
// open "ws://ADDRESS:PORT" in Foxglove (Open connection → Foxglove WebSocket), or
// "http://ADDRESS:PORT/" in a browser for its own page (the map, the robot, the sensors and
// the nodes' health).
// Exit 0 on SIGINT/SIGTERM; 1 when it cannot listen or join the domain (named); 2 bad
// arguments.

#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <string>

#include "sensornet/app/dds_cli.hpp"
#include "sensornet/app/logging.hpp"
#include "sensornet/app/shutdown.hpp"
#include "sensornet/bridge/bridge.hpp"
#include "sensornet/bridge/foxglove_server.hpp"
#include "sensornet/bridge/web_page.hpp"
#include "sensornet/version.hpp"

int main(int argc, char** argv) {
  using namespace sensornet;
  app::Shutdown shutdown;
  CLI::App cli{
      "sensornet-bridge: serve the DDS domain to Foxglove / Lichtblick over the Foxglove "
      "WebSocket protocol, with the visualisation channels of docs/foxglove.md",
      "sensornet-bridge"};
  cli.set_version_flag("--version", std::string("sensornet ") + kVersion);
  bridge::ServerOptions server_options;
  std::string log_level = "info";
  double queue_mb = static_cast<double>(server_options.client_queue_bytes) / (1 << 20);
  double stats_s = 10.0;
  app::DdsFlags dds;
  std::string web_root;
  cli.add_option("--address", server_options.address, "address to listen on")
      ->capture_default_str();
  cli.add_option("--port", server_options.port, "TCP port (0: any free one, printed)")
      ->capture_default_str();
  cli.add_option("--client-queue", queue_mb,
                 "MiB of messages a client may have waiting before it loses some (counted)")
      ->check(CLI::Range(1.0, 4096.0))
      ->capture_default_str();
  cli.add_option("--stats", stats_s, "s between statistics lines in the log (0: none)")
      ->check(CLI::NonNegativeNumber);
  cli.add_option("--web-root", web_root,
                 "serve the browser page from this folder instead of the one built in (for "
                 "working on tools/bridge/web)")
      ->check(CLI::ExistingDirectory);
  cli.add_option("--log-level", log_level, "trace, debug, info, warn, error");
  dds.add_to(cli);
  CLI11_PARSE(cli, argc, argv);
  app::setup_logging("sensornet-bridge", log_level);
  server_options.client_queue_bytes = static_cast<std::size_t>(queue_mb * (1 << 20));
  try {
    server_options.files =
        web_root.empty() ? bridge::embedded_web_page() : bridge::web_page_from(web_root);
    dds::Participant participant(dds.participant_options("sensornet-bridge"));
    bridge::FoxgloveServer server(server_options);
    bridge::Bridge bridge(participant, server);
    // The addresses on stdout, a line each, for scripts (make demo prints them to the user).
    std::printf("bridge: ws://%s:%u\nbridge: http://%s:%u/\n", server_options.address.c_str(),
                static_cast<unsigned>(server.port()), server_options.address.c_str(),
                static_cast<unsigned>(server.port()));
    std::fflush(stdout);
    spdlog::info("serving {} domain {} at ws://{}:{}", dds::to_string(participant.vendor()),
                 dds.domain, server_options.address, server.port());
    auto next_stats = std::chrono::steady_clock::now();
    while (!shutdown.requested()) {
      bridge.spin_once(std::chrono::milliseconds(50));
      if (stats_s > 0.0 && std::chrono::steady_clock::now() >= next_stats) {
        next_stats += std::chrono::duration_cast<std::chrono::steady_clock::duration>(
            std::chrono::duration<double>(stats_s));
        const bridge::ServerStats s = server.stats();
        spdlog::info(
            "{} samples, {} channels; clients {} connected ({} in all, {} refused, {} closed "
            "for bad requests); {} frames sent, {} dropped for slow clients; {} DDS samples "
            "lost",
            bridge.samples(), s.channels, s.clients_connected, s.clients_accepted,
            s.clients_refused, s.clients_closed_bad, s.frames_sent, s.frames_dropped,
            bridge.dropped());
      }
    }
    spdlog::info("stopped by {}", shutdown.signal_name());
    const bridge::ServerStats s = server.stats();
    std::printf(
        "bridge: %llu samples, %llu channels, %llu clients (%llu refused, %llu closed for bad "
        "requests), %llu frames sent, %llu dropped for slow clients\n",
        static_cast<unsigned long long>(bridge.samples()),
        static_cast<unsigned long long>(s.channels),
        static_cast<unsigned long long>(s.clients_accepted),
        static_cast<unsigned long long>(s.clients_refused),
        static_cast<unsigned long long>(s.clients_closed_bad),
        static_cast<unsigned long long>(s.frames_sent),
        static_cast<unsigned long long>(s.frames_dropped));
    return 0;
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 1;
  }
}
