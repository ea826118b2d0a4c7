// ServerContext construction (see context.hpp).
#include "context.hpp"

namespace voxel::server {

ServerContext::ServerContext(ServerConfig c, std::string instance_name, std::ostream* log)
    : config(std::move(c)),
      instance(std::move(instance_name)),
      cache(std::make_shared<TileCache>(std::uint64_t(config.tile_cache_mb) << 20)),
      gate(config.limits.max_concurrent_renders, config.limits.max_queued_renders,
           std::chrono::milliseconds(config.limits.queue_wait_ms)),
      logger(log, parse_log_level(config.log_level), instance) {
  png.zlib_level = config.png.zlib_level;
  png.filter_none = config.png.filter_none;
  catalog = std::make_unique<Catalog>(config, cache);
}

std::string ServerContext::render_settings() const {
  return std::string("voxel ") + VOXEL_VERSION + "|png z" + std::to_string(png.zlib_level) +
         (png.filter_none ? " none" : " adaptive");
}

}  // namespace voxel::server
