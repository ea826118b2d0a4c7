// The stages of the ingest pipeline (ingest_stages.hpp), shared by the one-process ingest
// (ingest.cpp) and the partitioned one (partition.cpp).
#include "ingest_stages.hpp"

#include <unistd.h>
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <memory>
#include <numbers>
#include <optional>

#include "ambient_occlusion.hpp"
#include "colorize.hpp"
#include "dataset_output.hpp"
#include "dem_reader.hpp"
#include "gdal_util.hpp"
#include "hillshade.hpp"
#include "imagery.hpp"
#include "ingest_trace.hpp"
#include "periodic.hpp"
#include "pyramid_writer.hpp"
#include "quantize.hpp"
#include "relief_colors.hpp"
#include "sha256.hpp"
#include "side_thread.hpp"
#include "source_entry.hpp"
#include "voxel/core/error.hpp"
#include "voxel/core/number_text.hpp"
#include "voxel/ingest/dataset_writer.hpp"
#include "voxel/ingest/georef.hpp"
#include "work_dem.hpp"

namespace voxel::ingest_detail {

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
    throw Error("--resolution", std::to_string(*o.resolution) +
                                    " must be a positive finite cell size (in the DEM CRS's horizontal unit)");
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
  parse_stretch(o.stretch);  // refused before any work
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

// Bytes of tiles per level-0 sample, levels and both PNGs together (16-bit heights, RGB colour):
// measured on the shipped DEMs (docs/scale.md), rounded down so that the check never refuses an
// ingest that fits.
constexpr double kTileBytesPerSample = 1.0;

void check_disk_space(const IngestOptions& o, const Grid& grid, bool work_raster) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path parent = fs::absolute(fs::path(o.out), ec).parent_path();
  const fs::space_info space = fs::space(parent, ec);
  if (ec) return;  // no figure to check against: the writes say it when the disk fills
  const double samples = double(grid.width) * double(grid.height);
  const double work = work_raster ? 4 * samples : 0, tiles = kTileBytesPerSample * samples;
  if (work + tiles <= double(space.available)) return;
  auto gib = [](double b) { return fixed_text(b / double(1 << 30), 1) + " GiB"; };
  std::string how = "free space there or write --out on a larger disk";
  if (o.resolution) how += ", or pass a coarser --resolution";
  if (work_raster) how += ", or ingest in parts (--parts N, docs/scale.md: no work raster)";
  throw Error(o.resolution ? std::string("--resolution") : o.out,
              "the dataset needs about " + gib(work + tiles) + " of disk (" + std::to_string(grid.width) + " x " +
                  std::to_string(grid.height) + " samples: " +
                  (work_raster ? gib(work) + " of work raster and " : std::string()) + "about " + gib(tiles) +
                  " of tiles) but " + parent.string() + " has " + gib(double(space.available)) + " free; " + how);
}

// GDAL once per process, its block cache capped (the strips bound the rest of the memory).
void prepare_gdal() {
  ensure_gdal();
  if (GDALGetCacheMax64() > (std::int64_t(64) << 20)) GDALSetCacheMax64(std::int64_t(64) << 20);
}

// The manifest's grid keys; the rest (describe) once the pixels are known.
Manifest grid_manifest(const IngestOptions& o, const Grid& grid) {
  Manifest m;
  m.width = grid.width;
  m.height = grid.height;
  m.tile_size = o.tile;
  m.levels = levels_for(grid.width, grid.height, o.tile);
  m.bits = o.bits;
  m.cell_size_m = grid.cell_m;
  m.periodic = o.periodic;
  return m;
}

// The dataset writer, with its errors re-said about --out.
std::unique_ptr<DatasetWriter> open_writer(const IngestOptions& o, const Manifest& m) {
  try {
    return std::make_unique<DatasetWriter>(o.out, m, o.force);
  } catch (const Error& e) {
    throw Error(o.out, std::string("cannot be written: ") + e.what());
  }
}

ColorPlan plan_color(const IngestOptions& o, const Grid& grid, bool plan_files) {
  ColorPlan c;
  if (!o.relief_colors.empty()) c.ramp = read_relief_ramp(o.relief_colors);
  if (o.color == ColorMode::shade)
    c.base = Base::shade;
  else if (o.color == ColorMode::relief ||
           (o.color == ColorMode::automatic && o.imagery.empty() && !o.relief_colors.empty()))
    c.base = Base::relief;
  else if (drapes_imagery(o))
    c.base = Base::imagery;
  c.imagery.bands = o.bands;
  c.imagery.stretch = parse_stretch(o.stretch);
  c.imagery.resampling = resampling_name(o.resampling);
  // Percentages of the ramp are of the valid range; imagery with gaps also falls back to the ramp.
  c.use_ramp = !o.relief_colors.empty() && (c.base == Base::relief || c.base == Base::imagery);
  if (c.base == Base::imagery && plan_files) {
    plan_imagery(o.imagery, c.imagery);
    for (const auto& plan : c.imagery.plans)
      if (!plan.warning.empty()) c.warnings.push_back(plan.warning);
    check_imagery_overlap(o.imagery, grid, c.imagery);
  }
  return c;
}

std::unique_ptr<WorkDem> materialise_dem(const IngestOptions& o, const DemSource& src, const std::string& work_dir) {
  std::filesystem::create_directories(work_dir);
  WorkSpec spec;
  spec.strip_rows = o.tile;
  spec.fill_distance = fill_distance_on_grid(o.fill_distance, src.resolution);
  spec.periodic = o.periodic;
  spec.runs_dir = work_dir;
  auto work = std::make_unique<WorkDem>(src, work_dir, o.dem, spec);
  if (o.periodic && work->nodata() > 0)
    throw Error("--periodic", std::to_string(work->nodata()) + " samples of " + o.dem +
                                  " stay nodata with --fill-distance " + std::to_string(o.fill_distance) +
                                  "; a periodic map needs none (raise --fill-distance)");
  return work;
}

bool mostly_nodata(std::int64_t nodata_samples, const Grid& grid) {
  return 2 * nodata_samples > std::int64_t(grid.width) * grid.height;
}

// The column fix of one channel from its two top and two bottom rows (each row-fixed first).
ColumnFix column_fix_from_edges(Raster<float> top, Raster<float> bottom, int band, int map_height) {
  const int W = top.width;
  for (int j = 0; j < 2; ++j) {
    fix_line(&top.at(0, j), W, 1, band);
    fix_line(&bottom.at(0, j), W, 1, band);
  }
  return ColumnFix::from_edge_rows(&top.at(0, 0), &top.at(0, 1), &bottom.at(0, 0), &bottom.at(0, 1), W, map_height,
                                   band);
}

WrapFix fit_wrap(const IngestOptions& o, const WorkDem& work, const Grid& grid, const ColorPlan& color) {
  WrapFix f;
  f.periodic = o.periodic;
  f.width = grid.width;
  f.height = grid.height;
  f.band = periodic_band(grid.width, grid.height);
  if (!o.periodic) return f;
  const int W = grid.width, H = grid.height;
  f.heights = column_fix_from_edges(work.rows(0, 2, false), work.rows(H - 2, H, false), f.band, H);
  if (color.base == Base::imagery) {
    const Imagery top = warp_imagery(o.imagery, grid, 0, 2, color.imagery),
                  bottom = warp_imagery(o.imagery, grid, H - 2, H, color.imagery);
    for (int ch = 0; ch < 3; ++ch) {
      Raster<float> t(W, 2), b(W, 2);
      for (std::size_t k = 0; k < t.v.size(); ++k) {
        t.v[k] = top.rgb.rgb[3 * k + ch];
        b.v[k] = bottom.rgb.rgb[3 * k + ch];
      }
      f.image[ch] = column_fix_from_edges(std::move(t), std::move(b), f.band, H);
    }
  }
  return f;
}

// Known from the copy, unless the periodic corrections change it.
HeightRange height_range(const WorkDem& work, const WrapFix& wrap, int strip_rows) {
  if (!wrap.periodic) return {work.min_m(), work.max_m()};
  HeightRange r{1e300, -1e300};
  const int H = work.height();
  for (int y0 = 0; y0 < H; y0 += strip_rows) {
    Raster<float> rows = work.rows(y0, std::min(H, y0 + strip_rows), false);
    wrap.fix_rows(rows, y0);
    for (float v : rows.v) {
      r.min_m = std::min(r.min_m, double(v));
      r.max_m = std::max(r.max_m, double(v));
    }
  }
  return r;
}

StripShading strip_shading(const IngestOptions& o, const Grid& grid, HeightRange range) {
  StripShading s;
  s.shade.algorithm = o.hillshade;
  s.shade.azimuth = o.azimuth;
  s.shade.altitude = o.altitude;
  s.shade.z = o.z_factor * o.exaggeration;
  s.shade.periodic_x = o.periodic;
  // 1 row for the 3 x 3 kernel; with shadows, as far as the sun line can travel before it clears
  // the highest sample; with AO, the horizon search radius.
  if (o.shadows) {
    const double az = o.azimuth * std::numbers::pi / 180;
    const double step_m = std::hypot(std::sin(az) * grid.cell_m[0], std::cos(az) * grid.cell_m[1]);
    const double steps =
        (range.max_m - range.min_m) * s.shade.z / (std::tan(o.altitude * std::numbers::pi / 180) * step_m);
    s.halo = 2 + int(std::min(double(grid.height), std::ceil(steps * std::abs(std::cos(az)))));
  }
  s.ao.directions = o.ao_directions;
  s.ao.radius = o.ao_radius;
  s.ao.z = s.shade.z;
  s.ao.periodic_x = o.periodic;
  if (o.ao) s.halo = std::max(s.halo, o.ao_radius);
  return s;
}

// Rows [first, first + n) of r.
template <class R>
R rows_of(const R& r, int first, int n) {
  R out(r.width, n);
  std::copy_n(r.v.begin() + std::ptrdiff_t(std::size_t(first) * r.width), out.v.size(), out.v.begin());
  return out;
}

// Level-0 rows [y0, y1) as heights and colours, from a window with halo rows. Each raster with
// halo rows is released as soon as its rows are cut out, so that at most the window, its shade
// and the rows' copies are alive at once, and only the rows reach the pyramid.
static std::pair<Raster<float>, RgbRaster> strip_rows(const IngestOptions& o, const Grid& grid, const WorkDem& work,
                                                      const WrapFix& wrap, const ColorPlan& color,
                                                      const StripShading& shading, HeightRange range, int y0, int y1) {
  const int H = grid.height, halo = shading.halo;
  const bool periodic = o.periodic;
  const bool imagery = color.base == Base::imagery;
  const int ya = periodic ? y0 - halo : std::max(0, y0 - halo);
  const int yb = periodic ? y1 + halo : std::min(H, y1 + halo);
  const int off = y0 - ya, n = y1 - y0;
  Raster<float> win = work.rows(ya, yb, periodic);
  wrap.fix_rows(win, ya);
  Raster<std::uint8_t> sh;
  if (o.shadows) sh = rows_of(cast_shadows(win, grid.cell_m[0], grid.cell_m[1], shading.shade), off, n);
  Raster<float> svf;
  if (o.ao) svf = sky_view(win, off, off + n, grid.cell_m[0], grid.cell_m[1], shading.ao);
  std::optional<TraceSpan> span(std::in_place, "hillshade");
  Raster<float> s = rows_of(hillshade(win, grid.cell_m[0], grid.cell_m[1], shading.shade), off, n);
  Raster<float> z = rows_of(win, off, n);
  win = Raster<float>();
  span.emplace("imagery");
  Imagery im;
  if (imagery) {
    im = warp_imagery(o.imagery, grid, y0, y1, color.imagery);
    wrap.fix_image(im, y0);
  }
  span.emplace("colour");
  RgbRaster rgb = colorize(z, s, o.shadows ? &sh : nullptr, imagery ? &im : nullptr, color.base, range.min_m,
                           range.max_m, color.use_ramp ? &color.ramp : nullptr, o.ao ? &svf : nullptr);
  return {std::move(z), std::move(rgb)};
}

// One pass over the strips of one tile row each, read with their halo rows; each strip's own
// rows go to the pyramid as heights and colours (its level-0 tiles, the coarser levels, every PNG
// and texel-store write) on the feeder's thread while the next strip is made on this one, so that
// neither stage waits for the other's serial steps (docs/ingest.md, "The timeline"). One strip is
// handed over at a time and pushed in order, so the bytes are those of pushing here; memory: one
// strip being pushed beside the one being made (7 bytes a sample of its rows).
void write_strips(const IngestOptions& o, const Grid& grid, const WorkDem& work, const WrapFix& wrap,
                  const ColorPlan& color, const StripShading& shading, HeightRange range, PyramidWriter& pyramid,
                  const ProgressFn& report, int y_begin, int y_end) {
  SideThread feeder;
  for (int y0 = y_begin; y0 < y_end; y0 += o.tile) {
    const int y1 = std::min(y_end, y0 + o.tile);
    auto strip = strip_rows(o, grid, work, wrap, color, shading, range, y0, y1);
    TraceSpan span("hand over", y0 / o.tile);
    feeder.wait();  // the previous strip pushed, its error rethrown: no strip pushed after a failed one
    feeder.run([&pyramid, strip = std::move(strip)]() mutable {
      pyramid.push_level0(std::move(strip.first), std::move(strip.second));
    });
    report(0.2 + 0.75 * (y1 - y_begin) / std::max(1, y_end - y_begin), "tiles");
  }
  feeder.wait();
}

// sources[]: each input with its role and checksum (a remote one with its GDAL path instead).
nlohmann::json source_list(const IngestOptions& o, const ColorPlan& color) {
  nlohmann::json sources = nlohmann::json::array();
  auto add_source = [&](const std::string& path, const char* role) { sources.push_back(source_entry(path, role)); };
  add_source(o.dem, "dem");
  if (color.base == Base::imagery)
    for (std::size_t k = 0; k < o.imagery.size(); ++k) {
      add_source(o.imagery[k], "imagery");
      sources.back().update(to_json(color.imagery.plans[k]));  // the bands and stretch used
    }
  return sources;
}

void set_elevation(Manifest& m, const IngestOptions& o, const Elevation& e) {
  m.scale = e.q.scale;
  m.offset = e.q.offset;
  m.min_m = e.range.min_m;
  m.max_m = e.range.max_m;
  m.voids_filled = e.voids_filled;
  m.nodata_samples = e.nodata_samples;
  if (e.nodata_samples > 0) m.nodata_code = 0;
  m.nodata_as = o.nodata_as == NodataAs::sea ? "sea" : "void";
}

void describe(Manifest& m, const IngestOptions& o, const DemSource& src, const ColorPlan& color, const Elevation& e,
              const WrapFix& wrap, double max_error_m, nlohmann::json sources) {
  set_elevation(m, o, e);
  auto& x = m.extra;
  const Grid& grid = src.grid;
  if (!grid.wkt.empty()) {
    // The render's curvature radius, kept so that a server's views need no PROJ (GeoRef).
    const double radius = GeoRef::make(grid.wkt, grid.gt, m.width, m.height, grid.epsg).earth_radius_m();
    x["crs"] = {{"wkt", grid.wkt}, {"epsg", grid.epsg}, {"earth_radius_m", radius}};
  }
  add_dem_keys(src, x);  // the heights' unit, a compound CRS's parts
  x["geotransform"] = grid.gt;
  x["hillshade"] = {{"algorithm", algorithm_name(o.hillshade)},
                    {"azimuth", o.azimuth},
                    {"altitude", o.altitude},
                    {"z_factor", o.z_factor},
                    {"exaggeration", o.exaggeration},
                    {"shadows", o.shadows},
                    {"shadow_factor", 0.5},
                    {"scale", "gdaldem: 1 + 254 * cos(incidence)"}};
  x["color"] = color.base == Base::shade     ? "shade"
               : color.base == Base::imagery ? "imagery x shade / 255"
               : color.base == Base::relief  ? "relief ramp x shade / 255"
                                             : "hypsometric tint x shade / 255";
  if (color.use_ramp)
    x["relief_colors"] = {
        {"source", o.relief_colors}, {"file", color.ramp.source}, {"sha256", sha256_file(color.ramp.source)}};
  if (color.base == Base::imagery)
    x["imagery"] = {{"bands", o.bands.empty() ? nlohmann::json("auto") : nlohmann::json(o.bands)},
                    {"resampling", resampling_name(o.resampling)},
                    {"stretch", color.imagery.stretch.text()}};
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
  x["fill_distance"] = o.fill_distance;  // DEM samples; fill.distance_grid_samples on the grid
  // Only when imagery or --resolution could move the grid: a DEM-only manifest stays as it was.
  if (o.resolution || !o.imagery.empty()) x["grid"] = src.resolution.to_json();
  x["fill"] = {{"rule", "enclosed voids within fill_distance"},
               {"method", "laplace"},
               {"voids", e.voids},
               {"enclosed_voids", e.enclosed_voids}};
  if (src.resolution.cell) x["fill"]["distance_grid_samples"] = fill_distance_on_grid(o.fill_distance, src.resolution);
  if (o.periodic) x["periodic_band"] = wrap.band;
  x["sources"] = sources.is_null() ? source_list(o, color) : std::move(sources);
  x["generator"] = std::string("voxel ") + VOXEL_VERSION;
  x["files"] = {{"level0_vrt", "level0.vrt"}, {"level0_color_vrt", "level0_color.vrt"}};
  x["quantisation"] = {{"max_error_m", max_error_m}, {"bound_m", e.q.scale / 2}};
}

void write_vrts_and_commit(DatasetWriter& writer, const Manifest& m, const Grid& grid) {
  writer.write_file("level0.vrt", level0_vrt(m, grid, false));
  writer.write_file("level0_color.vrt", level0_vrt(m, grid, true));
  writer.commit(m);
}

IngestResult result_of(const IngestOptions& o, const Manifest& m, const Elevation& e, const ColorPlan& color, int tiles,
                       double max_error_level0, std::chrono::steady_clock::time_point t0) {
  IngestResult result;
  result.out = o.out;
  result.width = m.width;
  result.height = m.height;
  result.levels = m.levels;
  result.tiles = tiles;
  result.scale = e.q.scale;
  result.offset = e.q.offset;
  result.min_m = e.range.min_m;
  result.max_m = e.range.max_m;
  result.voids_filled = e.voids_filled;
  result.nodata_samples = e.nodata_samples;
  result.warnings = color.warnings;
  result.max_quantisation_error_m = max_error_level0;
  result.manifest = m.to_json();
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return result;
}

}  // namespace voxel::ingest_detail
