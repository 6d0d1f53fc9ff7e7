#pragma once
// What a node rejected at its boundary, counted per reason (NodeStatus counters
// rejected.<reason>, plus rejected_inputs in all) and logged once per source and reason at
// warn (later ones at debug): a peer sending garbage at 10 Hz is one line, not a flood, and
// the count says how much.

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "sensornet/messages/node_status.hpp"
#include "sensornet/validation/log_safe.hpp"
#include "sensornet/validation/message_checks.hpp"

namespace sensornet::validation {

class RejectionLog {
 public:
  // `kind`: what was rejected ("scan", "local map"); `source`: whose (a sensor id, a file and
  // line). The message for people is "<kind> from '<source>': <detail>".
  void record(const std::string& kind, const std::string& source, const Rejection& rejection);

  uint64_t total() const { return total_; }
  const std::map<std::string, uint64_t>& by_reason() const { return by_reason_; }
  const std::string& last() const { return last_; }
  // rejected_inputs, then rejected.<reason> for every reason seen, in name order.
  void append_counters(std::vector<Counter>& counters) const;

 private:
  uint64_t total_ = 0;
  std::map<std::string, uint64_t> by_reason_;
  FirstSeen logged_;  // (source, reason): past its capacity every rejection logs at debug
  std::string last_;
};

}  // namespace sensornet::validation
