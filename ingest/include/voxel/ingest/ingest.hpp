#pragma once
// `voxel ingest` as a library call: a DEM that GDAL reads (+ optional imagery) becomes a tiled,
// hillshaded dataset per the dataset contract of docs/design.md (manifest.json, L<k>/height, L<k>/color).
//
// Conventions: heights in metres (the DEM's are converted from z_unit, else from the band's
// UnitType, else from the unit of a compound CRS's vertical part; metres when none is declared;
// an unknown unit is refused); angles in degrees;
// azimuth clockwise from grid north (-y), as gdaldem does; altitude above the horizon in (0, 90].
// A projected DEM without target_crs/resolution, and without imagery finer than it (grid_from),
// keeps its grid: level-0 sample (i, j) is source pixel (i, j). A geographic DEM is warped (bilinear) to the UTM/UPS
// zone of its centre (GeographicLib UTMUPS::StandardZone) unless target_crs is given.
//
// Nodata: voids (the DEM's nodata, NaN, outside a warp's footprint) that valid data encloses and
// that lie within fill_distance samples of valid data are filled; the rest stay nodata, stored with
// elevation.nodata_code and never read as heights (hillshade, shadows, pyramid). docs/ingest.md has the details.
//
// Memory is bounded by strips of one tile row and the width, whatever the height (docs/ingest.md,
// "Streaming and memory"). The only size limits are the format's (kMaxIngestSide) and the disk's
// (the expected dataset size is checked against the free space before any pixel is read).
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

namespace voxel {

// Samples a side the dataset contract allows (the readers' kMaxDatasetSide: tile indices stay in int range).
inline constexpr int kMaxIngestSide = 1 << 24;

enum class HillshadeAlgorithm { horn, zevenbergen_thorne, multidirectional, none };  // none: shade 255 (unshaded)
// automatic: imagery if given, else relief if relief_colors is given, else tint
enum class ColorMode { automatic, imagery, tint, shade, relief };
enum class Resampling { nearest, bilinear, cubic, lanczos };  // GDAL warper kernels
enum class LodHeight { mean, max };
enum class NodataAs { void_, sea };  // what nodata is: nothing (sky shows through) or sea
// Whose cell size the dataset grid takes when no METRES resolution is given (--resolution dem|imagery).
// imagery: the finest imagery file's cell size (in the grid's CRS), at most kMaxRefinement times the
// DEM's samples per axis, never coarser than the DEM's; the DEM's grid when no imagery is draped.
enum class GridFrom { imagery, dem };
inline constexpr int kMaxRefinement = 4;  // samples per DEM sample per axis that --resolution imagery allows

struct IngestOptions {
  // Inputs are any name GDAL opens: a file (GeoTIFF, VRT...), /vsicurl/, /vsis3/, /vsigs/,
  // /vsiaz/, /vsizip/... paths as they are, http(s):// URLs through /vsicurl/.
  std::string dem;                   // the DEM
  std::vector<std::string> imagery;  // RGB(A), grey or palette rasters; later files win where both cover
  std::string out;                   // target dataset folder (its parent must exist and be writable)
  int bits = 16;                     // 8 or 16
  int tile = 256;                    // tile side in samples, [16, 4096]
  bool periodic = false;             // blend a border band so the map tiles seamlessly
  HillshadeAlgorithm hillshade = HillshadeAlgorithm::horn;
  double azimuth = 315;  // degrees clockwise from north, any value (wrapped)
  double altitude = 45;  // degrees, (0, 90]
  double z_factor = 1;   // > 0, multiplies heights for shading only (as gdaldem -z)
  ColorMode color = ColorMode::automatic;
  bool shadows = false;     // cast shadows: march from each sample towards the sun
  double exaggeration = 1;  // > 0, vertical exaggeration for shading/shadows; recorded
  std::string target_crs;   // anything OGR's SetFromUserInput takes ("EPSG:32633", WKT)
  // --resolution METRES: the cell size (> 0, finite) in the grid CRS's horizontal unit (metres for a
  // projected CRS, the UTM zone of a geographic DEM); overrides grid_from. Warps the DEM.
  std::optional<double> resolution;
  GridFrom grid_from = GridFrom::imagery;  // without `resolution` (--resolution dem|imagery)
  std::optional<double> cell_size;         // cell size in metres for a DEM with no georeferencing
  LodHeight lod_height = LodHeight::max;   // measured slightly better than mean (docs/ingest.md)
  bool force = false;                      // replace an existing dataset at `out`
  int fill_distance = 16;  // samples, >= 0: voids this close to valid data are filled, the rest stay nodata
  NodataAs nodata_as = NodataAs::void_;  // recorded as elevation.nodata_as for the renderer
  std::string relief_colors;  // gdaldem color-relief colour file, or a named ramp (hypsometric, grey, bathymetric)
  bool ao = false;            // bake the sky-view factor (ambient occlusion) into the colour
  int ao_directions = 16;     // horizon directions, [4, 360]
  int ao_radius = 32;         // horizon search radius in samples, [1, 1024]
  std::vector<int> bands;     // imagery bands as R,G,B (1-based), e.g. {3, 2, 1}; empty: by colour interpretation
  std::string stretch;  // imagery stretch: "" (auto), none, minmax, pLOW-HIGH (percentiles, 0 <= LOW < HIGH <= 100)
  Resampling resampling = Resampling::bilinear;  // for warping the DEM and the imagery
  // The DEM's height unit: "m", "ft", "ftUS" (or another spelling GDAL uses) or a factor, metres
  // per source unit (> 0); empty: as the DEM declares it. Overrides what the DEM declares.
  std::string z_unit;
  // GDAL configuration options (KEY, VALUE), set while the ingest runs (AWS_S3_ENDPOINT, ...).
  std::vector<std::pair<std::string, std::string>> gdal_config;
  // false (the default): VRT inputs are read with raw raster bands (VRTRawRasterBand) and Python
  // pixel functions disabled, and every VRT source must lie in the input VRT's folder (docs/ingest.md,
  // "VRT inputs"). true: any source (--allow-vrt-sources), for trusted inputs only.
  bool allow_vrt_sources = false;
};

struct IngestResult {
  std::string out;
  int width = 0, height = 0, levels = 0, tiles = 0;
  double scale = 1, offset = 0, min_m = 0, max_m = 0;
  double max_quantisation_error_m = 0;  // measured over level 0; <= scale / 2
  std::int64_t voids_filled = 0;
  std::int64_t nodata_samples = 0;  // level-0 samples left nodata (code 0) after filling
  double seconds = 0;
  std::vector<std::string> warnings;  // e.g. imagery bands guessed; the CLI prints them on stderr
  nlohmann::json manifest;            // the manifest written
  nlohmann::json summary() const;     // what `--json` prints
};

// fraction in [0, 1]; stage names the current step ("read", "hillshade", "tiles L0", ...).
using ProgressFn = std::function<void(double fraction, const std::string& stage)>;

// Throws voxel::Error naming the file or option that is wrong; on any error no dataset (and no
// temporary folder) is left at or beside `out`.
IngestResult ingest(const IngestOptions& options, const ProgressFn& progress = {});

// Partitioned ingest (docs/scale.md): a plan, `parts` independent parts (any order, any machine
// that sees the folder beside `out`), a finish; the dataset is byte for byte ingest()'s. Every
// step takes the plan's options (a step given others is refused, naming the option); --force and
// --config may differ. The work lives in `.<name>.parts/` beside `out` until the finish commits.
// ingest_plan: the global pass (height range, voids, which voids are enclosed, imagery
// statistics) into the plan; returns `parts`. ingest_part: level-0 rows of part `part` (and the
// pyramid levels they fill alone), reading only those rows and their halo; can be re-run.
// ingest_finish: checks that every part is there, builds the rest of the pyramid, writes the
// manifest and commits.
int ingest_plan(const IngestOptions& options, int parts, const ProgressFn& progress = {});
void ingest_part(const IngestOptions& options, int parts, int part, const ProgressFn& progress = {});
IngestResult ingest_finish(const IngestOptions& options, int parts, const ProgressFn& progress = {});

}  // namespace voxel
