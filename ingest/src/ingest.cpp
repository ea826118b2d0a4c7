// The ingest pipeline: read (and warp) the DEM, fill voids, shade, colour, quantise, cut the
// pyramid into tiles through the renderer's DatasetWriter (temp folder renamed into place).
#include "voxel/ingest.hpp"

#include <chrono>
#include <cmath>
#include <filesystem>
#include <memory>
#include <unistd.h>

#include "colorize.hpp"
#include "dataset_output.hpp"
#include "dem_reader.hpp"
#include "hillshade.hpp"
#include "imagery.hpp"
#include "periodic.hpp"
#include "pyramid.hpp"
#include "quantize.hpp"
#include "sha256.hpp"
#include "void_fill.hpp"
#include "voxel/dataset.hpp"
#include "voxel/error.hpp"

namespace voxel {

using namespace ingest_detail;

namespace {

const char* algorithm_name(HillshadeAlgorithm a) {
  switch (a) {
    case HillshadeAlgorithm::horn: return "horn";
    case HillshadeAlgorithm::zevenbergen_thorne: return "zevenbergen-thorne";
    case HillshadeAlgorithm::multidirectional: return "multidirectional";
  }
  return "?";
}

void validate(const IngestOptions& o) {
  if (o.dem.empty()) throw Error("DEM", "no DEM file given");
  if (o.out.empty()) throw Error("--out", "no output folder given");
  if (o.bits != 8 && o.bits != 16) throw Error("--bits", std::to_string(o.bits) + " is not 8 or 16");
  if (o.tile < 16 || o.tile > 4096) throw Error("--tile", std::to_string(o.tile) + " is outside [16, 4096]");
  if (!std::isfinite(o.azimuth)) throw Error("--azimuth", "must be a finite number of degrees");
  if (!(o.altitude > 0 && o.altitude <= 90))
    throw Error("--altitude", std::to_string(o.altitude) + " is outside (0, 90] degrees");
  if (!(o.z_factor > 0 && std::isfinite(o.z_factor))) throw Error("--z-factor", std::to_string(o.z_factor) + " must be > 0");
  if (!(o.exaggeration > 0 && std::isfinite(o.exaggeration)))
    throw Error("--exaggeration", std::to_string(o.exaggeration) + " must be > 0");
  if (o.resolution && !(*o.resolution > 0 && std::isfinite(*o.resolution)))
    throw Error("--resolution", std::to_string(*o.resolution) + " must be > 0 metres");
  if (o.cell_size && !(*o.cell_size > 0 && std::isfinite(*o.cell_size)))
    throw Error("--cell-size", std::to_string(*o.cell_size) + " must be > 0 metres");
  if (o.color == ColorMode::imagery && o.imagery.empty()) throw Error("--color", "imagery needs at least one --imagery file");
}

// Fails early (before any pixel work) on an existing target without --force or an unwritable parent.
void check_target(const IngestOptions& o) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path target = fs::absolute(fs::path(o.out), ec);
  if (fs::exists(target, ec) && !o.force)
    throw Error(o.out, "already exists; pass --force to replace it");
  const fs::path parent = target.parent_path();
  // Like DatasetWriter, create missing parents (`--out out/datasets/x` on a fresh checkout).
  fs::create_directories(parent, ec);
  if (!fs::is_directory(parent))
    throw Error(o.out, "parent folder " + parent.string() + " cannot be created" + (ec ? " (" + ec.message() + ")" : ""));
  // A real probe rather than access(2): root passes access() on folders it still cannot write.
  const fs::path probe = parent / (".voxel-ingest-probe-" + std::to_string(::getpid()));
  if (!fs::create_directory(probe, ec) || ec)
    throw Error(o.out, "parent folder " + parent.string() + " is not writable (" + ec.message() + ")");
  fs::remove(probe, ec);
}

// The renderer's writer, with its errors re-said about --out.
std::unique_ptr<DatasetWriter> open_writer(const IngestOptions& o, const Manifest& m) {
  try {
    return std::make_unique<DatasetWriter>(o.out, m, o.force);
  } catch (const Error& e) {
    throw Error(o.out, std::string("cannot be written: ") + e.what());
  }
}

}  // namespace

nlohmann::json IngestResult::summary() const {
  return {{"dataset", out},       {"width", width},   {"height", height},     {"levels", levels},
          {"tiles", tiles},       {"scale", scale},   {"offset", offset},     {"min_m", min_m},
          {"max_m", max_m},       {"voids_filled", voids_filled},
          {"max_quantisation_error_m", max_quantisation_error_m}, {"seconds", seconds}};
}

IngestResult ingest(const IngestOptions& o, const ProgressFn& progress) {
  const auto t0 = std::chrono::steady_clock::now();
  auto report = [&](double f, const char* stage) {
    if (progress) progress(f, stage);
  };
  validate(o);
  check_target(o);

  report(0.0, "read");
  Dem dem = read_dem(o);
  const Grid& grid = dem.grid;
  Manifest m;
  m.width = grid.width;
  m.height = grid.height;
  m.tile_size = o.tile;
  m.levels = levels_for(grid.width, grid.height, o.tile);
  m.bits = o.bits;
  m.cell_size_m = grid.cell_m;
  m.periodic = o.periodic;
  auto writer = open_writer(o, m);  // before the pixel work: a target that cannot be written fails fast
  const std::int64_t voids = fill_voids(dem.z);
  report(0.15, "fill");

  const bool periodic = o.periodic;
  if (periodic) make_periodic(dem.z, periodic_band(grid.width, grid.height));

  double min_m = dem.z.v[0], max_m = dem.z.v[0];
  for (float v : dem.z.v) {
    min_m = std::min(min_m, double(v));
    max_m = std::max(max_m, double(v));
  }
  const Quantizer q = Quantizer::from_range(o.bits, min_m, max_m);

  ShadeParams sp;
  sp.algorithm = o.hillshade;
  sp.azimuth = o.azimuth;
  sp.altitude = o.altitude;
  sp.z = o.z_factor * o.exaggeration;
  sp.periodic = periodic;
  Raster<float> shade = hillshade(dem.z, grid.cell_m[0], grid.cell_m[1], sp);
  report(0.3, "hillshade");
  Raster<std::uint8_t> shadow;
  if (o.shadows) shadow = cast_shadows(dem.z, grid.cell_m[0], grid.cell_m[1], sp);
  report(0.4, "shadows");

  Base base = Base::tint;
  if (o.color == ColorMode::shade) base = Base::shade;
  else if (o.color == ColorMode::imagery || (o.color == ColorMode::automatic && !o.imagery.empty())) base = Base::imagery;
  Imagery imagery;
  if (base == Base::imagery) {
    imagery = warp_imagery(o.imagery, grid);
    if (periodic) make_periodic(imagery.rgb, periodic_band(grid.width, grid.height));
  }
  report(0.5, "imagery");
  RgbRaster color = colorize(dem.z, shade, o.shadows ? &shadow : nullptr, base == Base::imagery ? &imagery : nullptr,
                             base, min_m, max_m);
  shade = {};
  shadow = {};
  imagery = {};

  // Manifest (DESIGN.md keys; the rest in extra).
  m.scale = q.scale;
  m.offset = q.offset;
  m.min_m = min_m;
  m.max_m = max_m;
  m.voids_filled = voids;
  auto& x = m.extra;
  if (!grid.wkt.empty()) x["crs"] = {{"wkt", grid.wkt}, {"epsg", grid.epsg}};
  x["geotransform"] = grid.gt;
  x["hillshade"] = {{"algorithm", algorithm_name(o.hillshade)}, {"azimuth", o.azimuth}, {"altitude", o.altitude},
                    {"z_factor", o.z_factor}, {"exaggeration", o.exaggeration}, {"shadows", o.shadows},
                    {"shadow_factor", 0.5}, {"scale", "gdaldem: 1 + 254 * cos(incidence)"}};
  x["color"] = base == Base::shade ? "shade" : base == Base::imagery ? "imagery x shade / 255" : "hypsometric tint x shade / 255";
  x["vertical_exaggeration"] = o.exaggeration;
  x["georeferencing"] = dem.georef;
  x["pyramid"] = {{"color", "area mean"}, {"height", o.lod_height == LodHeight::max ? "max" : "mean"}};
  if (periodic) x["periodic_band"] = periodic_band(grid.width, grid.height);
  nlohmann::json sources = nlohmann::json::array();
  auto add_source = [&](const std::string& path, const char* role) {
    sources.push_back({{"file", std::filesystem::path(path).filename().string()}, {"path", path}, {"role", role},
                       {"sha256", sha256_file(path)}});
  };
  add_source(o.dem, "dem");
  if (base == Base::imagery)
    for (const auto& im : o.imagery) add_source(im, "imagery");
  x["sources"] = sources;
  x["generator"] = std::string("voxel ") + VOXEL_VERSION;
  x["files"] = {{"level0_vrt", "level0.vrt"}, {"level0_color_vrt", "level0_color.vrt"}};

  IngestResult result;
  double max_err = 0, level0_err = 0;
  int tiles = 0;
  Raster<float> z = std::move(dem.z);
  for (int k = 0; k < m.levels; ++k) {
    report(0.55 + 0.4 * k / m.levels, ("tiles L" + std::to_string(k)).c_str());
    tiles += write_level(*writer, k, o.tile, z, color, q, k == 0 ? level0_err : max_err);
    if (k + 1 < m.levels) {
      z = downsample(z, o.lod_height);
      color = downsample(color);
    }
  }
  writer->write_file("level0.vrt", level0_vrt(m, grid, false));
  writer->write_file("level0_color.vrt", level0_vrt(m, grid, true));
  x["quantisation"] = {{"max_error_m", level0_err}, {"bound_m", q.scale / 2}};
  writer->commit(m);
  report(1.0, "done");

  result.out = o.out;
  result.width = m.width;
  result.height = m.height;
  result.levels = m.levels;
  result.tiles = tiles;
  result.scale = q.scale;
  result.offset = q.offset;
  result.min_m = min_m;
  result.max_m = max_m;
  result.voids_filled = voids;
  result.max_quantisation_error_m = level0_err;
  result.manifest = m.to_json();
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return result;
}

}  // namespace voxel
