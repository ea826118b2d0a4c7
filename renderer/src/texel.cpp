#include "voxel/render/texel.hpp"

#include <algorithm>
#include <cmath>
#include <mutex>
#include <unordered_map>

#include "voxel/core/block_pool.hpp"
#include "water.hpp"

namespace voxel {

TexelMap texel_map(const TerrainInfo& info, std::optional<double> sea_level_m, Rgb water) {
  TexelMap m;
  m.nodata = info.nodata_code;
  m.nodata_sea = info.nodata_is_sea && info.nodata_code >= 0;
  m.has_sea = bool(sea_level_m);
  if (!m.has_sea && !m.nodata_sea) return m;  // sea code, depth scale and colour unused
  const double sea_m = sea_level_m ? *sea_level_m : info.min_m;
  m.sea_code = float((sea_m - info.offset) / info.scale);
  if (m.has_sea) m.metres_per_code = info.scale;  // for the depth below the surface
  m.water = water;
  return m;
}

void fill_code_blocks(PackedTile& tile) {
  const int bw = (tile.w + kCodeBlock - 1) / kCodeBlock, bh = (tile.h + kCodeBlock - 1) / kCodeBlock;
  tile.code_max.assign(std::size_t(bw) * bh, -INFINITY);
  tile.code_min.assign(std::size_t(bw) * bh, INFINITY);
  // Each column's highest and lowest code over a band of 16 rows, then the band's blocks from
  // those: the first pass is elementwise (vectorised), where a max per block would be a chain of 256.
  std::vector<float> high(tile.w), low(tile.w);
  for (int band = 0; band < bh; ++band) {
    std::fill(high.begin(), high.end(), -INFINITY);
    std::fill(low.begin(), low.end(), INFINITY);
    for (int j = band * kCodeBlock, end = std::min(tile.h, j + kCodeBlock); j < end; ++j) {
      const Texel* t = tile.texel.get() + std::size_t(j) * tile.w;
      for (int i = 0; i < tile.w; ++i) {
        high[i] = std::max(high[i], t[i].code);
        low[i] = std::min(low[i], t[i].code);
      }
    }
    float* maxima = tile.code_max.data() + std::size_t(band) * bw;
    float* minima = tile.code_min.data() + std::size_t(band) * bw;
    for (int i = 0; i < tile.w; ++i) {
      maxima[i / kCodeBlock] = std::max(maxima[i / kCodeBlock], high[i]);
      minima[i / kCodeBlock] = std::min(minima[i / kCodeBlock], low[i]);
    }
  }
  // The neighbour differences likewise: per band, each column's largest |dx| (to the next column)
  // and |dy| (to the next row) elementwise, then per block; a pair across a block edge counts in
  // both blocks (the band's last row's dy also in the band below).
  tile.code_slope.assign(std::size_t(bw) * bh, 0);
  std::vector<float> dx(tile.w), dy(tile.w), edge_dy(tile.w);
  for (int band = 0; band < bh; ++band) {
    std::fill(dx.begin(), dx.end(), 0.0f);
    std::fill(dy.begin(), dy.end(), 0.0f);
    std::fill(edge_dy.begin(), edge_dy.end(), 0.0f);
    const int end = std::min(tile.h, (band + 1) * kCodeBlock);
    for (int j = band * kCodeBlock; j < end; ++j) {
      const Texel* t = tile.texel.get() + std::size_t(j) * tile.w;
      for (int i = 0; i + 1 < tile.w; ++i) dx[i] = std::max(dx[i], std::abs(t[i + 1].code - t[i].code));
      if (j + 1 >= tile.h) continue;
      float* into = j + 1 == end ? edge_dy.data() : dy.data();  // the band's last row crosses the edge
      for (int i = 0; i < tile.w; ++i) into[i] = std::max(into[i], std::abs(t[i + tile.w].code - t[i].code));
    }
    float* slope = tile.code_slope.data() + std::size_t(band) * bw;
    float* below = band + 1 < bh ? slope + bw : nullptr;
    for (int i = 0; i < tile.w; ++i) {
      const int blk = i / kCodeBlock;
      slope[blk] = std::max({slope[blk], dx[i], dy[i], edge_dy[i]});
      if (below) below[blk] = std::max(below[blk], edge_dy[i]);
      if ((i + 1) % kCodeBlock == 0 && i + 1 < tile.w) slope[blk + 1] = std::max(slope[blk + 1], dx[i]);
    }
  }
}

namespace {

// rgb: 3 bytes a sample.
PackedTile pack_texels(const std::uint16_t* code, const std::uint8_t* rgb, int w, int h, const TexelMap& map) {
  PackedTile p;
  p.w = w;
  p.h = h;
  const std::size_t n = std::size_t(w) * h;
  auto color = [rgb](std::size_t k) { return pack_rgb({rgb[3 * k], rgb[3 * k + 1], rgb[3 * k + 2]}); };
  std::shared_ptr<Texel[]> storage = make_block_array<Texel>(n);  // huge pages, reused blocks
  p.texel = storage;
  Texel* out = storage.get();
  if (map.nodata < 0 && !map.has_sea) {  // the common case, in a loop of its own
    for (std::size_t k = 0; k < n; ++k) out[k] = {color(k), float(code[k])};
    return p;
  }
  for (std::size_t k = 0; k < n; ++k) {
    const int c = code[k];
    if (c == map.nodata) {
      out[k] = map.nodata_sea ? Texel{pack_rgb(map.water), map.sea_code} : Texel{0, kNoTerrainCode};
    } else if (map.has_sea && float(c) < map.sea_code) {
      out[k] = {pack_rgb(water_color(map.water, (map.sea_code - c) * map.metres_per_code)), map.sea_code};
    } else {
      out[k] = {color(k), float(c)};
    }
  }
  return p;
}

}  // namespace

PackedTile pack_tile(const Tile& tile, const TexelMap& map) {
  static_assert(sizeof(Rgb) == 3);  // tile.color read as bytes
  return pack_tile(tile.code.data(), reinterpret_cast<const std::uint8_t*>(tile.color.data()), tile.w, tile.h, map);
}

PackedTile pack_tile(const std::uint16_t* code, const std::uint8_t* rgb, int w, int h, const TexelMap& map) {
  PackedTile p = pack_texels(code, rgb, w, h, map);
  fill_code_blocks(p);
  return p;
}

namespace {

// Keyed by the tile's address; the weak pointer tells a live tile from a new one at the address
// of a freed one. Entries whose tile is gone are dropped every so often, so the packed tiles
// follow the tile cache (they take 8 bytes a sample beside the tile's 5).
struct Entry {
  std::weak_ptr<const Tile> tile;
  TexelMap map;
  std::shared_ptr<const PackedTile> packed;
};
std::mutex g_mutex;
std::unordered_multimap<const Tile*, Entry> g_packed;  // one entry per map in use
std::size_t g_inserts = 0;

}  // namespace

std::shared_ptr<const PackedTile> packed_tile(const std::shared_ptr<const Tile>& tile, const TexelMap& map) {
  // The live entry for this tile and map; expired ones at the address are dropped.
  auto find = [&]() -> Entry* {
    auto [a, b] = g_packed.equal_range(tile.get());
    for (auto it = a; it != b;) {
      if (it->second.tile.expired()) {
        it = g_packed.erase(it);
      } else if (it->second.map == map) {
        return &it->second;
      } else {
        ++it;
      }
    }
    return nullptr;
  };
  {
    std::lock_guard lock(g_mutex);
    if (Entry* e = find()) return e->packed;
  }
  auto packed = std::make_shared<const PackedTile>(pack_tile(*tile, map));  // outside the lock: ~1 ms a megasample
  std::lock_guard lock(g_mutex);
  if (Entry* e = find()) return e->packed;  // another render packed it meanwhile
  g_packed.emplace(tile.get(), Entry{tile, map, packed});
  if (++g_inserts % 64 == 0) std::erase_if(g_packed, [](const auto& kv) { return kv.second.tile.expired(); });
  return packed;
}

std::shared_ptr<const PackedTile> Terrain::texels(int level, int tx, int ty, const TexelMap& map) const {
  return packed_tile(tile(level, tx, ty), map);
}

}  // namespace voxel
