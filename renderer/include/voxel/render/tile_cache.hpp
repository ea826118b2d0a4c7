#pragma once
// A thread-safe LRU cache of decoded tiles and of packed tiles (the sweep's texels, read from a
// dataset's texel store) under one memory budget in bytes. Tiles pinned by a render (held through
// shared_ptr) stay alive while used even if evicted from the cache.
#include <cstdint>
#include <functional>
#include <list>
#include <memory>
#include <mutex>
#include <string>
#include <unordered_map>

#include "voxel/render/terrain.hpp"
#include "voxel/render/texel.hpp"

namespace voxel {

struct TileCacheStats {
  std::uint64_t hits = 0, misses = 0, evictions = 0;
  std::uint64_t bytes = 0, budget = 0, entries = 0;
};

class TileCache {
 public:
  explicit TileCache(std::uint64_t budget_bytes = std::uint64_t(512) << 20);
  // Returns the cached tile for `key` or calls `load` (outside the lock) and caches its result.
  std::shared_ptr<const Tile> get(const std::string& key, const std::function<std::shared_ptr<const Tile>()>& load);
  // The same for packed tiles (keys must not collide with the decoded tiles' keys).
  std::shared_ptr<const PackedTile> get_texels(const std::string& key,
                                               const std::function<std::shared_ptr<const PackedTile>()>& load);
  TileCacheStats stats() const;
  void clear();

 private:
  struct Entry {
    std::string key;
    std::shared_ptr<const void> value;
    std::uint64_t bytes;
  };
  std::shared_ptr<const void> find_or_load(
      const std::string& key, const std::function<std::pair<std::shared_ptr<const void>, std::uint64_t>()>& load);
  mutable std::mutex mutex_;
  std::list<Entry> lru_;  // front = most recently used
  std::unordered_map<std::string, std::list<Entry>::iterator> index_;
  TileCacheStats stats_;
};

}  // namespace voxel
