#pragma once
// The sweep's sample word: a sample's colour, as the frame stores a pixel, and its height code
// side by side in 8 bytes, so that a sample is one load from one cache line. Tiles are packed
// into this form once, the first time a render pins them, and the packed form lives as long as
// the tile does.
//
// The height is stored as a float *code* (not yet in cells) so that the packed form does not
// depend on the render's vertical exaggeration: the sweep maps it to a screen row with one
// multiply-add per sample (row = a + b * code). Codes are integers below 2^16, exact in float.
//
// Mapping a height per sample (nodata, a water surface) belongs in pack_tile(): e.g. a nodata
// code stored as kNoTerrainCode projects below every screen row, so such a sample is neither drawn
// nor occludes, and the sweep's loop pays nothing for it.
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "voxel/core/image.hpp"
#include "voxel/render/terrain.hpp"

namespace voxel {

// A frame pixel and a texel colour: 0x00BBGGRR (R in the lowest byte).
using Pixel = std::uint32_t;
inline Pixel pack_rgb(Rgb c) { return Pixel(c.r) | Pixel(c.g) << 8 | Pixel(c.b) << 16; }
inline Rgb unpack_rgb(Pixel p) { return {std::uint8_t(p), std::uint8_t(p >> 8), std::uint8_t(p >> 16)}; }

struct Texel {
  Pixel color;
  float code;  // height code (metres = offset + scale * code)
};
static_assert(sizeof(Texel) == 8);

// A code that projects below any screen row for any camera the contract allows (for nodata).
constexpr float kNoTerrainCode = -1e30f;

struct PackedTile {
  int w = 0, h = 0;
  // w * h, row-major as Tile: a pooled block (voxel/core/block_pool.hpp), left as it comes (a
  // vector would zero it; pack_tile and the texel store write each texel once).
  std::shared_ptr<const Texel[]> texel;
  // The highest code of each kCodeBlock x kCodeBlock block of the tile (row-major, ceil(w / 16)
  // a row): the sweep skips a depth step whose ground line cannot rise above what it has drawn.
  std::vector<float> code_max;
  // The lowest code of each block, laid out as code_max (kNoTerrainCode where a block has
  // nodata): max - min bounds what the terrain under a run of depth steps can do to the image,
  // so that a sweep with a tolerance can skip steps over flat ground (docs/camera.md).
  std::vector<float> code_min;
  // The largest difference of two neighbouring codes (in x or in y, within the tile) in each
  // block, laid out as code_max, a pair across a block edge in both blocks: along a ray the ground
  // leaves a sample's code by at most this per sample crossed, a bound far tighter than max - min
  // over short skips (the tolerance's, docs/camera.md).
  std::vector<float> code_slope;
};

inline constexpr int kCodeBlock = 16;
// Fills tile.code_max, code_min and code_slope from its texels (two passes over the tile). Made on
// packing and on reading the texel store, never stored: the store's layout is unchanged.
void fill_code_blocks(PackedTile& tile);

// How codes map to packed texels (issue 10): nodata to kNoTerrainCode (void) or to the water
// surface (sea); with a sea level, every code below it to the sea code in the water colour,
// darker with depth (water.hpp). The default maps nothing.
struct TexelMap {
  int nodata = -1;             // the nodata code, -1: none
  bool nodata_sea = false;     // nodata is water at sea_code (else void)
  bool has_sea = false;        // codes below sea_code are water
  float sea_code = 0;          // the water surface as a (fractional) code
  double metres_per_code = 1;  // for the depth below the surface
  Rgb water{0, 0, 0};
  bool operator==(const TexelMap&) const = default;
};

// The map a view packs under: nodata as the dataset says, and with a sea level (metres; unset:
// none, nodata marked as sea then lies at min_m) the water below it in `water`. Fields that do not
// change the packing are left at their defaults, so that maps packing alike compare equal.
TexelMap texel_map(const TerrainInfo& info, std::optional<double> sea_level_m, Rgb water);

PackedTile pack_tile(const Tile& tile, const TexelMap& map = {});
// The same from w x h codes and RGB bytes (3 a sample), row-major: a tile not yet in a Tile.
PackedTile pack_tile(const std::uint16_t* code, const std::uint8_t* rgb, int w, int h, const TexelMap& map);

// The packed form of a tile under a map: made on first use, shared by every render while the
// tile lives (one packed form per map in use). Thread-safe.
std::shared_ptr<const PackedTile> packed_tile(const std::shared_ptr<const Tile>& tile, const TexelMap& map = {});

}  // namespace voxel
