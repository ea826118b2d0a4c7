#pragma once
// The HTTP render service behind `voxel serve` (docs/api.md), usable in-process by tests:
//   RenderServer s(config, &std::cerr);  int port = s.bind();  std::thread t([&]{ s.run(); });
//   ...  s.stop();  t.join();
#include <cstdint>
#include <iosfwd>
#include <memory>
#include <string>
#include <vector>

#include "voxel/config/config.hpp"

namespace voxel {

struct ServedRoute {
  std::string method, path;  // path in OpenAPI form, "/v1/datasets/{name}"
};

class RenderServer {
 public:
  // Opens the configured map pairs and checks the datasets folder (Error naming the key).
  // Log lines (one JSON object each) go to `log`; null: no logs.
  RenderServer(ServerConfig config, std::ostream* log);
  ~RenderServer();
  RenderServer(const RenderServer&) = delete;
  RenderServer& operator=(const RenderServer&) = delete;

  // Binds config.bind:config.port (port 0: any free port). Returns the port; throws Error("port").
  int bind();
  // Serves until stop(); returns once every in-flight request has been answered.
  void run();
  // Readiness off (GET /readyz answers 503) then stop accepting; run() returns after draining.
  // Safe from any thread; idempotent.
  void stop();
  bool running() const;
  int port() const;
  // The replica name (X-Voxel-Instance, logs): config.instance, or host:port with the port bound.
  const std::string& instance() const;
  // Connections open now, and those closed to make room at the cap or out of descriptors.
  int open_connections() const;
  std::int64_t evicted_connections() const;
  // After bind(): the URLs the server answers on (every interface address when bound to a
  // wildcard such as 0.0.0.0), loopback first.
  std::vector<std::string> urls() const;
  std::vector<ServedRoute> routes() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace voxel
