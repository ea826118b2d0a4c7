#include "texel.hpp"

#include <mutex>
#include <unordered_map>

namespace voxel {

PackedTile pack_tile(const Tile& tile) {
  PackedTile p;
  p.w = tile.w;
  p.h = tile.h;
  p.texel.resize(tile.code.size());
  for (std::size_t k = 0; k < p.texel.size(); ++k) p.texel[k] = {pack_rgb(tile.color[k]), float(tile.code[k])};
  return p;
}

namespace {

// Keyed by the tile's address; the weak pointer tells a live tile from a new one at the address
// of a freed one. Entries whose tile is gone are dropped every so often, so the packed tiles
// follow the tile cache (they take 8 bytes a sample beside the tile's 5).
struct Entry {
  std::weak_ptr<const Tile> tile;
  std::shared_ptr<const PackedTile> packed;
};
std::mutex g_mutex;
std::unordered_map<const Tile*, Entry> g_packed;
std::size_t g_inserts = 0;

}  // namespace

std::shared_ptr<const PackedTile> packed_tile(const std::shared_ptr<const Tile>& tile) {
  {
    std::lock_guard lock(g_mutex);
    auto it = g_packed.find(tile.get());
    if (it != g_packed.end() && !it->second.tile.expired()) return it->second.packed;
  }
  auto packed = std::make_shared<const PackedTile>(pack_tile(*tile));  // outside the lock: ~1 ms a megasample
  std::lock_guard lock(g_mutex);
  Entry& e = g_packed[tile.get()];
  if (!e.tile.expired()) return e.packed;  // another render packed it meanwhile
  e = {tile, packed};
  if (++g_inserts % 64 == 0)
    std::erase_if(g_packed, [](const auto& kv) { return kv.second.tile.expired(); });
  return packed;
}

}  // namespace voxel
