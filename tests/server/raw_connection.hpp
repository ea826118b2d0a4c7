#pragma once
// A raw loopback connection for the server's attack tests: bytes exactly as written, and what
// comes back until the server closes, a number of responses has arrived, or a timeout passes.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <string>

namespace voxel::test {

// A raw loopback connection, optionally from another loopback source address (127.0.0.2 ...).
class Raw {
 public:
  explicit Raw(int port, const char* source = nullptr) {
    fd_ = socket(AF_INET, SOCK_STREAM, 0);
    if (source) {
      sockaddr_in s{};
      s.sin_family = AF_INET;
      inet_pton(AF_INET, source, &s.sin_addr);
      bind(fd_, reinterpret_cast<sockaddr*>(&s), sizeof s);
    }
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(std::uint16_t(port));
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    connected_ = connect(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0;
  }
  ~Raw() { close(fd_); }
  Raw(const Raw&) = delete;
  bool connected() const { return connected_; }
  bool send_text(const std::string& s) { return ::send(fd_, s.data(), s.size(), MSG_NOSIGNAL) == ssize_t(s.size()); }
  // What arrives until the server closes, `count` responses have arrived, or the timeout passes.
  std::string read_until(std::chrono::milliseconds timeout, int responses = 1 << 30) {
    return read_while(timeout, [responses](const std::string& out) {
      return count(out, "HTTP/1.1 ") >= responses && out.rfind("}\n") == out.size() - 2;
    });
  }
  // Reads until a whole response head has arrived (for streamed responses).
  std::string read_head(std::chrono::milliseconds timeout) {
    return read_while(timeout, [](const std::string& out) { return out.find("\r\n\r\n") != std::string::npos; });
  }
  // Reads until `marker` has arrived, the server closes, or the timeout passes.
  std::string read_until_text(const std::string& marker, std::chrono::milliseconds timeout) {
    return read_while(timeout, [&marker](const std::string& out) { return out.find(marker) != std::string::npos; });
  }
  bool closed_by_server() const { return closed_; }
  static int count(const std::string& s, const std::string& what) {
    int n = 0;
    for (auto p = s.find(what); p != std::string::npos; p = s.find(what, p + 1)) ++n;
    return n;
  }

 private:
  // What arrives until done(what arrived) holds, the server closes (closed_by_server()), or the
  // timeout passes.
  template <class Done>
  std::string read_while(std::chrono::milliseconds timeout, Done done) {
    std::string out;
    const auto end = std::chrono::steady_clock::now() + timeout;
    while (!done(out)) {
      const auto left =
          std::chrono::duration_cast<std::chrono::milliseconds>(end - std::chrono::steady_clock::now()).count();
      if (left <= 0) break;
      pollfd p{fd_, POLLIN, 0};
      const int r = poll(&p, 1, int(left));
      if (r == 0) break;  // the timeout passed
      if (r < 0) continue;
      char buf[8192];
      const ssize_t n = recv(fd_, buf, sizeof buf, 0);
      if (n <= 0) {
        closed_ = true;
        break;
      }
      out.append(buf, std::size_t(n));
    }
    return out;
  }

  int fd_ = -1;
  bool connected_ = false, closed_ = false;
};

}  // namespace voxel::test
