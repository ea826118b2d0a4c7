// Finding and polling a request's socket (see client_watch.hpp).
#include "client_watch.hpp"

#include <arpa/inet.h>
#include <dirent.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>

#include <cstdlib>
#include <cstring>

namespace voxel::server {
namespace {

// "addr", port of a socket address (IPv4 or IPv6); false for other families.
bool describe(const sockaddr_storage& ss, std::string& addr, int& port) {
  char buf[INET6_ADDRSTRLEN] = {};
  if (ss.ss_family == AF_INET) {
    auto* a = reinterpret_cast<const sockaddr_in*>(&ss);
    inet_ntop(AF_INET, &a->sin_addr, buf, sizeof buf);
    port = ntohs(a->sin_port);
  } else if (ss.ss_family == AF_INET6) {
    auto* a = reinterpret_cast<const sockaddr_in6*>(&ss);
    inet_ntop(AF_INET6, &a->sin6_addr, buf, sizeof buf);
    port = ntohs(a->sin6_port);
  } else {
    return false;
  }
  addr = buf;
  return true;
}

}  // namespace

ClientWatch::ClientWatch(std::string local_addr, int local_port, std::string remote_addr, int remote_port,
                         std::chrono::milliseconds grace)
    : local_addr_(std::move(local_addr)),
      remote_addr_(std::move(remote_addr)),
      local_port_(local_port),
      remote_port_(remote_port),
      start_(std::chrono::steady_clock::now()),
      grace_(grace) {}

int ClientWatch::find_socket() const {
  DIR* dir = opendir("/proc/self/fd");
  if (!dir) return -1;
  int found = -1;
  while (dirent* e = readdir(dir)) {
    char* end = nullptr;
    long fd = std::strtol(e->d_name, &end, 10);
    if (end == e->d_name || *end) continue;
    sockaddr_storage peer{}, self{};
    socklen_t pn = sizeof peer, sn = sizeof self;
    if (getpeername(int(fd), reinterpret_cast<sockaddr*>(&peer), &pn) != 0) continue;
    if (getsockname(int(fd), reinterpret_cast<sockaddr*>(&self), &sn) != 0) continue;
    std::string pa, sa;
    int pp = 0, sp = 0;
    if (!describe(peer, pa, pp) || !describe(self, sa, sp)) continue;
    if (pp == remote_port_ && sp == local_port_ && pa == remote_addr_ && (local_addr_.empty() || sa == local_addr_)) {
      found = int(fd);
      break;
    }
  }
  closedir(dir);
  return found;
}

bool ClientWatch::gone() {
  if (gone_.load(std::memory_order_relaxed)) return true;
  const auto now = std::chrono::steady_clock::now();
  if (now - start_ < grace_) return false;
  std::unique_lock lock(mutex_, std::try_to_lock);
  if (!lock.owns_lock()) return false;  // another render thread is polling right now
  if (now - last_poll_ < std::chrono::milliseconds(2)) return false;
  last_poll_ = now;
  if (fd_ == -2) fd_ = find_socket();
  if (fd_ < 0) return false;
  pollfd p{fd_, POLLRDHUP, 0};
  if (::poll(&p, 1, 0) > 0 && (p.revents & (POLLRDHUP | POLLHUP | POLLERR | POLLNVAL))) gone_.store(true);
  return gone_.load();
}

}  // namespace voxel::server
