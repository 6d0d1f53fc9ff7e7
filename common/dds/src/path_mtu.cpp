#include "sensornet/dds/path_mtu.hpp"

#include <arpa/inet.h>
#include <ifaddrs.h>
#include <net/if.h>
#include <netinet/in.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cstring>

namespace sensornet::dds {
namespace {

std::optional<uint32_t> mtu_of(int fd, const char* name) {
  ifreq req{};
  std::strncpy(req.ifr_name, name, IFNAMSIZ - 1);
  if (::ioctl(fd, SIOCGIFMTU, &req) != 0 || req.ifr_mtu <= static_cast<int>(kIpv4UdpHeaders))
    return std::nullopt;
  return static_cast<uint32_t>(req.ifr_mtu);
}

}  // namespace

std::optional<uint32_t> udp_payload_limit(const std::vector<std::string>& interfaces) {
  ifaddrs* list = nullptr;
  if (::getifaddrs(&list) != 0) return std::nullopt;
  const int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
  std::optional<uint32_t> lan;       // smallest MTU of the chosen non-loopback interfaces
  std::optional<uint32_t> loopback;  // smallest MTU of the chosen loopback interfaces
  for (const ifaddrs* a = list; a != nullptr && fd >= 0; a = a->ifa_next) {
    if (a->ifa_addr == nullptr || a->ifa_addr->sa_family != AF_INET) continue;
    if ((a->ifa_flags & IFF_UP) == 0) continue;
    char text[INET_ADDRSTRLEN] = {};
    const auto* in = reinterpret_cast<const sockaddr_in*>(a->ifa_addr);
    if (::inet_ntop(AF_INET, &in->sin_addr, text, sizeof(text)) == nullptr) continue;
    if (!interfaces.empty() &&
        std::find(interfaces.begin(), interfaces.end(), text) == interfaces.end())
      continue;
    const auto mtu = mtu_of(fd, a->ifa_name);
    if (!mtu) continue;
    auto& slot = (a->ifa_flags & IFF_LOOPBACK) != 0 ? loopback : lan;
    slot = slot ? std::min(*slot, *mtu) : *mtu;
  }
  if (fd >= 0) ::close(fd);
  ::freeifaddrs(list);
  // Named interfaces: the smallest of them. Every interface (none named): traffic to other
  // hosts leaves by the LAN ones, and a sample's datagrams are cut once for every reader, so
  // the LAN decides; loopback only on a host with nothing else up.
  std::optional<uint32_t> mtu = lan ? lan : loopback;
  if (!interfaces.empty() && lan && loopback) mtu = std::min(*lan, *loopback);
  if (!mtu) return std::nullopt;
  return *mtu - kIpv4UdpHeaders;
}

}  // namespace sensornet::dds
