#pragma once
// A terrain: a pyramid of levels, each a grid of tiles holding height codes and colours.
// Both in-memory map pairs and on-disk datasets are terrains; the renderer sees only this.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "voxel/core/image.hpp"

namespace voxel {

struct TerrainInfo {
  std::string name;
  int width = 0, height = 0;  // level-0 samples
  int tile_size = 256;        // samples per tile side (every level)
  int levels = 1;             // level k has ceil(width / 2^k) x ceil(height / 2^k) samples
  bool periodic = false;
  int bits = 16;                 // height code bits as stored (8 or 16)
  double scale = 1, offset = 0;  // metres = offset + scale * code
  double cell_size_m = 1;        // horizontal size of a level-0 cell in metres (x spacing)
  double min_m = 0, max_m = 0;   // height range in metres
  std::string version;           // changes whenever the content changes (used in ETags)
  // Nodata (issue 10): the code that means "no terrain" (-1: none) and whether it is sea (water at
  // the scene's sea level, or at min_m without one) rather than void (neither drawn nor occluding).
  int nodata_code = -1;
  bool nodata_is_sea = false;
  // Whether the dataset has a CRS (manifest crs.wkt and geotransform): Earth curvature defaults on.
  bool georeferenced = false;

  int level_width(int k) const { return int((std::int64_t(width) + (std::int64_t(1) << k) - 1) >> k); }
  int level_height(int k) const { return int((std::int64_t(height) + (std::int64_t(1) << k) - 1) >> k); }
  int tiles_x(int k) const { return (level_width(k) + tile_size - 1) / tile_size; }
  int tiles_y(int k) const { return (level_height(k) + tile_size - 1) / tile_size; }
};

// One tile: w x h samples (edge tiles may be smaller than tile_size).
struct Tile {
  int w = 0, h = 0;
  std::vector<std::uint16_t> code;  // height codes, row-major
  std::vector<Rgb> color;           // colours with shading baked in, row-major
  std::size_t bytes() const { return code.size() * sizeof(std::uint16_t) + color.size() * sizeof(Rgb); }
};

struct PackedTile;
struct TexelMap;

class Terrain {
 public:
  virtual ~Terrain() = default;
  virtual const TerrainInfo& info() const = 0;
  // Tile (tx, ty) of level k; throws voxel::Error naming the file when it cannot be read or is not
  // what the manifest says. Thread-safe.
  virtual std::shared_ptr<const Tile> tile(int level, int tx, int ty) const = 0;
  // The sweep's packed form of that tile under `map` (voxel/render/texel.hpp); by default packed
  // from tile() and kept while the tile lives. Datasets map it from their texel store. Thread-safe.
  virtual std::shared_ptr<const PackedTile> texels(int level, int tx, int ty, const TexelMap& map) const;
  // How many tile reads (from disk or generation) this terrain has done; for tests and metrics.
  virtual std::uint64_t tiles_loaded() const { return 0; }
};

}  // namespace voxel
