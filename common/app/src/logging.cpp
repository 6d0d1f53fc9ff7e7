#include "sensornet/app/logging.hpp"

#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <stdexcept>

namespace sensornet::app {

void setup_logging(std::string_view node_name, std::string_view level) {
  const auto parsed = spdlog::level::from_str(std::string(level));
  // from_str() maps anything unknown to "off"; only "off" itself may mean that.
  if (parsed == spdlog::level::off && level != "off") {
    throw std::invalid_argument("unknown log level '" + std::string(level) +
                                "' (trace, debug, info, warn, error, critical, off)");
  }
  auto logger = spdlog::stderr_color_mt(std::string(node_name));
  logger->set_pattern("%Y-%m-%d %H:%M:%S.%e %^%-5l%$ [%n] %v");
  logger->set_level(parsed);
  spdlog::set_default_logger(logger);
}

}  // namespace sensornet::app
