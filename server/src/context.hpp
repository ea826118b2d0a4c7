#pragma once
// Everything the routes share: the config, the datasets, the limits, the metrics and the log.
#include <atomic>
#include <memory>
#include <string>

#include "access_log.hpp"
#include "catalog.hpp"
#include "metrics.hpp"
#include "render_gate.hpp"
#include "render_request.hpp"
#include "voxel/codec/png.hpp"
#include "voxel/config/config.hpp"
#include "voxel/render/budget.hpp"
#include "voxel/render/quality.hpp"
#include "voxel/render/tile_cache.hpp"

namespace voxel::server {

struct ServerContext {
  ServerConfig config;
  std::string instance;  // replica name: config.instance, or host:port
  std::shared_ptr<TileCache> cache;
  std::unique_ptr<Catalog> catalog;
  Metrics metrics;
  RenderGate gate;         // renders (and flyovers) running at once: limits.max_concurrent_renders
  RenderGate interactive;  // lanes by cost (config.lanes): fast and balanced
  RenderGate heavy;        // high and reference
  Logger logger;
  CostModels cost_models;                // budget_ms: one cost model per dataset, image size and preset
  codec::PngOptions png;                 // every PNG the server makes: config png.encoder and png.zlib_level
  std::atomic<bool> ready{false};        // false while starting and while draining (readyz answers 503)
  std::atomic<bool> cut_streams{false};  // draining and drain_s nearly over: streams end now

  ServerContext(ServerConfig c, std::string instance_name, std::ostream* log);
  ~ServerContext();  // the tile stores' budget unset (its report wrote to this logger)
  ServerContext(const ServerContext&) = delete;
  ServerContext& operator=(const ServerContext&) = delete;
  // Identifies everything besides the request and the dataset that changes the bytes of an image.
  std::string render_settings() const;
  // The lane of a quality preset and the cost of a render in it (megapixels x the preset's weight).
  RenderGate& lane_gate(const Quality& quality);
  const LaneConfig& lane_config(const Quality& quality) const;
  static double render_cost(const Quality& quality, int width, int height);
};

}  // namespace voxel::server
