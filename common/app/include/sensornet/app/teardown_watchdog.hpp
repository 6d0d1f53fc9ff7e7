#pragma once
// Bounds a node's teardown once its work is done (outputs written, state saved, writers
// acknowledged): a DDS vendor's participant teardown can deadlock. Fast DDS 2.9 did, as 200
// remote sensors stopped at once: a receive thread removing a remote writer held the
// discovery mutex and waited for the timer thread, which waited for that mutex, and the
// node hung in ~DataWriter (docs/benchmarks.md, "Building scale"). Past `limit` the process
// says so on stderr and exits with `code`, leaving the teardown unfinished: what it had to
// keep is already kept, and a supervisor (compose, systemd, a test) sees it end.

#include <chrono>

namespace sensornet::app {

inline constexpr std::chrono::seconds kTeardownLimit{15};

// Arms the bound (a detached thread); call it after the node's run() returned, before its
// DDS entities are destroyed. `who` names the node in the message (a string literal).
void exit_if_teardown_hangs(const char* who, std::chrono::milliseconds limit = kTeardownLimit,
                            int code = 0);

}  // namespace sensornet::app
