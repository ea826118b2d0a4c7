#pragma once
// The on-disk dataset of docs/design.md (contract):
//   <name>/manifest.json
//   <name>/L<k>/height/<tx>_<ty>.png   8- or 16-bit grey, tile_size x tile_size (edge tiles smaller)
//   <name>/L<k>/color/<tx>_<ty>.png    8-bit RGB, shading baked in
// Reading is lazy: tiles are decoded on first use through a TileCache. Datasets are written by
// ingest's DatasetWriter (voxel/ingest/dataset_writer.hpp).
#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "voxel/core/image.hpp"
#include "voxel/render/png.hpp"
#include "voxel/render/terrain.hpp"
#include "voxel/render/tile_cache.hpp"
#include "voxel/render/tile_store.hpp"

namespace voxel {

struct Manifest {
  int width = 0, height = 0, tile_size = 256, levels = 1;
  int bits = 16;
  double scale = 1, offset = 0, min_m = 0, max_m = 0;
  std::int64_t voids_filled = 0;
  // Nodata (issue 10): the height code that means "no terrain" (elevation.nodata_code, absent
  // when the dataset has none), how many level-0 samples carry it, and what they are
  // (elevation.nodata_as: "void" = nothing there, "sea" = water at the sea level).
  std::optional<int> nodata_code;
  std::int64_t nodata_samples = 0;
  std::string nodata_as = "void";
  std::array<double, 2> cell_size_m{1, 1};
  bool periodic = false;
  nlohmann::json extra = nlohmann::json::object();  // every other key (crs, geotransform, ...), kept

  nlohmann::json to_json() const;
  // Throws Error naming `source` (the manifest path) and the key that is missing or wrong.
  static Manifest from_json(const nlohmann::json& j, const std::string& source);
  TerrainInfo info(const std::string& name) const;
};

Manifest read_manifest(const std::string& dataset_dir);
std::string tile_path(const std::string& dataset_dir, int level, int tx, int ty, bool color);

// Opens a dataset folder; tiles load lazily through `cache` (shared by every dataset of a process).
std::shared_ptr<Terrain> open_dataset(const std::string& dataset_dir, std::shared_ptr<TileCache> cache);

// The fast tile store beneath a dataset (voxel/render/tile_store.hpp): its counters for an opened
// dataset terrain (zeros for any other terrain), and filling it for every tile of every level
// (what a server does in the background at start, so that a later cold process reads every view
// from the store; both files, tiles and texels). Returns the tile store's counters after the fill.
TileStoreStats tile_store_stats(const Terrain& terrain);
// The same for its texel store (the sweep's packed tiles, beside the tile store).
TileStoreStats texel_store_stats(const Terrain& terrain);
TileStoreStats fill_tile_store(const std::string& dataset_dir, int threads = 0);

// Where this process's dataset tiles came from, over every dataset it opened (a server's /metrics):
// tiles decoded from their PNGs, read from the decoded-tile store, read from the texel store.
struct TileSourceCounts {
  std::uint64_t png_decodes = 0, tile_store_reads = 0, texel_store_reads = 0;
};
TileSourceCounts tile_source_counts();

}  // namespace voxel
