#include "voxel/render/tile_cache.hpp"

namespace voxel {

TileCache::TileCache(std::uint64_t budget_bytes) { stats_.budget = budget_bytes; }

std::shared_ptr<const Tile> TileCache::get(const std::string& key,
                                           const std::function<std::shared_ptr<const Tile>()>& load) {
  {
    std::lock_guard lock(mutex_);
    auto it = index_.find(key);
    if (it != index_.end()) {
      lru_.splice(lru_.begin(), lru_, it->second);
      ++stats_.hits;
      return it->second->second;
    }
    ++stats_.misses;
  }
  // Decode outside the lock: two threads may load the same tile at once; the second insert wins
  // nothing and is dropped, which costs time but never correctness.
  std::shared_ptr<const Tile> tile = load();
  std::lock_guard lock(mutex_);
  auto it = index_.find(key);
  if (it != index_.end()) return it->second->second;
  lru_.emplace_front(key, tile);
  index_[key] = lru_.begin();
  stats_.bytes += tile->bytes();
  // Evict least recently used tiles past the budget (never the one just loaded).
  while (stats_.bytes > stats_.budget && lru_.size() > 1) {
    auto& victim = lru_.back();
    stats_.bytes -= victim.second->bytes();
    index_.erase(victim.first);
    lru_.pop_back();
    ++stats_.evictions;
  }
  stats_.entries = lru_.size();
  return tile;
}

TileCacheStats TileCache::stats() const {
  std::lock_guard lock(mutex_);
  TileCacheStats s = stats_;
  s.entries = lru_.size();
  return s;
}

void TileCache::clear() {
  std::lock_guard lock(mutex_);
  lru_.clear();
  index_.clear();
  stats_.bytes = 0;
  stats_.entries = 0;
}

}  // namespace voxel
