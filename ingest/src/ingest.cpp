// The ingest pipeline, streamed in strips of one tile row:
//   1. open the DEM and decide its grid (kept or warped; dem_reader)
//   2. materialise it once in a work folder inside the dataset's temporary folder, counting the
//      voids and filling those within --fill-distance in the same pass (work_dem, void_fill); the
//      rest stay nodata (NaN here, code 0 in the tiles)
//   3. periodic: fit the wrap corrections from the edge rows (periodic)
//   4. the height range (quantisation needs it before any tile): from the copy, or a pass over
//      the corrected strips for a periodic map
//   5. a pass over the strips with halo rows: hillshade, shadows, AO, imagery, colour; level-0 tiles
//      and, through PyramidWriter, every coarser level
//   6. level0.vrt, manifest, commit (the renderer's DatasetWriter renames into place).
// Memory is bounded by the strip: (tile + 2 * halo) rows x width x ~20 bytes, halo = 1 row, or
// with --shadows the rows the sun line can cross (relief * z / (tan(altitude) * cell)), plus the
// pyramid buffers (~2 tile rows x width x 7 bytes) and GDAL's block cache (capped at 64 MiB).
#include "voxel/ingest/ingest.hpp"

#include <unistd.h>
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <memory>
#include <numbers>

#include "ambient_occlusion.hpp"
#include "colorize.hpp"
#include "dataset_output.hpp"
#include "dem_reader.hpp"
#include "gdal_util.hpp"
#include "hillshade.hpp"
#include "imagery.hpp"
#include "periodic.hpp"
#include "pyramid_writer.hpp"
#include "quantize.hpp"
#include "relief_colors.hpp"
#include "sha256.hpp"
#include "voxel/core/error.hpp"
#include "voxel/render/dataset.hpp"
#include "work_dem.hpp"

namespace voxel {

using namespace ingest_detail;

namespace {

const char* algorithm_name(HillshadeAlgorithm a) {
  switch (a) {
    case HillshadeAlgorithm::horn:
      return "horn";
    case HillshadeAlgorithm::zevenbergen_thorne:
      return "zevenbergen-thorne";
    case HillshadeAlgorithm::multidirectional:
      return "multidirectional";
    case HillshadeAlgorithm::none:
      return "none";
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
  if (!(o.z_factor > 0 && std::isfinite(o.z_factor)))
    throw Error("--z-factor", std::to_string(o.z_factor) + " must be > 0");
  if (!(o.exaggeration > 0 && std::isfinite(o.exaggeration)))
    throw Error("--exaggeration", std::to_string(o.exaggeration) + " must be > 0");
  if (o.resolution && !(*o.resolution > 0 && std::isfinite(*o.resolution)))
    throw Error("--resolution", std::to_string(*o.resolution) + " must be > 0 metres");
  if (o.cell_size && !(*o.cell_size > 0 && std::isfinite(*o.cell_size)))
    throw Error("--cell-size", std::to_string(*o.cell_size) + " must be > 0 metres");
  if (o.fill_distance < 0)
    throw Error("--fill-distance", std::to_string(o.fill_distance) + " must be >= 0 samples (0 fills nothing)");
  if (o.ao && (o.ao_directions < 4 || o.ao_directions > 360))
    throw Error("--ao-directions", std::to_string(o.ao_directions) + " is outside [4, 360]");
  if (o.ao && (o.ao_radius < 1 || o.ao_radius > 1024))
    throw Error("--ao-radius", std::to_string(o.ao_radius) + " is outside [1, 1024] samples");
  if (!o.bands.empty()) {
    if (o.bands.size() != 3)
      throw Error("--bands", "give three bands R,G,B (e.g. 3,2,1), not " + std::to_string(o.bands.size()));
    for (int b : o.bands)
      if (b < 1) throw Error("--bands", std::to_string(b) + " is not a band number (1-based)");
  }
  if (o.color == ColorMode::relief && o.relief_colors.empty())
    throw Error("--color", "relief needs --relief-colors FILE or a named ramp (hypsometric, grey, bathymetric)");
  if (o.color == ColorMode::imagery && o.imagery.empty())
    throw Error("--color", "imagery needs at least one --imagery file");
}

// Fails early (before any pixel work) on an existing target without --force or an unwritable parent.
void check_target(const IngestOptions& o) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path target = fs::absolute(fs::path(o.out), ec);
  if (fs::exists(target, ec) && !o.force) throw Error(o.out, "already exists; pass --force to replace it");
  const fs::path parent = target.parent_path();
  // Like DatasetWriter, create missing parents (`--out out/datasets/x` on a fresh checkout).
  fs::create_directories(parent, ec);
  if (!fs::is_directory(parent))
    throw Error(o.out,
                "parent folder " + parent.string() + " cannot be created" + (ec ? " (" + ec.message() + ")" : ""));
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
          {"seconds", seconds}};
}

IngestResult ingest(const IngestOptions& o, const ProgressFn& progress) {
  const auto t0 = std::chrono::steady_clock::now();
  auto report = [&](double f, const std::string& stage) {
    if (progress) progress(f, stage);
  };
  validate(o);
  check_target(o);
  ensure_gdal();
  if (GDALGetCacheMax64() > (std::int64_t(64) << 20)) GDALSetCacheMax64(std::int64_t(64) << 20);

  report(0.0, "open");
  const DemSource src = open_dem(o);
  const Grid& grid = src.grid;
  const int W = grid.width, H = grid.height, ts = o.tile;
  const bool periodic = o.periodic;
  Manifest m;
  m.width = W;
  m.height = H;
  m.tile_size = ts;
  m.levels = levels_for(W, H, ts);
  m.bits = o.bits;
  m.cell_size_m = grid.cell_m;
  m.periodic = periodic;
  auto writer = open_writer(o, m);  // before the pixel work: a target that cannot be written fails fast

  Base base = Base::tint;
  ReliefRamp ramp;
  if (!o.relief_colors.empty()) ramp = read_relief_ramp(o.relief_colors);  // before pixel work: a bad file fails fast
  if (o.color == ColorMode::shade)
    base = Base::shade;
  else if (o.color == ColorMode::relief ||
           (o.color == ColorMode::automatic && o.imagery.empty() && !o.relief_colors.empty()))
    base = Base::relief;
  else if (o.color == ColorMode::imagery || (o.color == ColorMode::automatic && !o.imagery.empty()))
    base = Base::imagery;
  ImageryOptions imagery_options;
  imagery_options.bands = o.bands;
  imagery_options.resampling = resampling_name(o.resampling);
  if (base == Base::imagery) check_imagery_overlap(o.imagery, grid, imagery_options);

  // 2. The work raster lives inside the temporary dataset folder, so every exit path removes it.
  const std::string work_dir = writer->temp_dir() + "/.work";
  std::filesystem::create_directories(work_dir);
  report(0.05, "read");
  auto work = std::make_unique<WorkDem>(src, work_dir, o.dem, ts, o.fill_distance);
  const std::int64_t voids = work->filled(), nodata = work->nodata();
  // Mostly-nodata tiles are long runs of code 0 that zlib packs well unfiltered, and libpng's
  // adaptive filter choice was a fifth of the CPU time on the 93 % nodata benchmark DEM
  // (docs/ingest.md): skip it when most samples are nodata (tiles +7 % there; +33 % on dense DEMs,
  // which keep the adaptive filters).
  if (2 * nodata > std::int64_t(W) * H) writer->set_png_options({1, true});
  if (periodic && nodata > 0)
    throw Error("--periodic", std::to_string(nodata) + " samples of " + o.dem + " stay nodata with --fill-distance " +
                                  std::to_string(o.fill_distance) +
                                  "; a periodic map needs none (raise --fill-distance)");

  // 3. Periodic corrections: rows are fixed one by one, columns from the fixed edge rows.
  const int band = periodic_band(W, H);
  ColumnFix column_fix;
  auto fix_rows = [&](Raster<float>& r, int first_row) {
    if (!periodic) return;
    for (int j = 0; j < r.height; ++j) {
      fix_line(&r.at(0, j), W, 1, band);
      column_fix.apply(&r.at(0, j), ((first_row + j) % H + H) % H);
    }
  };
  if (periodic) {
    Raster<float> top = work->rows(0, 2, false), bottom = work->rows(H - 2, H, false);
    for (int j = 0; j < 2; ++j) {
      fix_line(&top.at(0, j), W, 1, band);
      fix_line(&bottom.at(0, j), W, 1, band);
    }
    column_fix =
        ColumnFix::from_edge_rows(&top.at(0, 0), &top.at(0, 1), &bottom.at(0, 0), &bottom.at(0, 1), W, H, band);
  }

  // 4. Height range: known from the copy, unless the periodic corrections change it.
  double min_m = work->min_m(), max_m = work->max_m();
  if (periodic) {
    min_m = 1e300;
    max_m = -1e300;
    for (int y0 = 0; y0 < H; y0 += ts) {
      Raster<float> r = work->rows(y0, std::min(H, y0 + ts), false);
      fix_rows(r, y0);
      for (float v : r.v) {
        min_m = std::min(min_m, double(v));
        max_m = std::max(max_m, double(v));
      }
    }
  }
  const Quantizer q = Quantizer::from_range(o.bits, min_m, max_m, nodata > 0);
  // Percentages of the ramp are of the valid range; imagery with gaps also falls back to the ramp.
  const bool use_ramp = !o.relief_colors.empty() && (base == Base::relief || base == Base::imagery);
  if (use_ramp) ramp = ramp.resolved(min_m, max_m);
  report(0.2, "range");

  ShadeParams sp;
  sp.algorithm = o.hillshade;
  sp.azimuth = o.azimuth;
  sp.altitude = o.altitude;
  sp.z = o.z_factor * o.exaggeration;
  sp.periodic_x = periodic;
  // Rows a strip needs beyond its own: 1 for the 3 x 3 kernel; with shadows, as far as the sun
  // line can travel before it clears the highest sample.
  int halo = 1;
  if (o.shadows) {
    const double az = o.azimuth * std::numbers::pi / 180;
    const double step_m = std::hypot(std::sin(az) * grid.cell_m[0], std::cos(az) * grid.cell_m[1]);
    const double steps = (max_m - min_m) * sp.z / (std::tan(o.altitude * std::numbers::pi / 180) * step_m);
    halo = 2 + int(std::min(double(H), std::ceil(steps * std::abs(std::cos(az)))));
  }
  AoParams ao;
  ao.directions = o.ao_directions;
  ao.radius = o.ao_radius;
  ao.z = sp.z;
  ao.periodic_x = periodic;
  if (o.ao) halo = std::max(halo, o.ao_radius);

  // Periodic imagery: the same wrap corrections per colour channel.
  std::array<ColumnFix, 3> image_fix;
  auto fix_image = [&](Imagery& im, int first_row) {
    if (!periodic) return;
    Raster<float> plane(W, im.rgb.height);
    for (int ch = 0; ch < 3; ++ch) {
      for (std::size_t k = 0; k < plane.v.size(); ++k) plane.v[k] = im.rgb.rgb[3 * k + ch];
      for (int j = 0; j < plane.height; ++j) {
        fix_line(&plane.at(0, j), W, 1, band);
        image_fix[ch].apply(&plane.at(0, j), first_row + j);
      }
      for (std::size_t k = 0; k < plane.v.size(); ++k)
        im.rgb.rgb[3 * k + ch] = std::uint8_t(std::clamp(std::lround(plane.v[k]), 0L, 255L));
    }
  };
  if (periodic && base == Base::imagery) {
    Imagery top = warp_imagery(o.imagery, grid, 0, 2, imagery_options),
            bottom = warp_imagery(o.imagery, grid, H - 2, H, imagery_options);
    for (int ch = 0; ch < 3; ++ch) {
      Raster<float> t(W, 2), b(W, 2);
      for (std::size_t k = 0; k < t.v.size(); ++k) {
        t.v[k] = top.rgb.rgb[3 * k + ch];
        b.v[k] = bottom.rgb.rgb[3 * k + ch];
      }
      for (int j = 0; j < 2; ++j) {
        fix_line(&t.at(0, j), W, 1, band);
        fix_line(&b.at(0, j), W, 1, band);
      }
      image_fix[ch] = ColumnFix::from_edge_rows(&t.at(0, 0), &t.at(0, 1), &b.at(0, 0), &b.at(0, 1), W, H, band);
    }
  }

  // 5. Strips.
  PyramidWriter pyramid(*writer, m, q, o.lod_height);
  for (int y0 = 0; y0 < H; y0 += ts) {
    const int y1 = std::min(H, y0 + ts);
    const int ya = periodic ? y0 - halo : std::max(0, y0 - halo);
    const int yb = periodic ? y1 + halo : std::min(H, y1 + halo);
    Raster<float> win = work->rows(ya, yb, periodic);
    fix_rows(win, ya);
    Raster<float> shade = hillshade(win, grid.cell_m[0], grid.cell_m[1], sp);
    Raster<std::uint8_t> shadow;
    if (o.shadows) shadow = cast_shadows(win, grid.cell_m[0], grid.cell_m[1], sp);
    // The strip's own rows.
    const int off = y0 - ya, n = y1 - y0;
    auto inner = [&](auto& r) {
      std::decay_t<decltype(r)> out(r.width, n);
      std::copy_n(r.v.begin() + std::ptrdiff_t(std::size_t(off) * r.width), out.v.size(), out.v.begin());
      return out;
    };
    Raster<float> z = inner(win), s = inner(shade);
    Raster<std::uint8_t> sh;
    if (o.shadows) sh = inner(shadow);
    Imagery imagery;
    if (base == Base::imagery) {
      imagery = warp_imagery(o.imagery, grid, y0, y1, imagery_options);
      fix_image(imagery, y0);
    }
    Raster<float> svf;
    if (o.ao) svf = sky_view(win, off, off + n, grid.cell_m[0], grid.cell_m[1], ao);
    RgbRaster color = colorize(z, s, o.shadows ? &sh : nullptr, base == Base::imagery ? &imagery : nullptr, base, min_m,
                               max_m, use_ramp ? &ramp : nullptr, o.ao ? &svf : nullptr);
    pyramid.push_level0(std::move(z), std::move(color));
    report(0.2 + 0.75 * y1 / H, "tiles");
  }
  work.reset();
  std::filesystem::remove_all(work_dir);

  // 6. Manifest (docs/design.md keys; the rest in extra), VRTs, commit.
  m.scale = q.scale;
  m.offset = q.offset;
  m.min_m = min_m;
  m.max_m = max_m;
  m.voids_filled = voids;
  m.nodata_samples = nodata;
  if (nodata > 0) m.nodata_code = 0;
  m.nodata_as = o.nodata_as == NodataAs::sea ? "sea" : "void";
  auto& x = m.extra;
  if (!grid.wkt.empty()) x["crs"] = {{"wkt", grid.wkt}, {"epsg", grid.epsg}};
  x["geotransform"] = grid.gt;
  x["hillshade"] = {{"algorithm", algorithm_name(o.hillshade)},
                    {"azimuth", o.azimuth},
                    {"altitude", o.altitude},
                    {"z_factor", o.z_factor},
                    {"exaggeration", o.exaggeration},
                    {"shadows", o.shadows},
                    {"shadow_factor", 0.5},
                    {"scale", "gdaldem: 1 + 254 * cos(incidence)"}};
  x["color"] = base == Base::shade     ? "shade"
               : base == Base::imagery ? "imagery x shade / 255"
               : base == Base::relief  ? "relief ramp x shade / 255"
                                       : "hypsometric tint x shade / 255";
  if (use_ramp)
    x["relief_colors"] = {{"source", o.relief_colors}, {"file", ramp.source}, {"sha256", sha256_file(ramp.source)}};
  if (base == Base::imagery)
    x["imagery"] = {{"bands", o.bands.empty() ? nlohmann::json("auto") : nlohmann::json(o.bands)},
                    {"resampling", resampling_name(o.resampling)}};
  if (o.ao)
    x["ambient_occlusion"] = {{"method", "sky-view factor 1 - mean sin(horizon angle)"},
                              {"directions", o.ao_directions},
                              {"radius_samples", o.ao_radius},
                              {"applied", "colour x svf"}};
  x["vertical_exaggeration"] = o.exaggeration;
  x["georeferencing"] = src.georef;
  x["pyramid"] = {{"color", "area mean"},
                  {"height", o.lod_height == LodHeight::max ? "max" : "mean"},
                  {"nodata", "only where all 2 x 2 children are; height and colour from the valid children"}};
  x["fill_distance"] = o.fill_distance;
  if (periodic) x["periodic_band"] = band;
  nlohmann::json sources = nlohmann::json::array();
  auto add_source = [&](const std::string& path, const char* role) {
    sources.push_back({{"file", std::filesystem::path(path).filename().string()},
                       {"path", path},
                       {"role", role},
                       {"sha256", sha256_file(path)}});
  };
  add_source(o.dem, "dem");
  if (base == Base::imagery)
    for (const auto& im : o.imagery) add_source(im, "imagery");
  x["sources"] = sources;
  x["generator"] = std::string("voxel ") + VOXEL_VERSION;
  x["files"] = {{"level0_vrt", "level0.vrt"}, {"level0_color_vrt", "level0_color.vrt"}};
  x["quantisation"] = {{"max_error_m", pyramid.max_error_level0()}, {"bound_m", q.scale / 2}};
  writer->write_file("level0.vrt", level0_vrt(m, grid, false));
  writer->write_file("level0_color.vrt", level0_vrt(m, grid, true));
  writer->commit(m);
  report(1.0, "done");

  IngestResult result;
  result.out = o.out;
  result.width = W;
  result.height = H;
  result.levels = m.levels;
  result.tiles = pyramid.tiles();
  result.scale = q.scale;
  result.offset = q.offset;
  result.min_m = min_m;
  result.max_m = max_m;
  result.voids_filled = voids;
  result.nodata_samples = nodata;
  result.max_quantisation_error_m = pyramid.max_error_level0();
  result.manifest = m.to_json();
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return result;
}

}  // namespace voxel
