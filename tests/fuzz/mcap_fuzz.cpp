// The MCAP reader (common/mcap, reader.hpp) on arbitrary files: the input is the file. Reader
// either opens it or throws mcap::Error, and then reads every message or throws mcap::Error;
// recover() never throws for damaged contents.

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <span>

#include "fuzz_support.hpp"
#include "sensornet/mcap/reader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const sensornet::fuzz::ScratchDir dir("mcap");
  const auto file = dir.write("input.mcap", std::span<const uint8_t>(data, size));
  std::size_t read = 0;
  try {
    sensornet::mcap::Reader reader(file);
    reader.for_each_message({}, [&](const sensornet::mcap::Message&) {
      ++read;
      return true;
    });
    // Again through a topic filter and a time window (the index's other paths).
    sensornet::mcap::ReadOptions window;
    window.topics = {"/scan"};
    window.start = 1;
    window.end = 1'000'000'000;
    reader.for_each_message(window, [](const sensornet::mcap::Message&) { return true; });
  } catch (const sensornet::mcap::Error&) {
  }
  std::size_t recovered = 0;
  const sensornet::mcap::RecoverResult r =
      sensornet::mcap::recover(file, [&](const sensornet::mcap::Message&) { ++recovered; });
  if (r.complete && r.damage_offset) {
    std::fprintf(stderr, "mcap: recover() says complete and names damage\n");
    std::abort();
  }
  return 0;
}
