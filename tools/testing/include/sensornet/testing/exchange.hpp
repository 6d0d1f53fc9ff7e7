#pragma once
// Both halves of a DDS exchange test: one side publishes a fixture of every topic
// type for every key on the system's real topics (with their real QoS), the other
// checks that each arrives with every field equal. The halves run in one process
// or in two (tests/dds/dds_peer.cpp), on the same vendor or on different ones.

#include <chrono>
#include <string>
#include <vector>

#include "sensornet/dds/participant.hpp"
#include "sensornet/testing/fixtures.hpp"

namespace sensornet::testing {

struct ExchangeOptions {
  std::vector<std::string> keys{"alpha", "beta"};
  FixtureOptions fixture;
  // A bound on a hung exchange, not a performance threshold.
  std::chrono::seconds timeout{60};
};

// Publishes every fixture once, then re-publishes the volatile ones every 100 ms
// until a line can be read from done_fd (stored in *done_line when given). Returns
// "" or what went wrong.
std::string run_writer(dds::Participant& participant, const ExchangeOptions& options, int done_fd,
                       std::string* done_line = nullptr);

// Waits until every fixture arrived intact. Writes "ok" or "fail: <what>" (one
// line) to report_fd when it is >= 0, and returns the same text.
std::string run_reader(dds::Participant& participant, const ExchangeOptions& options,
                       int report_fd);

}  // namespace sensornet::testing
