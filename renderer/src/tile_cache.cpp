#include "voxel/render/tile_cache.hpp"

namespace voxel {

TileCache::TileCache(std::uint64_t budget_bytes) { stats_.budget = budget_bytes; }

std::shared_ptr<const Tile> TileCache::get(const std::string& key,
                                           const std::function<std::shared_ptr<const Tile>()>& load) {
  return std::static_pointer_cast<const Tile>(find_or_load(key, [&] {
    std::shared_ptr<const Tile> t = load();
    return std::pair<std::shared_ptr<const void>, std::uint64_t>(t, t->bytes());
  }));
}

std::shared_ptr<const PackedTile> TileCache::get_texels(
    const std::string& key, const std::function<std::shared_ptr<const PackedTile>()>& load) {
  return std::static_pointer_cast<const PackedTile>(find_or_load(key, [&] {
    std::shared_ptr<const PackedTile> t = load();
    return std::pair<std::shared_ptr<const void>, std::uint64_t>(
        t, std::uint64_t(t->w) * t->h * sizeof(Texel) +
               (t->code_max.size() + t->code_min.size() + t->code_slope.size()) * sizeof(float));
  }));
}

std::shared_ptr<const void> TileCache::find_or_load(
    const std::string& key, const std::function<std::pair<std::shared_ptr<const void>, std::uint64_t>()>& load) {
  {
    std::lock_guard lock(mutex_);
    auto it = index_.find(key);
    if (it != index_.end()) {
      lru_.splice(lru_.begin(), lru_, it->second);
      ++stats_.hits;
      return it->second->value;
    }
    ++stats_.misses;
  }
  // Decode outside the lock: two threads may load the same tile at once; the second insert wins
  // nothing and is dropped, which costs time but never correctness.
  auto [value, bytes] = load();
  std::lock_guard lock(mutex_);
  auto it = index_.find(key);
  if (it != index_.end()) return it->second->value;
  lru_.push_front({key, value, bytes});
  index_[key] = lru_.begin();
  stats_.bytes += bytes;
  // Evict least recently used tiles past the budget (never the one just loaded).
  while (stats_.bytes > stats_.budget && lru_.size() > 1) {
    auto& victim = lru_.back();
    stats_.bytes -= victim.bytes;
    index_.erase(victim.key);
    lru_.pop_back();
    ++stats_.evictions;
  }
  stats_.entries = lru_.size();
  return value;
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
