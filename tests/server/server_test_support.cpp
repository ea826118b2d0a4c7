// Test helpers (see server_test_support.hpp).
#include "server_test_support.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "voxel/render/dataset.hpp"
#include "voxel/render/png.hpp"

extern char** environ;

namespace voxel::test {

namespace fs = std::filesystem;

TempDir::TempDir() {
  char tmpl[] = "/tmp/voxel-server-test-XXXXXX";
  if (!mkdtemp(tmpl)) throw std::runtime_error("mkdtemp failed");
  path_ = tmpl;
}

TempDir::~TempDir() {
  std::error_code ec;
  fs::remove_all(path_, ec);
}

ServerConfig test_config(const std::string& datasets_dir) {
  ServerConfig c;
  c.bind = "127.0.0.1";
  c.port = 0;
  c.datasets = datasets_dir;
  c.threads = 8;
  c.render_threads = 1;
  c.tile_cache_mb = 64;
  c.instance = "test";
  c.cors.allowed_origins = {"*"};  // the suites check CORS answers; the default allows none
  c.limits.max_width = 2000;
  c.limits.max_height = 2000;
  c.limits.max_pixels = 1000000;
  c.limits.max_distance = 5000;
  c.limits.max_body_bytes = 64 * 1024;
  c.timeouts.read_s = 2;
  c.timeouts.keep_alive_s = 1;
  c.timeouts.body_ms = 1000;
  return c;
}

std::string write_hills_datasets(const TempDir& dir) {
  fs::create_directories(dir / "datasets");
  write_generated_dataset(dir / "datasets/hills");
  return dir / "datasets";
}

LiveServer::LiveServer(ServerConfig config, std::ostream* log)
    : server_(std::make_unique<RenderServer>(std::move(config), log)) {
  port_ = server_->bind();
  thread_ = std::thread([this] { server_->run(); });
  if (!wait_for_http(port_, "/healthz", std::chrono::seconds(10))) throw std::runtime_error("server did not start");
}

LiveServer::~LiveServer() { stop(); }

void LiveServer::stop() {
  if (!thread_.joinable()) return;
  server_->stop();
  thread_.join();
}

httplib::Client LiveServer::client() const {
  httplib::Client c("127.0.0.1", port_);
  c.set_connection_timeout(5);
  c.set_read_timeout(30);
  return c;
}

ChildProcess::ChildProcess(const std::vector<std::string>& argv, const std::map<std::string, std::string>& extra_env,
                           const std::string& stderr_path) {
  // Everything the child needs is made before fork: the test process has threads (servers, pools),
  // and between fork and exec only async-signal-safe calls are allowed (no allocation, no setenv).
  std::vector<std::string> env_text;
  for (char** e = environ; *e; ++e) {
    const std::string entry = *e;
    const auto eq = entry.find('=');
    if (eq == std::string::npos || !extra_env.count(entry.substr(0, eq))) env_text.push_back(entry);
  }
  for (const auto& [k, v] : extra_env) env_text.push_back(k + "=" + v);
  std::vector<char*> env, args;
  for (auto& e : env_text) env.push_back(e.data());
  env.push_back(nullptr);
  for (auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  int pipefd[2];
  if (pipe(pipefd) != 0) throw std::runtime_error("pipe failed");
  pid_ = fork();
  if (pid_ < 0) throw std::runtime_error("fork failed");
  if (pid_ == 0) {
    dup2(pipefd[1], 1);
    int err = open(stderr_path.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
    if (err >= 0) dup2(err, 2);
    close(pipefd[0]);
    close(pipefd[1]);
    // Signals blocked by the test runner must not stay blocked in the child.
    sigset_t none;
    sigemptyset(&none);
    sigprocmask(SIG_SETMASK, &none, nullptr);
    execve(args[0], args.data(), env.data());
    _exit(127);
  }
  close(pipefd[1]);
  out_fd_ = pipefd[0];
}

ChildProcess::~ChildProcess() {
  if (!status_ && pid_ > 0) {
    kill(pid_, SIGKILL);
    wait(std::chrono::seconds(10));
  }
  if (out_fd_ >= 0) close(out_fd_);
}

std::optional<std::string> ChildProcess::read_line(std::chrono::milliseconds timeout) {
  auto deadline = std::chrono::steady_clock::now() + timeout;
  while (true) {
    auto nl = buffer_.find('\n');
    if (nl != std::string::npos) {
      std::string line = buffer_.substr(0, nl);
      buffer_.erase(0, nl + 1);
      return line;
    }
    auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) return std::nullopt;
    pollfd p{out_fd_, POLLIN, 0};
    if (poll(&p, 1, int(left.count())) <= 0) return std::nullopt;
    char buf[4096];
    ssize_t n = ::read(out_fd_, buf, sizeof buf);
    if (n <= 0) return std::nullopt;
    buffer_.append(buf, std::size_t(n));
  }
}

void ChildProcess::signal(int sig) {
  if (!status_) kill(pid_, sig);
}

std::optional<int> ChildProcess::wait(std::chrono::milliseconds timeout) {
  if (status_) return status_;
  auto deadline = std::chrono::steady_clock::now() + timeout;
  while (true) {
    int st = 0;
    pid_t r = waitpid(pid_, &st, WNOHANG);
    if (r == pid_) {
      status_ = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
      return status_;
    }
    if (std::chrono::steady_clock::now() > deadline) return std::nullopt;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

int start_voxel_serve(ChildProcess& process) {
  for (int i = 0; i < 5; ++i) {
    auto line = process.read_line(std::chrono::seconds(20));
    if (!line) break;
    auto at = line->find("listening on http://");
    if (at == std::string::npos) continue;
    auto colon = line->rfind(':');
    return std::stoi(line->substr(colon + 1));
  }
  throw std::runtime_error("voxel serve did not report its port");
}

Image decode_png_rgb(const std::string& bytes) {
  TempDir dir;
  std::ofstream(dir / "x.png", std::ios::binary) << bytes;
  return read_png_rgb(dir / "x.png");
}

GreyImage decode_png_grey(const std::string& bytes) {
  TempDir dir;
  std::ofstream(dir / "x.png", std::ios::binary) << bytes;
  return read_png_grey(dir / "x.png");
}

bool wait_for_http(int port, const std::string& path, std::chrono::milliseconds timeout) {
  auto deadline = std::chrono::steady_clock::now() + timeout;
  httplib::Client c("127.0.0.1", port);
  c.set_connection_timeout(1);
  while (std::chrono::steady_clock::now() < deadline) {
    auto r = c.Get(path.c_str());
    if (r && r->status == 200) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return false;
}

nlohmann::json parse_json(const std::string& body) { return nlohmann::json::parse(body, nullptr, false); }

long rss_kib() {
  std::ifstream f("/proc/self/status");
  std::string line;
  while (std::getline(f, line))
    if (line.rfind("VmRSS:", 0) == 0) return std::stol(line.substr(6));
  return -1;
}

}  // namespace voxel::test
