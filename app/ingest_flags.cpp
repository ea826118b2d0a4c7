// The options of `voxel ingest` (ingest_flags.hpp): their flags and the IngestOptions they give.
#include "ingest_flags.hpp"

#include <cstdlib>

#include "voxel/core/error.hpp"

namespace voxel {

namespace {

// --resolution METRES: the whole text a number; the domain (> 0, finite, within the sample limit) is
// the library's to check, so that both callers refuse the same values.
double parse_resolution_metres(const std::string& text) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size())
    throw Error("--resolution", "'" + text + "' is not dem, imagery or a cell size in the DEM CRS's unit");
  return v;
}

}  // namespace

void IngestFlags::add_to(CLI::App& cmd_ref) {
  CLI::App* cmd = &cmd_ref;
  cmd->add_option("DEM", o.dem,
                  "DEM raster: a file GDAL reads (GeoTIFF, VRT...), a GDAL path (/vsicurl/, /vsis3/, /vsizip/...) "
                  "or an http(s):// URL")
      ->required();
  cmd->add_option("--imagery", o.imagery,
                  "imagery raster(s) warped onto the DEM grid (RGB, grey or palette; file, GDAL path or URL)");
  cmd->add_option("--z-unit", o.z_unit,
                  "the DEM's height unit, overriding what it declares: m, ft, ftUS or FACTOR (metres per unit)");
  cmd->add_option("--config", o.gdal_config,
                  "GDAL configuration option KEY VALUE, repeatable (AWS_S3_ENDPOINT, GDAL_HTTP_MAX_RETRY, ...)");
  cmd->add_flag("--allow-vrt-sources", o.allow_vrt_sources,
                "VRT inputs may read any file (sources outside their folder, raw raster bands): trusted inputs only");
  cmd->add_option("--out", o.out, "dataset folder to write")->required();
  cmd->add_option("--bits", o.bits, "height code bits")->check(CLI::IsMember({8, 16}))->capture_default_str();
  cmd->add_option("--tile", o.tile, "tile side in samples")->check(CLI::Range(16, 4096))->capture_default_str();
  cmd->add_flag("--periodic", o.periodic, "blend a border band so the map tiles seamlessly");
  cmd->add_option("--hillshade", hillshade, "shading algorithm")
      ->check(CLI::IsMember({"horn", "zevenbergen-thorne", "multidirectional", "none"}))
      ->capture_default_str();
  cmd->add_option("--azimuth", o.azimuth, "sun azimuth, degrees clockwise from north")->capture_default_str();
  cmd->add_option("--altitude", o.altitude, "sun altitude, degrees in (0, 90]")->capture_default_str();
  cmd->add_option("--z-factor", o.z_factor, "vertical factor for shading (as gdaldem -z)")->capture_default_str();
  cmd->add_option("--color", color,
                  "colour: imagery x shade, tint x shade, relief ramp x shade, or the shade alone (grey)")
      ->check(CLI::IsMember({"auto", "imagery", "tint", "shade", "relief"}))
      ->capture_default_str();
  cmd->add_flag("--shadows", o.shadows, "cast shadows (march towards the sun)");
  cmd->add_option("--exaggeration", o.exaggeration, "vertical exaggeration for shading/shadows (recorded)")
      ->capture_default_str();
  cmd->add_option("--target-crs", o.target_crs, "warp the DEM to this projected CRS (e.g. EPSG:32633)");
  cmd->add_option("--resolution", resolution,
                  "dataset grid: the DEM's (dem), the imagery's up to 4x the DEM's samples per axis (imagery, "
                  "the default; the DEM's without imagery), or METRES per sample in the DEM CRS's horizontal unit "
                  "(metres for UTM); heights cubic on a grid finer than the DEM");
  cmd->add_option("--cell-size", cell_size, "cell size in metres for a DEM without georeferencing");
  cmd->add_option("--lod-height", lod, "pyramid height downsampling")
      ->check(CLI::IsMember({"mean", "max"}))
      ->capture_default_str();
  cmd->add_option("--fill-distance", o.fill_distance,
                  "fill voids that valid data encloses, at most N samples from it (0: none); the rest stay nodata")
      ->capture_default_str();
  cmd->add_option("--nodata-as", nodata_as, "what nodata is: void (no terrain) or sea (water at the sea level)")
      ->check(CLI::IsMember({"void", "sea"}))
      ->capture_default_str();
  cmd->add_option("--relief-colors", o.relief_colors,
                  "gdaldem color-relief colour file, or a named ramp: hypsometric, grey, bathymetric");
  cmd->add_flag("--ao", o.ao, "bake ambient occlusion (sky-view factor) into the colour");
  cmd->add_option("--ao-directions", o.ao_directions, "ambient occlusion: horizon directions")->capture_default_str();
  cmd->add_option("--ao-radius", o.ao_radius, "ambient occlusion: horizon search radius in samples")
      ->capture_default_str();
  cmd->add_option("--bands", o.bands, "imagery bands as R,G,B (1-based), e.g. 3,2,1 for Landsat natural colour")
      ->delimiter(',')
      ->expected(3);
  cmd->add_option("--stretch", o.stretch,
                  "imagery contrast stretch per band: none, minmax or pLOW-HIGH percent clip (default p2-98, none "
                  "for 8-bit RGB)");
  cmd->add_option("--resampling", resampling, "warp resampling of the DEM and the imagery")
      ->check(CLI::IsMember({"nearest", "bilinear", "cubic", "lanczos"}))
      ->capture_default_str();
  cmd->add_flag("--force", o.force, "replace an existing dataset");
}

IngestOptions IngestFlags::options(const CLI::App& cmd) const {
  IngestOptions o = this->o;
  if (hillshade == "horn")
    o.hillshade = HillshadeAlgorithm::horn;
  else if (hillshade == "zevenbergen-thorne")
    o.hillshade = HillshadeAlgorithm::zevenbergen_thorne;
  else if (hillshade == "none")
    o.hillshade = HillshadeAlgorithm::none;
  else
    o.hillshade = HillshadeAlgorithm::multidirectional;
  if (color == "imagery")
    o.color = ColorMode::imagery;
  else if (color == "tint")
    o.color = ColorMode::tint;
  else if (color == "shade")
    o.color = ColorMode::shade;
  else if (color == "relief")
    o.color = ColorMode::relief;
  else
    o.color = ColorMode::automatic;
  o.lod_height = lod == "max" ? LodHeight::max : LodHeight::mean;
  o.nodata_as = nodata_as == "sea" ? NodataAs::sea : NodataAs::void_;
  o.resampling = resampling == "nearest"   ? Resampling::nearest
                 : resampling == "cubic"   ? Resampling::cubic
                 : resampling == "lanczos" ? Resampling::lanczos
                                           : Resampling::bilinear;
  if (cmd.count("--resolution")) {
    if (resolution == "dem")
      o.grid_from = GridFrom::dem;
    else if (resolution == "imagery")
      o.grid_from = GridFrom::imagery;
    else
      o.resolution = parse_resolution_metres(resolution);
  }
  if (cmd.count("--cell-size")) o.cell_size = cell_size;
  return o;
}

}  // namespace voxel
