#pragma once
// One XYZ web-map tile (web_mercator.hpp) of a georeferenced dataset, resampled by GDAL's warper
// (bilinear, exact transformer) from the pyramid level whose samples match the tile's pixels: the
// coarsest level k with 2^k level-0 cells per tile pixel or fewer, so the source is at most twice
// as fine as the tile and the window read is at most ~512 x 512 samples (times the projection's
// distortion; capped at kMaxWindow per side by going coarser).
#include <cstdint>
#include <optional>
#include <vector>

#include "catalog.hpp"
#include "web_mercator.hpp"

namespace voxel::server {

constexpr int kMaxWindow = 2048;  // samples per side read for one tile, at most

// The tile's pixels, 256 x 256, row-major from the north-west corner.
struct TilePixels {
  int level = 0;                   // the pyramid level read
  std::vector<std::uint8_t> rgba;  // colour: 4 bytes a pixel, alpha 0 outside the data or on nodata
  std::vector<float> height_m;     // heights: metres, NaN outside the data or on nodata
};

enum class TileLayer { color, height };

// nullopt when the tile does not meet the data (its box misses the dataset's lon/lat bounds or
// the window read would be empty). `bounds` is the dataset's lon/lat box (lonlat_bounds). Throws
// voxel::Error on a dataset without crs/geotransform or when GDAL fails.
std::optional<TilePixels> warp_tile(const DatasetEntry& d, const LonLatBox& bounds, TileLayer layer, int z, int x,
                                    int y);

// Mapbox Terrain-RGB: code = round((h + 10000) / 0.1) in [0, 2^24 - 1] as R G B (R most significant),
// alpha 255; NaN -> 0 0 0 0. Decodes as -10000 + (R 65536 + G 256 + B) 0.1 m, within 0.05 m.
std::vector<std::uint8_t> terrain_rgb(const std::vector<float>& height_m);

}  // namespace voxel::server
