// ServerContext construction (see context.hpp).
#include "context.hpp"

#include <malloc.h>

#include <chrono>

#include "memory_budget.hpp"
#include "voxel/core/block_pool.hpp"
#include "voxel/core/error.hpp"
#include "voxel/render/tile_store.hpp"

namespace voxel::server {

ServerContext::ServerContext(ServerConfig c, std::string instance_name, std::ostream* log)
    : config(std::move(c)),
      instance(std::move(instance_name)),
      cache(std::make_shared<TileCache>(std::uint64_t(config.tile_cache_mb) << 20)),
      gate(config.limits.max_concurrent_renders, config.limits.max_queued_renders,
           std::chrono::milliseconds(config.limits.queue_wait_ms)),
      interactive(config.lanes.interactive.max_cost, config.lanes.interactive.max_queued,
                  std::chrono::milliseconds(config.lanes.interactive.queue_wait_ms)),
      heavy(config.lanes.heavy.max_cost, config.lanes.heavy.max_queued,
            std::chrono::milliseconds(config.lanes.heavy.queue_wait_ms)),
      logger(log, parse_log_level(config.log_level), instance) {
  // Every request allocates and frees a few MB (the image, encoder buffers). glibc's defaults map
  // such blocks fresh and trim freed memory back to the OS, so each request would fault its pages
  // in again (docs/performance.md, "Server"). Keep them instead, up to 8 MiB: larger ones (a 4K
  // frame's buffers) are mapped and unmapped, so that a burst of them is not kept by the workers'
  // arenas (issue 31; IdleTrim returns the rest after idle).
  mallopt(M_MMAP_THRESHOLD, 8 << 20);
  mallopt(M_TRIM_THRESHOLD, 512 << 20);
  png.encoder = config.png.encoder == "libpng" ? codec::PngEncoder::libpng : codec::PngEncoder::fast;
  png.level = config.png.zlib_level;
  png.threads = 1;
  // The budget is the process's (the stores are shared by every dataset); the last server made
  // sets it, and its log reports the store full.
  set_store_disk_budget(std::uint64_t(config.tile_store_mb) << 20, [this](const std::string& message) {
    logger.log(LogLevel::warn, {{"msg", message}});
  });
  catalog = std::make_unique<Catalog>(config, cache);
  // The first requests' buffers in memory faulted in now, before the server listens, so that a
  // fresh server's first views do not pay for the faults (docs/performance.md, "Server").
  check_memory_reserve(config.memory_reserve_mb);
  const auto t0 = std::chrono::steady_clock::now();
  std::size_t reserved = 0;
  try {
    reserved = reserve_blocks(std::size_t(config.memory_reserve_mb) << 20);
  } catch (const std::bad_alloc&) {  // the memory went between the check and the mapping
    throw Error("memory_reserve_mb", std::to_string(config.memory_reserve_mb) + " MiB could not be allocated");
  }
  if (reserved)
    logger.log(LogLevel::info,
               {{"msg", "memory reserved"},
                {"mb", reserved >> 20},
                {"ms", std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count()}});
}

ServerContext::~ServerContext() { set_store_disk_budget(0, nullptr); }

std::string ServerContext::render_settings() const {
  const char* png_encoder = png.encoder == codec::PngEncoder::libpng ? "libpng adaptive"
                            : png.level == 1                         ? "isa-l"
                                                                     : "libdeflate";
  return std::string("voxel ") + VOXEL_VERSION + "|png " + png_encoder + " z" + std::to_string(png.level) +
         "|jpeg turbo 420 fastdct|webp m0";
}

namespace {
// The lane of a preset: high and reference are the slow ones (heavy), the rest interactive.
bool heavy_quality(const Quality& quality) { return quality.reference || quality.name == "high"; }
}  // namespace

RenderGate& ServerContext::lane_gate(const Quality& quality) { return heavy_quality(quality) ? heavy : interactive; }

const LaneConfig& ServerContext::lane_config(const Quality& quality) const {
  return heavy_quality(quality) ? config.lanes.heavy : config.lanes.interactive;
}

// Weights: a preset's time per pixel relative to `fast`, rounded; the lanes' max_cost is in these
// units, so they stay as configured (docs/performance.md, "Server", has the ratios measured now).
double ServerContext::render_cost(const Quality& quality, int width, int height) {
  const double mpix = double(width) * height / 1e6;
  double weight = 1;
  if (quality.reference)
    weight = 1000;
  else if (quality.name == "high")
    weight = 12;
  else if (quality.name == "balanced")
    weight = 3;
  return mpix * weight;
}

}  // namespace voxel::server
