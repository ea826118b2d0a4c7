#pragma once
// Notices a client that went away while its request is being served, so a long render can stop.
// cpp-httplib 0.11 does not hand the socket to handlers, so the watch finds it once, lazily, by
// matching the request's local and remote address:port against this process's sockets, then polls
// it (POLLRDHUP / POLLHUP / POLLERR: the peer closed or reset). Only renders that run longer than
// `grace` look at the socket at all, so fast views pay nothing.
#include <atomic>
#include <chrono>
#include <mutex>
#include <string>

namespace voxel::server {

class ClientWatch {
 public:
  ClientWatch(std::string local_addr, int local_port, std::string remote_addr, int remote_port,
              std::chrono::milliseconds grace = std::chrono::milliseconds(20));
  // True once the client has closed its end (thread-safe; polls at most every ~2 ms).
  bool gone();

 private:
  int find_socket() const;
  std::string local_addr_, remote_addr_;
  int local_port_, remote_port_;
  std::chrono::steady_clock::time_point start_;
  std::chrono::milliseconds grace_;
  std::mutex mutex_;
  int fd_ = -2;  // -2: not looked for yet; -1: not found
  std::chrono::steady_clock::time_point last_poll_{};
  std::atomic<bool> gone_{false};
};

}  // namespace voxel::server
