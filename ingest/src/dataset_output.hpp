#pragma once
// Cutting one level into tiles for the DatasetWriter, and the GDAL VRTs over level 0
// (level0.vrt: heights with Offset/Scale so GDAL/QGIS read metres; level0_color.vrt: RGB).
#include <string>

#include "grid.hpp"
#include "quantize.hpp"
#include "voxel/ingest/dataset_writer.hpp"

namespace voxel::ingest_detail {

// Writes the tiles of tile row `ty` of `level`; z and rgb hold exactly that row of tiles (the
// level's full width, tile_size rows or fewer at the bottom). Returns the number of tiles written;
// max_error_m is raised to the largest |decoded - true| height error seen.
int write_tile_row(DatasetWriter& writer, int level, int tile_size, int ty, const Raster<float>& z,
                   const RgbRaster& rgb, const Quantizer& q, double& max_error_m);

std::string level0_vrt(const Manifest& m, const Grid& grid, bool color);

// Number of levels so that the last one fits in one tile.
int levels_for(int width, int height, int tile_size);

}  // namespace voxel::ingest_detail
