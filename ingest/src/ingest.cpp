// The ingest pipeline, streamed in strips of one tile row. `ingest()` at the bottom reads as its
// stages, each a named function of ingest_stages.hpp:
//   1. open_dem (dem_reader) decides the grid (kept or warped); plan_color decides the colour base
//   2. materialise_dem copies it once into a work folder inside the dataset's temporary folder,
//      finding the enclosed voids, then fills those that valid data encloses within --fill-distance in a
//      pass over the copy (work_dem, void_components, void_fill); the rest stay nodata (NaN here,
//      code 0 in the tiles)
//   3. fit_wrap: for a periodic map, the wrap corrections from the edge rows (periodic)
//   4. height_range (quantisation needs it before any tile): from the copy, or a pass over the
//      corrected strips for a periodic map
//   5. write_strips: a pass over the strips with halo rows (strip_shading): hillshade, shadows,
//      AO, imagery, colour; level-0 tiles and, through PyramidWriter, every coarser level
//   6. describe (the manifest's keys), then write_vrts_and_commit (DatasetWriter renames into
//      place).
// Memory is bounded by the strip: (tile + 2 * halo) rows x width x ~12 bytes at its peak, halo = 1
// row, or with --shadows the rows the sun line can cross (relief * z / (tan(altitude) * cell)),
// plus its rows (7 bytes a sample; level 0 takes them without a copy), the coarser levels' rows
// waiting (under tile x width samples) and GDAL's block cache (capped at 64 MiB);
// the enclosed voids are found in streaming passes (void_components.hpp). Nothing grows with the
// height.
#include "voxel/ingest/ingest.hpp"

#include <chrono>
#include <filesystem>
#include <future>
#include <optional>

#include "ingest_stages.hpp"
#include "ingest_trace.hpp"

namespace voxel {

using namespace ingest_detail;

nlohmann::json IngestResult::summary() const {
  return {{"dataset", out},
          {"width", width},
          {"height", height},
          {"levels", levels},
          {"tiles", tiles},
          {"scale", scale},
          {"offset", offset},
          {"min_m", min_m},
          {"max_m", max_m},
          {"voids_filled", voids_filled},
          {"nodata_samples", nodata_samples},
          {"max_quantisation_error_m", max_quantisation_error_m},
          {"seconds", seconds},
          {"warnings", warnings}};
}

IngestResult ingest(const IngestOptions& o, const ProgressFn& progress) {
  const auto t0 = std::chrono::steady_clock::now();
  const ProgressFn report = [&](double f, const std::string& stage) {
    if (progress) progress(f, stage);
  };
  validate(o);
  check_target(o);
  prepare_gdal();

  // 1. The grid and the colour plan; the writer opens before the pixel work, so a target that
  // cannot be written fails fast.
  report(0.0, "open");
  std::optional<TraceSpan> phase(std::in_place, "open");
  const DemSource src = open_dem(o);
  check_disk_space(o, src.grid, true);
  Manifest m = grid_manifest(o, src.grid);
  auto writer = open_writer(o, m);
  ColorPlan color = plan_color(o, src.grid);
  if (const std::string n = src.resolution.notice(); !n.empty()) color.warnings.push_back(n);
  // The inputs' sha256 for the manifest (a read of every input file: seconds for a large GeoTIFF)
  // on a thread of its own beside the pixel work, not serially at the end.
  auto sources = std::async(std::launch::async, [&o, plan = color] { return source_list(o, plan); });

  // 2. The work copy of the DEM, the voids that valid data encloses filled.
  const std::string work_dir = writer->temp_dir() + "/.work";
  report(0.05, "read");
  phase.emplace("materialise");
  auto work = materialise_dem(o, src, work_dir);

  // 3.-4. The wrap corrections, then the height range and the codes.
  phase.emplace("range");
  const WrapFix wrap = fit_wrap(o, *work, src.grid, color);
  Elevation e;
  e.range = height_range(*work, wrap, o.tile);
  e.voids_filled = work->filled();
  e.nodata_samples = work->nodata();
  e.voids = work->voids();
  e.enclosed_voids = work->enclosed();
  e.q = Quantizer::from_range(o.bits, e.range.min_m, e.range.max_m, e.nodata_samples > 0);
  if (color.use_ramp) color.ramp = color.ramp.resolved(e.range.min_m, e.range.max_m);
  report(0.2, "range");

  // 5. The strips, into every level's tiles (and the texel store, so that first views decode nothing).
  phase.emplace("strips");
  set_elevation(m, o, e);
  writer->write_texel_store(m);
  PyramidWriter pyramid(*writer, m, e.q, o.lod_height);
  write_strips(o, src.grid, *work, wrap, color, strip_shading(o, src.grid, e.range), e.range, pyramid, report, 0,
               src.grid.height);
  work.reset();
  std::filesystem::remove_all(work_dir);

  // 6. Manifest, VRTs, commit.
  phase.emplace("describe and commit");
  describe(m, o, src, color, e, wrap, pyramid.max_error_level0(), sources.get());
  write_vrts_and_commit(*writer, m, src.grid);
  report(1.0, "done");
  phase.reset();
  write_trace();
  return result_of(o, m, e, color, pyramid.tiles(), pyramid.max_error_level0(), t0);
}

}  // namespace voxel
