#pragma once
// Shared by the server tests: generated datasets on disk, an in-process server on a loopback
// port, and child processes (`voxel serve`, `voxel render`, nginx) with bounded waits.
#include <sys/types.h>

#include <chrono>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <httplib.h>

#include "support/generated_dataset.hpp"
#include "voxel/config/config.hpp"
#include "voxel/core/image.hpp"
#include "voxel/server/server.hpp"

namespace voxel::test {

// A fresh folder under /tmp, removed with everything in it on destruction.
class TempDir {
 public:
  TempDir();
  ~TempDir();
  const std::string& path() const { return path_; }
  std::string operator/(const std::string& name) const { return path_ + "/" + name; }

 private:
  std::string path_;
};

// A server on 127.0.0.1 with an OS-chosen port, running on its own thread.
class LiveServer {
 public:
  explicit LiveServer(ServerConfig config, std::ostream* log = nullptr);
  ~LiveServer();
  int port() const { return port_; }
  httplib::Client client() const;
  RenderServer& server() { return *server_; }
  void stop();

 private:
  std::unique_ptr<RenderServer> server_;
  std::thread thread_;
  int port_ = 0;
};

// A config for tests: bind 127.0.0.1, port 0, no logs, small limits.
ServerConfig test_config(const std::string& datasets_dir);

// Writes the generated dataset "hills" (300 x 200 cells, 2 levels) to `dir`/datasets/hills and
// returns `dir`/datasets, the folder a server's config names.
std::string write_hills_datasets(const TempDir& dir);

// A child process with stdout captured (stderr to a file).
class ChildProcess {
 public:
  ChildProcess(const std::vector<std::string>& argv, const std::map<std::string, std::string>& extra_env = {},
               const std::string& stderr_path = "/dev/null");
  ~ChildProcess();  // SIGKILL if still running
  pid_t pid() const { return pid_; }
  // Next line of stdout, or nullopt on timeout / end of file.
  std::optional<std::string> read_line(std::chrono::milliseconds timeout);
  void signal(int sig);
  // Exit status (or 128 + signal), or nullopt if still running after timeout.
  std::optional<int> wait(std::chrono::milliseconds timeout);

 private:
  pid_t pid_ = -1;
  int out_fd_ = -1;
  std::string buffer_;
  std::optional<int> status_;
};

// Starts `voxel serve` with the args and returns its port (from its "listening on" line).
int start_voxel_serve(ChildProcess& process);

// Decodes a PNG held in memory (via a temporary file and the renderer's reader).
Image decode_png_rgb(const std::string& bytes);
GreyImage decode_png_grey(const std::string& bytes);

// Polls GET path until it answers 200 or the timeout passes.
bool wait_for_http(int port, const std::string& path, std::chrono::milliseconds timeout);

nlohmann::json parse_json(const std::string& body);

// This process's resident set (VmRSS of /proc/self/status) in KiB, -1 when unreadable.
long rss_kib();

}  // namespace voxel::test
