// `voxel serve [--config FILE] [--bind ADDR] [--port N] [--datasets DIR]`: loads the config
// (file, then VOXEL_* environment variables, then flags), serves until SIGTERM or SIGINT, then
// drains in-flight requests and returns (exit status 0).
#include <pthread.h>
#include <signal.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <iostream>
#include <mutex>
#include <thread>

#include <nlohmann/json.hpp>

#include "progress.hpp"
#include "serve_cli.hpp"
#include "voxel/config/config.hpp"
#include "voxel/core/utc_timestamp.hpp"
#include "voxel/server/server.hpp"

namespace voxel {
namespace {

struct ServeOptions {
  std::string config;
  ConfigFlags flags;
};

// Waits for SIGTERM/SIGINT (blocked in every thread, so only this one sees them) and stops the
// server; if draining takes longer than drain_s the process exits 1 rather than hang.
class SignalWatcher {
 public:
  SignalWatcher(RenderServer& server, int drain_s, std::string instance)
      : server_(server), drain_s_(drain_s), instance_(std::move(instance)) {
    thread_ = std::thread([this] { watch(); });
  }
  ~SignalWatcher() {
    {
      std::lock_guard lock(mutex_);
      finished_ = true;
    }
    done_.notify_all();
    thread_.join();
  }

 private:
  void watch() {
    sigset_t set;
    sigemptyset(&set);
    sigaddset(&set, SIGTERM);
    sigaddset(&set, SIGINT);
    timespec poll{0, 200 * 1000 * 1000};
    while (true) {
      {
        std::lock_guard lock(mutex_);
        if (finished_) return;
      }
      int sig = sigtimedwait(&set, nullptr, &poll);
      if (sig == SIGTERM || sig == SIGINT) break;
    }
    server_.stop();  // logs "stop requested: draining" (the server's logger: ts, instance)
    std::unique_lock lock(mutex_);
    if (!done_.wait_for(lock, std::chrono::seconds(drain_s_), [this] { return finished_; })) {
      std::cerr << nlohmann::json{{"msg", "drain timed out: exiting with requests in flight"},
                                  {"level", "error"},
                                  {"ts", utc_timestamp_ms()},
                                  {"instance", instance_}}
                       .dump()
                << std::endl;
      std::_Exit(1);
    }
  }

  RenderServer& server_;
  int drain_s_;
  std::string instance_;
  std::mutex mutex_;
  std::condition_variable done_;
  bool finished_ = false;
  std::thread thread_;
};

void run_serve(const ServeOptions& options) {
  ServerConfig config = load_server_config(options.config, process_environment(), options.flags);
  if (cli::verbose()) config.log_level = "debug";  // -v: debug logs; -q: warnings and errors only
  if (cli::quiet() && (config.log_level == "info" || config.log_level == "debug")) config.log_level = "warn";
  // Block the signals before any thread exists: every thread inherits the mask.
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGTERM);
  sigaddset(&set, SIGINT);
  pthread_sigmask(SIG_BLOCK, &set, nullptr);
  signal(SIGPIPE, SIG_IGN);  // a client that hangs up must not kill the process

  RenderServer server(config, &std::cerr);
  server.bind();
  // One line per address actually bound (every interface's when bind is a wildcard).
  for (const auto& url : server.urls()) std::cout << "voxel serve: listening on " << url << std::endl;
  SignalWatcher watcher(server, config.timeouts.drain_s, server.instance());
  server.run();
}

}  // namespace

void add_serve_command(CLI::App& app) {
  auto options = std::make_shared<ServeOptions>();
  auto* cmd = app.add_subcommand("serve", "HTTP render service: GET /v1/render, the viewer at /, /metrics");
  cmd->add_option("--config", options->config, "JSON config file (default: built-in defaults, as config/voxel.json)");
  cmd->add_option("--bind", options->flags.bind, "address to listen on (overrides bind)");
  cmd->add_option("--port", options->flags.port, "TCP port, 0 for any free one (overrides port)");
  cmd->add_option("--datasets", options->flags.datasets, "folder of datasets (overrides datasets)");
  cmd->callback([options] { run_serve(*options); });
}

}  // namespace voxel
