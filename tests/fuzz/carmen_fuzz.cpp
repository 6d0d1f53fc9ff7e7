// The CARMEN log reader (common/logs, carmen_reader.hpp) on arbitrary files, plain or gzip:
// the input is the log. Read twice: with the default options (malformed lines skipped and
// counted), then with PARAM lines, a fixed maximum range and malformed lines throwing
// std::runtime_error.

#include <cstdint>
#include <span>
#include <stdexcept>

#include "fuzz_support.hpp"
#include "sensornet/logs/carmen_reader.hpp"

namespace {

void read_all(const std::filesystem::path& file, const sensornet::logs::ReaderOptions& options) {
  sensornet::logs::CarmenReader reader(file, options);
  while (const auto entry = reader.next()) {
  }
  (void)reader.progress().fraction();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const sensornet::fuzz::ScratchDir dir("carmen");
  const auto file = dir.write("input.log", std::span<const uint8_t>(data, size));
  read_all(file, {});
  sensornet::logs::ReaderOptions strict;
  strict.on_malformed = sensornet::logs::MalformedPolicy::kThrow;
  strict.read_params = true;
  strict.max_range = 30.0F;
  strict.range_min = 0.05F;
  try {
    read_all(file, strict);
  } catch (const std::runtime_error&) {
  }
  return 0;
}
