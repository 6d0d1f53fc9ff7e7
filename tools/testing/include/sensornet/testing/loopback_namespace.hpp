#pragma once
// What the wire tests need to see every packet of their own exchange and nothing else: a
// network namespace of the process's own with loopback up, and a capture of every IPv4
// packet on that loopback.

namespace sensornet::testing {

// Enters a new network namespace (unshare(CLONE_NEWNET)) and brings its loopback up, with
// `mtu` when > 0 (Ethernet's 1500 instead of loopback's 64 kB, so that sizes behave as on a
// LAN). Call before any thread exists: threads and child processes started afterwards
// inherit it. False without CAP_SYS_ADMIN / CAP_NET_ADMIN.
bool enter_loopback_namespace(int mtu = 0);

// An AF_PACKET socket receiving every IPv4 packet on "lo" (the IP header first), its receive
// buffer raised to `buffer_bytes` where allowed (0: the default); -1 without CAP_NET_RAW.
int open_loopback_capture(int buffer_bytes = 0);

}  // namespace sensornet::testing
