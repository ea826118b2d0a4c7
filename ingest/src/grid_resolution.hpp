#pragma once
// The dataset grid's cell size (--resolution dem|imagery|METRES), decided before any pixel is
// read. The base grid is the DEM's own (or its warp to a CRS, unchanged in cell size); a finer grid
// keeps the base's extent and origin and takes the imagery's or the given cell size, so that
// a drape finer than the DEM keeps its sharpness. Heights on a finer grid are resampled with cubic
// (dem_reader.cpp), whose overshoot between DEM samples is the one approximation this adds.
#include <array>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "voxel/ingest/ingest.hpp"

namespace voxel::ingest_detail {

struct GridResolution {
  std::string source = "dem";                 // "dem", "imagery" or "metres": whose cell size the grid takes
  std::array<double, 2> base_cell{1, 1};      // the DEM's cell (x, y), in the grid CRS's unit, > 0
  std::optional<std::array<double, 2>> cell;  // the grid's cell when it differs from base_cell
  std::array<double, 2> imagery_cell{0, 0};   // the finest imagery cell found (0: none asked for)
  bool capped = false;  // the imagery is finer than kMaxRefinement x the DEM: the grid stops there
  // Grid samples per DEM sample along each axis (> 1 finer, < 1 coarser, 1 the DEM's grid).
  std::array<double, 2> refinement() const;
  bool finer() const { return cell && ((*cell)[0] < base_cell[0] || (*cell)[1] < base_cell[1]); }
  nlohmann::json to_json() const;  // the manifest's "grid" key
  std::string notice() const;      // the stderr notice when capped, else empty
};

// Whether the colour comes from the imagery: --color imagery, or auto with imagery given. The
// colour plan (ingest.cpp) and the grid's cell both follow it.
inline bool drapes_imagery(const IngestOptions& o) {
  return o.color == ColorMode::imagery || (o.color == ColorMode::automatic && !o.imagery.empty());
}

// The finest cell (x, y) of the imagery files in `target_wkt` (their own geotransform when their
// CRS is the target's, else GDAL's suggested warp output). Files GDAL cannot place are skipped
// (the imagery warp reports them, naming the file).
std::array<double, 2> finest_imagery_cell(const std::vector<std::string>& paths, const std::string& target_wkt);

// The decision for options `o` on a DEM grid of cell `base_cell` in CRS `target_wkt` (empty for a
// local grid: no imagery can be draped there).
GridResolution choose_resolution(const IngestOptions& o, const std::array<double, 2>& base_cell,
                                 const std::string& target_wkt);

// Grid samples of a --fill-distance counted in DEM samples: the same ground distance on any grid
// (rounded up, at least 1 when fill_distance > 0; 0 stays 0).
int fill_distance_on_grid(int fill_distance, const GridResolution& r);

}  // namespace voxel::ingest_detail
