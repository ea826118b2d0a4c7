// Listening URLs (see listen_urls.hpp). IPv6 hosts are bracketed; link-local IPv6 addresses are
// left out (a URL cannot carry their interface without a zone, which browsers refuse).
#include "listen_urls.hpp"

#include <ifaddrs.h>
#include <net/if.h>
#include <netdb.h>
#include <netinet/in.h>

#include <algorithm>
#include <cstring>

namespace voxel::server {
namespace {

std::string numeric(const sockaddr* a, socklen_t len) {
  char host[NI_MAXHOST] = {0};
  if (getnameinfo(a, len, host, sizeof host, nullptr, 0, NI_NUMERICHOST) != 0) return "";
  return host;
}

std::string url(const std::string& host, int family, int port) {
  const std::string h = family == AF_INET6 ? "[" + host + "]" : host;
  return "http://" + h + ":" + std::to_string(port) + "/";
}

bool is_wildcard(const sockaddr_storage& a) {
  if (a.ss_family == AF_INET) return reinterpret_cast<const sockaddr_in&>(a).sin_addr.s_addr == htonl(INADDR_ANY);
  if (a.ss_family == AF_INET6) return IN6_IS_ADDR_UNSPECIFIED(&reinterpret_cast<const sockaddr_in6&>(a).sin6_addr);
  return false;
}

int port_of(const sockaddr_storage& a) {
  if (a.ss_family == AF_INET) return ntohs(reinterpret_cast<const sockaddr_in&>(a).sin_port);
  if (a.ss_family == AF_INET6) return ntohs(reinterpret_cast<const sockaddr_in6&>(a).sin6_port);
  return 0;
}

}  // namespace

std::vector<std::string> listen_urls(const sockaddr_storage& bound) {
  const int port = port_of(bound);
  const socklen_t len = bound.ss_family == AF_INET6 ? sizeof(sockaddr_in6) : sizeof(sockaddr_in);
  if (!is_wildcard(bound)) return {url(numeric(reinterpret_cast<const sockaddr*>(&bound), len), bound.ss_family, port)};
  // An IPv6 wildcard socket also takes IPv4 (dual stack, the Linux default).
  std::vector<std::string> loopback, others;
  ifaddrs* list = nullptr;
  if (getifaddrs(&list) != 0) return {};
  for (ifaddrs* i = list; i; i = i->ifa_next) {
    if (!i->ifa_addr || !(i->ifa_flags & IFF_UP)) continue;
    const int family = i->ifa_addr->sa_family;
    if (family != AF_INET && family != AF_INET6) continue;
    if (family == AF_INET6 && bound.ss_family != AF_INET6) continue;
    if (family == AF_INET6 && IN6_IS_ADDR_LINKLOCAL(&reinterpret_cast<const sockaddr_in6*>(i->ifa_addr)->sin6_addr))
      continue;
    const socklen_t alen = family == AF_INET6 ? sizeof(sockaddr_in6) : sizeof(sockaddr_in);
    const std::string host = numeric(i->ifa_addr, alen);
    if (host.empty()) continue;
    auto& into = (i->ifa_flags & IFF_LOOPBACK) ? loopback : others;
    const std::string u = url(host, family, port);
    if (std::find(into.begin(), into.end(), u) == into.end()) into.push_back(u);
  }
  freeifaddrs(list);
  loopback.insert(loopback.end(), others.begin(), others.end());
  return loopback;
}

}  // namespace voxel::server
