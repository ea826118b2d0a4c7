#pragma once
// A thread-safe LRU cache of decoded tiles with a memory budget in bytes. Tiles pinned by a render
// (held through shared_ptr) stay alive while used even if evicted from the cache.
#include <cstdint>
#include <functional>
#include <list>
#include <memory>
#include <mutex>
#include <string>
#include <unordered_map>

#include "voxel/render/terrain.hpp"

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
  TileCacheStats stats() const;
  void clear();

 private:
  using Entry = std::pair<std::string, std::shared_ptr<const Tile>>;
  mutable std::mutex mutex_;
  std::list<Entry> lru_;  // front = most recently used
  std::unordered_map<std::string, std::list<Entry>::iterator> index_;
  TileCacheStats stats_;
};

}  // namespace voxel
