#pragma once
// Debian's nginx (nginx-light) for tests: a free loopback port, the config lines that move every
// file nginx writes into a prefix folder, and a foreground nginx process started and stopped with
// bounded waits. Used by the server's replica tests and the ingest's remote-input tests.
#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

namespace voxel::test {

inline constexpr const char* kNginx = "/usr/sbin/nginx";

// A port on 127.0.0.1 that was free a moment ago (bound to port 0, read back, released).
inline int free_loopback_port() {
  const int fd = socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a);
  socklen_t len = sizeof a;
  getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len);
  close(fd);
  return ntohs(a.sin_port);
}

// True once something accepts TCP connections on 127.0.0.1:port, polled until `timeout`.
inline bool wait_for_port(int port, std::chrono::milliseconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < end) {
    const int fd = socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(std::uint16_t(port));
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    const bool up = connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0;
    close(fd);
    if (up) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return false;
}

// The directives, inside `http { }`, that put nginx's temporary folders into `prefix`.
inline std::string nginx_temp_paths(const std::string& prefix) {
  return "  client_body_temp_path " + prefix + "/body;\n  proxy_temp_path " + prefix + "/proxy;\n  fastcgi_temp_path " +
         prefix + "/fastcgi;\n  uwsgi_temp_path " + prefix + "/uwsgi;\n  scgi_temp_path " + prefix + "/scgi;\n";
}

// nginx in the foreground (`-p prefix -c conf -g "daemon off;"`), stderr to prefix/nginx.stderr;
// stopped gracefully (SIGQUIT, then SIGKILL after 5 s) at destruction. The prefix folder must be
// readable by nginx's unprivileged workers when the tests run as root (mode 0755).
class NginxProcess {
 public:
  NginxProcess(const std::string& prefix, const std::string& conf_path) {
    // Everything the child needs is made before fork: between fork and exec only
    // async-signal-safe calls (the test process has threads).
    const std::string err = prefix + "/nginx.stderr";
    std::vector<std::string> args = {kNginx, "-p", prefix, "-c", conf_path, "-g", "daemon off;"};
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    pid_ = fork();
    if (pid_ == 0) {
      const int fd = open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      if (fd >= 0) {
        dup2(fd, 2);
        dup2(fd, 1);
      }
      execv(kNginx, argv.data());
      _exit(127);
    }
  }
  ~NginxProcess() { stop(); }
  NginxProcess(const NginxProcess&) = delete;
  NginxProcess& operator=(const NginxProcess&) = delete;
  pid_t pid() const { return pid_; }
  void stop() {
    if (pid_ <= 0) return;
    kill(pid_, SIGQUIT);
    const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(5);
    int status = 0;
    while (waitpid(pid_, &status, WNOHANG) == 0) {
      if (std::chrono::steady_clock::now() > end) {
        kill(pid_, SIGKILL);
        waitpid(pid_, &status, 0);
        break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    pid_ = -1;
  }

 private:
  pid_t pid_ = -1;
};

}  // namespace voxel::test
