#pragma once
// Counters and histograms exported at GET /metrics in the Prometheus text format (version 0.0.4).
// Route labels are route patterns ("/v1/datasets/{name}"), never raw paths, so the number of
// series stays bounded whatever clients send.
#include <array>
#include <cstdint>
#include <map>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

#include "voxel/render/dataset.hpp"
#include "voxel/render/tile_cache.hpp"

namespace voxel::server {

// Cumulative histogram over fixed upper bounds in seconds.
class Histogram {
 public:
  explicit Histogram(std::vector<double> bounds);
  void observe(double seconds);
  // Appends the _bucket, _sum and _count lines of `name` with the extra `labels` ("" or `a="b"`).
  void write(std::string& out, const std::string& name, const std::string& labels) const;

 private:
  std::vector<double> bounds_;
  std::vector<std::uint64_t> counts_;  // per bucket, not cumulative; last one is +Inf
  double sum_ = 0;
  std::uint64_t count_ = 0;
};

struct GaugeValues {
  int renders_running = 0, renders_waiting = 0;
  bool ready = false;
  TileCacheStats cache;
  TileSourceCounts tiles_read;
};

class Metrics {
 public:
  Metrics();
  void observe_request(const std::string& route, int status, double seconds);
  void observe_render(double seconds);
  void observe_encode(double seconds);
  void observe_queue(double seconds);      // wait for the lane and the render slot
  void count_rejected();                   // 503 past the concurrency limit
  void count_degraded();                   // served at a larger tolerance instead of a 503 (degrade)
  void count_cancelled(bool by_deadline);  // renders stopped: deadline (504) or client gone
  std::string prometheus_text(const GaugeValues& gauges) const;

 private:
  mutable std::mutex mutex_;
  std::map<std::pair<std::string, int>, std::uint64_t> requests_;
  std::map<std::string, Histogram> latency_;  // by route
  Histogram render_, encode_, queue_;
  std::uint64_t rejected_ = 0, degraded_ = 0, cancelled_deadline_ = 0, cancelled_client_ = 0;
};

}  // namespace voxel::server
