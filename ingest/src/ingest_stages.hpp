#pragma once
// The stages of the ingest pipeline, in the order ingest() (ingest.cpp) runs them; the partitioned
// ingest (partition.hpp) runs the same stages split over a plan, parts and a finish, so both write
// the same bytes.
#include <array>
#include <chrono>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "ambient_occlusion.hpp"
#include "colorize.hpp"
#include "dem_reader.hpp"
#include "hillshade.hpp"
#include "imagery.hpp"
#include "periodic.hpp"
#include "pyramid_writer.hpp"
#include "quantize.hpp"
#include "relief_colors.hpp"
#include "voxel/ingest/dataset_writer.hpp"
#include "voxel/ingest/ingest.hpp"
#include "work_dem.hpp"

namespace voxel::ingest_detail {

// What the colour options decide before any pixel is read.
struct ColorPlan {
  Base base = Base::tint;
  ReliefRamp ramp;         // unresolved until the height range is known (resolve_ramp)
  bool use_ramp = false;   // the ramp colours (relief) or fills imagery gaps
  ImageryOptions imagery;  // with every file's bands and stretch planned
  std::vector<std::string> warnings;
};

// The periodic wrap corrections of heights and imagery, fitted once from the edge rows; both
// fixes do nothing for a non-periodic map. Rows are fixed one by one, columns from the fixed
// edge rows.
struct WrapFix {
  bool periodic = false;
  int width = 0, height = 0, band = 0;
  ColumnFix heights;
  std::array<ColumnFix, 3> image;  // per colour channel

  // r holds rows [first_row, first_row + r.height), which may reach outside the map (halo rows).
  void fix_rows(Raster<float>& r, int first_row) const {
    if (!periodic) return;
    for (int j = 0; j < r.height; ++j) {
      fix_line(&r.at(0, j), width, 1, band);
      heights.apply(&r.at(0, j), ((first_row + j) % height + height) % height);
    }
  }
  // im holds rows [first_row, first_row + rows) inside the map.
  void fix_image(Imagery& im, int first_row) const {
    if (!periodic) return;
    Raster<float> plane(width, im.rgb.height);
    for (int ch = 0; ch < 3; ++ch) {
      for (std::size_t k = 0; k < plane.v.size(); ++k) plane.v[k] = im.rgb.rgb[3 * k + ch];
      for (int j = 0; j < plane.height; ++j) {
        fix_line(&plane.at(0, j), width, 1, band);
        image[ch].apply(&plane.at(0, j), first_row + j);
      }
      for (std::size_t k = 0; k < plane.v.size(); ++k)
        im.rgb.rgb[3 * k + ch] = std::uint8_t(std::clamp(std::lround(plane.v[k]), 0L, 255L));
    }
  }
};

struct HeightRange {
  double min_m = 0, max_m = 0;
};

// How each strip is shaded, and the rows it needs beyond its own.
struct StripShading {
  ShadeParams shade;
  AoParams ao;
  int halo = 1;
};

// What the pixel work found (the heights' codes and voids).
struct Elevation {
  Quantizer q;
  HeightRange range;
  std::int64_t voids_filled = 0, nodata_samples = 0;
  std::int64_t voids = 0, enclosed_voids = 0;  // before filling; of which valid data encloses
};

const char* algorithm_name(HillshadeAlgorithm a);
// Throws Error naming the option outside its domain.
void validate(const IngestOptions& o);
// Fails early (before any pixel work) on an existing target without --force or an unwritable parent.
void check_target(const IngestOptions& o);
// Refuses, before any pixel is read, a dataset the disk under `out` cannot hold: the expected
// size (tiles, plus the 4-byte work raster when `work_raster`) against the free space.
void check_disk_space(const IngestOptions& o, const Grid& grid, bool work_raster);
// GDAL once per process, its block cache capped (the strips bound the rest of the memory).
void prepare_gdal();
// The manifest's grid keys; the rest (describe) once the pixels are known.
Manifest grid_manifest(const IngestOptions& o, const Grid& grid);
// The dataset writer, with its errors re-said about --out.
std::unique_ptr<DatasetWriter> open_writer(const IngestOptions& o, const Manifest& m);
// Reads the ramp and, with plan_files, plans the imagery's bands and stretch and checks its overlap
// (so a bad file fails before pixel work). Without plan_files, color.imagery.plans must be set.
ColorPlan plan_color(const IngestOptions& o, const Grid& grid, bool plan_files = true);
// The work raster lives inside the temporary dataset folder, so every exit path removes it.
std::unique_ptr<WorkDem> materialise_dem(const IngestOptions& o, const DemSource& src, const std::string& work_dir);
// True when most of the level-0 samples stay nodata.
bool mostly_nodata(std::int64_t nodata_samples, const Grid& grid);
WrapFix fit_wrap(const IngestOptions& o, const WorkDem& work, const Grid& grid, const ColorPlan& color);
// Known from the copy, unless the periodic corrections change it.
HeightRange height_range(const WorkDem& work, const WrapFix& wrap, int strip_rows);
StripShading strip_shading(const IngestOptions& o, const Grid& grid, HeightRange range);
// The strips of level-0 rows [y_begin, y_end) (multiples of the tile, or the height), each read
// from `work` with its halo rows, shaded and coloured, into the pyramid.
void write_strips(const IngestOptions& o, const Grid& grid, const WorkDem& work, const WrapFix& wrap,
                  const ColorPlan& color, const StripShading& shading, HeightRange range, PyramidWriter& pyramid,
                  const ProgressFn& report, int y_begin, int y_end);
// The manifest's height codes (docs/design.md), known before any tile is written.
void set_elevation(Manifest& m, const IngestOptions& o, const Elevation& e);
// The manifest's sources[]: each input with its role and sha256 (a read of every local input file),
// or its GDAL path for a remote one.
nlohmann::json source_list(const IngestOptions& o, const ColorPlan& color);
// The manifest's keys beyond the grid: docs/design.md's (the height codes by set_elevation), the
// rest in extra. sources: source_list(o, color) when already computed, else null.
void describe(Manifest& m, const IngestOptions& o, const DemSource& src, const ColorPlan& color, const Elevation& e,
              const WrapFix& wrap, double max_error_m, nlohmann::json sources = nullptr);
void write_vrts_and_commit(DatasetWriter& writer, const Manifest& m, const Grid& grid);
IngestResult result_of(const IngestOptions& o, const Manifest& m, const Elevation& e, const ColorPlan& color, int tiles,
                       double max_error_level0, std::chrono::steady_clock::time_point t0);

}  // namespace voxel::ingest_detail
