#include "dem_reader.hpp"
#include "vrt_sources.hpp"

#include <cmath>
#include <sstream>

#include <gdal_utils.h>
#include <gdalwarper.h>
#include <ogr_spatialref.h>
#include <GeographicLib/UTMUPS.hpp>

#include "gdal_util.hpp"
#include "voxel/core/error.hpp"
#include "voxel/core/number_text.hpp"
#include "voxel/ingest/georef.hpp"

namespace voxel::ingest_detail {

namespace {

struct SrsPtr {
  OGRSpatialReferenceH h = nullptr;
  SrsPtr() : h(OSRNewSpatialReference(nullptr)) {}
  ~SrsPtr() { OSRDestroySpatialReference(h); }
  SrsPtr(const SrsPtr&) = delete;
  SrsPtr& operator=(const SrsPtr&) = delete;
};

// Centre of the raster as lon/lat on its own geographic CRS.
std::array<double, 2> centre_lonlat(GDALDatasetH ds, OGRSpatialReferenceH srs, const double* gt) {
  const double cx = GDALGetRasterXSize(ds) / 2.0, cy = GDALGetRasterYSize(ds) / 2.0;
  double x = gt[0] + gt[1] * cx + gt[2] * cy, y = gt[3] + gt[4] * cx + gt[5] * cy;
  if (OSRIsGeographic(srs)) return {x, y};
  SrsPtr geo;
  OSRCopyGeogCSFrom(geo.h, srs);
  OSRSetAxisMappingStrategy(geo.h, OAMS_TRADITIONAL_GIS_ORDER);
  auto ct = OCTNewCoordinateTransformation(srs, geo.h);
  if (!ct || !OCTTransform(ct, 1, &x, &y, nullptr)) {
    if (ct) OCTDestroyCoordinateTransformation(ct);
    throw Error("--target-crs", "cannot find the DEM centre in geographic coordinates" + last_gdal_error());
  }
  OCTDestroyCoordinateTransformation(ct);
  return {x, y};
}

std::string zone_name(int epsg) {
  if (epsg == 32661) return "UPS north";
  if (epsg == 32761) return "UPS south";
  const int zone = epsg % 100;
  return "UTM " + std::to_string(zone) + (epsg / 100 == 326 ? "N" : "S");
}

// Runs GDALWarp into a virtual (VRT) dataset; pixels are computed when read.
DatasetPtr warp_to(GDALDatasetH src, const std::string& dem_path, const std::string& target_wkt,
                   std::optional<std::array<double, 2>> cell, const std::string& resampling) {
  std::vector<std::string> args = {"-of", "VRT", "-t_srs", target_wkt, "-r", resampling, "-ot", "Float32", "-dstnodata",
                                   "nan", "-et", "0",
                                   // heights keep their datum and unit (the unit factor is applied
                                   // on read): no vertical shift for a compound CRS
                                   "-novshift",
                                   // sample a grid, not only chunk edges, when finding source windows:
                                   // without it chunks around a pole find no source pixels
                                   "-wo", "SAMPLE_GRID=YES"};
  if (cell) {
    // Full precision: std::to_string's 6 decimals would shift a fine cell's grid by up to 5e-7.
    args.insert(args.end(), {"-tr", number_text((*cell)[0]), number_text((*cell)[1])});
  }
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  GDALWarpAppOptions* opts = GDALWarpAppOptionsNew(argv.data(), nullptr);
  int usage_error = 0;
  GDALDatasetH srcs[] = {src};
  CPLErrorReset();
  DatasetPtr out(GDALWarp("", nullptr, 1, srcs, opts, &usage_error));
  GDALWarpAppOptionsFree(opts);
  if (!out) throw Error(dem_path, "cannot be warped to the target CRS" + last_gdal_error());
  return out;
}

// Refuses, before the warp is set up, a cell that would make a side longer than the format allows.
void check_grid_size(const GridResolution& r, int base_w, int base_h) {
  const auto k = r.refinement();
  const double w = std::round(base_w * k[0]), h = std::round(base_h * k[1]);
  if (w <= kMaxIngestSide && h <= kMaxIngestSide) return;
  std::ostringstream s;
  s << "the ingest grid would be " << w << " x " << h << " samples (" << base_w << " x " << base_h
    << " DEM samples at a cell of " << (*r.cell)[0] << " x " << (*r.cell)[1]
    << "), more than the dataset format's limit of " << kMaxIngestSide << " samples a side; pass "
    << (r.source == "imagery" ? "--resolution dem or " : "") << "a coarser --resolution METRES";
  throw Error("--resolution", s.str());
}

}  // namespace

const char* resampling_name(Resampling r) {
  switch (r) {
    case Resampling::nearest:
      return "near";
    case Resampling::bilinear:
      return "bilinear";
    case Resampling::cubic:
      return "cubic";
    case Resampling::lanczos:
      return "lanczos";
  }
  return "bilinear";
}

int utm_epsg_for(double lon, double lat) {
  const int zone = GeographicLib::UTMUPS::StandardZone(lat, lon);
  const bool north = lat >= 0;
  if (zone == GeographicLib::UTMUPS::UPS) return north ? 32661 : 32761;
  return (north ? 32600 : 32700) + zone;
}

DemSource open_dem(const IngestOptions& o) {
  DemSource dem;
  // The VRT restrictions first, so that an explicit --config of the same key wins.
  auto config = vrt_gdal_options(o.allow_vrt_sources);
  config.insert(config.end(), o.gdal_config.begin(), o.gdal_config.end());
  dem.config = std::make_unique<GdalConfigScope>(config);
  // --z-unit is checked before the DEM is opened (a remote open can take seconds).
  std::optional<VerticalUnit> z_unit;
  if (!o.z_unit.empty()) z_unit = parse_z_unit(o.z_unit);
  dem.source = open_raster(o.dem);
  GDALDatasetH ds = dem.source.get();
  dem.unit = z_unit ? *z_unit : declared_unit(GDALGetRasterBand(ds, 1), GDALGetSpatialRef(ds), o.dem);
  // The heights are band 1. A file with more bands (a fuzzed TIFF had 28526) is read through a
  // view of band 1 alone, so that the warper does not set up every band (2 GB for that one).
  if (GDALGetRasterCount(ds) > 1) {
    char b[] = "-b", one[] = "1", of[] = "-of", vrt[] = "VRT";
    char* argv[] = {b, one, of, vrt, nullptr};
    GDALTranslateOptions* opts = GDALTranslateOptionsNew(argv, nullptr);
    int usage_error = 0;
    CPLErrorReset();
    dem.band1.reset(GDALTranslate("", ds, opts, &usage_error));
    GDALTranslateOptionsFree(opts);
    if (!dem.band1) throw Error(o.dem, "its first band cannot be read" + last_gdal_error());
    ds = dem.band1.get();
  }
  const int sw = GDALGetRasterXSize(ds), sh = GDALGetRasterYSize(ds);
  if (sw < 2 || sh < 2)
    throw Error(o.dem,
                "is " + std::to_string(sw) + " x " + std::to_string(sh) + " samples; a DEM needs at least 2 x 2");

  double gt[6];
  const bool has_gt = GDALGetGeoTransform(ds, gt) == CE_None;
  OGRSpatialReferenceH srs = GDALGetSpatialRef(ds);
  dem.georef = nlohmann::json::object();

  if (!srs || !has_gt) {
    if (!o.cell_size)
      throw Error(o.dem,
                  "has no georeferencing (no CRS or geotransform); pass --cell-size METRES "
                  "to ingest it as a local grid");
    if (!o.target_crs.empty() || o.resolution)
      throw Error("--target-crs", "cannot warp a DEM that has no georeferencing");
    dem.grid.gt = {0, *o.cell_size, 0, 0, 0, -*o.cell_size};
    dem.grid.cell_m = {*o.cell_size, *o.cell_size};
    dem.georef = {{"method", "local"}, {"cell_size_m", *o.cell_size}};
  } else {
    if (o.cell_size)
      throw Error("--cell-size", "only applies to a DEM without georeferencing; " + o.dem + " has a CRS");
    const bool geographic = OSRIsGeographic(srs);
    const bool north_up = gt[2] == 0 && gt[4] == 0 && gt[1] > 0 && gt[5] < 0;
    std::string target_wkt;
    std::string reason;
    if (!o.target_crs.empty()) {
      SrsPtr t;
      if (OSRSetFromUserInput(t.h, o.target_crs.c_str()) != OGRERR_NONE)
        throw Error("--target-crs", "'" + o.target_crs + "' is not a CRS GDAL knows" + last_gdal_error());
      if (!OSRIsProjected(t.h)) throw Error("--target-crs", "'" + o.target_crs + "' must be a projected CRS (metres)");
      target_wkt = srs_wkt(t.h);
      reason = "warped to --target-crs";
    } else if (geographic) {
      const auto c = centre_lonlat(ds, srs, gt);
      const int epsg = utm_epsg_for(c[0], c[1]);
      SrsPtr t;
      OSRImportFromEPSG(t.h, epsg);
      target_wkt = srs_wkt(t.h);
      reason = "geographic DEM warped to the " + zone_name(epsg) +
               " zone of its centre (GeographicLib UTMUPS::StandardZone)";
    } else if (!north_up) {
      target_wkt = srs_wkt(srs);
      reason = "rotated/flipped grid warped north-up";
    }
    // The base grid (the DEM's, or its warp at the cell GDAL suggests), then the cell
    // --resolution asks for (grid_resolution.hpp).
    DatasetPtr base;
    double base_gt[6];
    std::copy(gt, gt + 6, base_gt);
    const std::string grid_wkt = target_wkt.empty() ? srs_wkt(srs) : target_wkt;
    if (!target_wkt.empty()) {
      base = warp_to(ds, o.dem, target_wkt, std::nullopt, resampling_name(o.resampling));
      GDALGetGeoTransform(base.get(), base_gt);
    }
    const GDALDatasetH base_ds = base ? base.get() : ds;
    dem.resolution = choose_resolution(o, {std::abs(base_gt[1]), std::abs(base_gt[5])}, grid_wkt);
    const char* kernel = resampling_name(o.resampling);
    if (dem.resolution.cell) {
      check_grid_size(dem.resolution, GDALGetRasterXSize(base_ds), GDALGetRasterYSize(base_ds));
      // Heights between DEM samples: cubic follows the terrain's curvature where bilinear leaves
      // facets that the finer hillshade would show as creases.
      if (dem.resolution.finer()) kernel = "cubic";
      base = warp_to(ds, o.dem, grid_wkt, dem.resolution.cell, kernel);
      const std::string why = dem.resolution.source == "metres"
                                  ? "resampled to --resolution"
                                  : "resampled to the imagery's cell (--resolution imagery)";
      reason = reason.empty() ? why : reason + "; " + why;
    }
    if (base) {
      dem.warped = std::move(base);
      ds = dem.warped.get();
      GDALGetGeoTransform(ds, gt);
      dem.georef = {{"method", "warped"},
                    {"reason", reason},
                    {"resampling", kernel},
                    {"source_crs", OSRGetName(srs) ? OSRGetName(srs) : ""},
                    {"source_epsg", srs_epsg(srs)}};
      srs = GDALGetSpatialRef(ds);
    } else {
      dem.georef = {{"method", "kept"},
                    {"reason", "projected north-up DEM: level-0 sample (i, j) is source pixel (i, j)"}};
    }
    const double unit = OSRGetLinearUnits(srs, nullptr);
    std::copy(gt, gt + 6, dem.grid.gt.begin());
    dem.grid.cell_m = {std::abs(gt[1]) * unit, std::abs(gt[5]) * unit};
    dem.grid.wkt = srs_wkt(srs);
    dem.grid.epsg = srs_epsg(srs);
    const CompoundCodes parts = compound_epsg(srs);
    dem.grid.horizontal_epsg = parts.horizontal;
    dem.grid.vertical_epsg = parts.vertical;
  }

  const int w = GDALGetRasterXSize(ds), h = GDALGetRasterYSize(ds);
  if (w > kMaxIngestSide || h > kMaxIngestSide)
    throw Error(o.resolution ? std::string("--resolution") : o.dem,
                "the ingest grid would be " + std::to_string(w) + " x " + std::to_string(h) +
                    " samples, more than the dataset format's limit of " + std::to_string(kMaxIngestSide) +
                    " samples a side; pass a coarser --resolution METRES");
  dem.grid.width = w;
  dem.grid.height = h;
  // A CRS that cannot be placed on the Earth (no transformation to WGS 84: an engineering or local
  // CRS) would make a dataset that nothing opens (GeoRef::make is how the readers place it).
  if (!dem.grid.wkt.empty()) try {
      (void)GeoRef::make(dem.grid.wkt, dem.grid.gt, w, h, dem.grid.epsg);
    } catch (const Error& e) {
      throw Error(o.dem, "has a CRS that cannot be placed on the Earth (" + e.message() +
                             "); to ingest it as a local grid, remove its CRS (gdal_edit.py -unsetsrs) and pass "
                             "--cell-size METRES");
    }

  GDALRasterBandH band = GDALGetRasterBand(ds, 1);
  int has_scale = 0, has_offset = 0;
  dem.band_scale = GDALGetRasterScale(band, &has_scale);
  dem.band_offset = GDALGetRasterOffset(band, &has_offset);
  if (!has_scale) dem.band_scale = 1;
  if (!has_offset) dem.band_offset = 0;
  dem.band_scale *= dem.unit.to_metres;
  dem.band_offset *= dem.unit.to_metres;
  dem.has_scale_offset = dem.band_scale != 1 || dem.band_offset != 0;
  return dem;
}

void add_dem_keys(const DemSource& dem, nlohmann::json& extra) {
  auto& e = extra["elevation"];
  e["source_unit"] = dem.unit.name;
  e["unit_factor"] = dem.unit.to_metres;
  e["unit_from"] = dem.unit.from;
  if (extra.contains("crs") && dem.grid.vertical_epsg != 0) {
    extra["crs"]["horizontal_epsg"] = dem.grid.horizontal_epsg;
    extra["crs"]["vertical_epsg"] = dem.grid.vertical_epsg;
  }
}

}  // namespace voxel::ingest_detail
