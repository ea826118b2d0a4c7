#include "bench_ingest.hpp"

#include <gdal.h>
#include <gdal_utils.h>
#include <ogr_srs_api.h>

#include <chrono>
#include <cmath>
#include <memory>
#include <vector>

#include "voxel/core/error.hpp"
#include "voxel/ingest/ingest.hpp"
#include "voxel/render/dataset.hpp"

namespace voxel::bench {

namespace {

constexpr int kRenderW = 320, kRenderH = 180;  // the ingest trade's images (reference is slow)

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

struct Grid {
  int w = 0, h = 0;
  std::vector<double> v;
  double at(int i, int j) const { return v[std::size_t(j) * w + i]; }
};

Grid read_gdal(const std::string& path, double* nodata = nullptr) {
  GDALDatasetH ds = GDALOpen(path.c_str(), GA_ReadOnly);
  if (!ds) throw Error(path, "GDAL cannot open it");
  Grid g;
  g.w = GDALGetRasterXSize(ds);
  g.h = GDALGetRasterYSize(ds);
  g.v.resize(std::size_t(g.w) * g.h);
  GDALRasterBandH b = GDALGetRasterBand(ds, 1);
  int has = 0;
  const double nd = GDALGetRasterNoDataValue(b, &has);
  if (nodata) *nodata = has ? nd : NAN;
  const CPLErr err = GDALRasterIO(b, GF_Read, 0, 0, g.w, g.h, g.v.data(), g.w, g.h, GDT_Float64, 0, 0);
  GDALClose(ds);
  if (err != CE_None) throw Error(path, "GDAL cannot read band 1");
  return g;
}

// Level 0 of a dataset: heights in metres, or colour channel 0 (grey shade datasets).
Grid read_level0(const Terrain& t, bool color) {
  const TerrainInfo& info = t.info();
  Grid g;
  g.w = info.width;
  g.h = info.height;
  g.v.resize(std::size_t(g.w) * g.h);
  for (int ty = 0; ty < info.tiles_y(0); ++ty)
    for (int tx = 0; tx < info.tiles_x(0); ++tx) {
      auto tile = t.tile(0, tx, ty);
      for (int r = 0; r < tile->h; ++r)
        for (int c = 0; c < tile->w; ++c) {
          const std::size_t k = std::size_t(r) * tile->w + c;
          g.v[std::size_t(ty * info.tile_size + r) * g.w + tx * info.tile_size + c] =
              color ? tile->color[k].r : info.offset + info.scale * tile->code[k];
        }
    }
  return g;
}

struct Diff {
  double mean = 0, rms = 0, max = 0;
  std::int64_t n = 0;
  nlohmann::json json(const std::string& unit) const {
    return {{"mean_abs_" + unit, mean}, {"rms_" + unit, rms}, {"max_abs_" + unit, max}, {"samples", n}};
  }
};

// Over samples at least `border` from the edge where both are finite and not `nodata`.
Diff diff(const Grid& a, const Grid& b, int border, double nodata = NAN) {
  Diff d;
  double sum = 0, sq = 0;
  for (int j = border; j < a.h - border; ++j)
    for (int i = border; i < a.w - border; ++i) {
      const double x = a.at(i, j), y = b.at(i, j);
      if (!std::isfinite(x) || !std::isfinite(y) || x == nodata || y == nodata) continue;
      const double e = std::abs(x - y);
      sum += e;
      sq += e * e;
      d.max = std::max(d.max, e);
      ++d.n;
    }
  if (d.n) d.mean = sum / double(d.n), d.rms = std::sqrt(sq / double(d.n));
  return d;
}

// Reference and `high` images of the Longyearbyen views on the 16-bit dataset: what every
// ingest variant is measured against.
struct Baseline {
  std::vector<SceneView> views;
  std::vector<RenderOutput> reference, high;
};

RenderOptions depth_options() {
  RenderOptions o;
  o.want_depth = true;
  return o;
}

Camera sized(Camera c) {
  c.width = kRenderW;
  c.height = kRenderH;
  return c;
}

// Renders every view of `terrain` with `high` and compares with the baseline.
nlohmann::json image_effect(const std::shared_ptr<Terrain>& terrain, const Baseline& base) {
  nlohmann::json out = nlohmann::json::array();
  auto views = longyearbyen_views(terrain);
  for (std::size_t k = 0; k < views.size(); ++k) {
    // The baseline camera (same altitude in cells), not one re-derived from this dataset's ground.
    const Camera cam = sized(base.views[k].camera);
    RenderOutput img = render(*terrain, cam, {}, quality_preset("high"), depth_options());
    const ImageError vs_ref = compare(img, base.reference[k]), vs_high = compare(img, base.high[k]);
    out.push_back({{"view", base.views[k].id},
                   {"high_vs_reference16",
                    {{"mae", vs_ref.mae}, {"psnr", vs_ref.psnr}, {"depth_off_share", vs_ref.depth_off_share}}},
                   {"high_vs_high16",
                    {{"mae", vs_high.mae}, {"psnr", vs_high.psnr}, {"depth_off_share", vs_high.depth_off_share}}},
                   {"ms", img.stats.ms}});
  }
  return out;
}

IngestResult timed_ingest(IngestOptions o) {
  o.force = true;
  progress("ingest trade: ingest " + o.dem + " -> " + o.out);
  return ingest(o);
}

nlohmann::json bits_trade(const Paths& paths, const SceneSet& scenes, const Grid& source, const Baseline& base) {
  nlohmann::json rows = nlohmann::json::array();
  for (int bits : {16, 8}) {
    IngestOptions o{.dem = scenes.longyearbyen_dem,
                    .out = (paths.out / "datasets" / ("ingest_bits" + std::to_string(bits))).string(),
                    .bits = bits};
    const IngestResult r = timed_ingest(o);
    auto terrain = open_dataset(o.out, std::make_shared<TileCache>());
    const Diff d = diff(read_level0(*terrain, false), source, 0);
    rows.push_back({{"bits", bits},
                    {"ingest_seconds", r.seconds},
                    {"scale_m", r.scale},
                    {"max_quantisation_error_m_reported", r.max_quantisation_error_m},
                    {"height_error", d.json("m")},
                    {"image", image_effect(terrain, base)}});
  }
  return rows;
}

// A warp with gdalwarp's engine; returns seconds. `args` are gdalwarp's command-line options.
double gdal_warp(GDALDatasetH src, const std::string& dest, std::vector<std::string> args) {
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  GDALWarpAppOptions* opts = GDALWarpAppOptionsNew(argv.data(), nullptr);
  const auto t0 = std::chrono::steady_clock::now();
  int usage_error = 0;
  GDALDatasetH out = GDALWarp(dest.c_str(), nullptr, 1, &src, opts, &usage_error);
  GDALWarpAppOptionsFree(opts);
  if (!out) throw Error(dest, "gdalwarp failed: " + std::string(CPLGetLastErrorMsg()));
  GDALClose(out);
  return seconds_since(t0);
}

nlohmann::json warp_trade(const Paths& paths, const SceneSet& scenes, const Grid& source, const Baseline& base) {
  GDALDatasetH src = GDALOpen(scenes.longyearbyen_dem.c_str(), GA_ReadOnly);
  if (!src) throw Error(scenes.longyearbyen_dem, "GDAL cannot open it");
  double gt[6];
  GDALGetGeoTransform(src, gt);
  const int w = GDALGetRasterXSize(src), h = GDALGetRasterYSize(src);
  const std::string te[4] = {std::to_string(gt[0]), std::to_string(gt[3] + h * gt[5]),
                             std::to_string(gt[0] + w * gt[1]), std::to_string(gt[3])};
  nlohmann::json rows = nlohmann::json::array();
  for (const std::string method : {"near", "bilinear", "cubic"}) {
    const std::string geo = "/vsimem/voxel_bench_geo_" + method + ".tif";
    const std::string back = (paths.out / "datasets" / ("warp_" + method + ".tif")).string();
    progress("ingest trade: warp round trip, " + method);
    double s = gdal_warp(src, geo, {"-t_srs", "EPSG:4326", "-r", method, "-dstnodata", "-9999", "-of", "GTiff"});
    GDALDatasetH g = GDALOpen(geo.c_str(), GA_ReadOnly);
    s += gdal_warp(g, back,
                   {"-t_srs", "EPSG:25833", "-te", te[0], te[1], te[2], te[3], "-ts", std::to_string(w),
                    std::to_string(h), "-r", method, "-dstnodata", "-9999", "-of", "GTiff", "-overwrite"});
    GDALClose(g);
    VSIUnlink(geo.c_str());
    const Grid round_trip = read_gdal(back);
    const Diff d = diff(round_trip, source, 4, -9999);
    IngestOptions o{.dem = back, .out = (paths.out / "datasets" / ("ingest_warp_" + method)).string()};
    const IngestResult r = timed_ingest(o);
    auto terrain = open_dataset(o.out, std::make_shared<TileCache>());
    rows.push_back({{"resampling", method == "near" ? "nearest" : method},
                    {"warp_seconds_both_ways", s},
                    {"ingest_seconds", r.seconds},
                    {"height_error_round_trip", d.json("m")},
                    {"image", image_effect(terrain, base)}});
  }
  GDALClose(src);
  return rows;
}

const char* gdaldem_alg(HillshadeAlgorithm a) {
  return a == HillshadeAlgorithm::zevenbergen_thorne ? "ZevenbergenThorne" : "Horn";
}
const char* alg_name(HillshadeAlgorithm a) {
  return a == HillshadeAlgorithm::horn                 ? "horn"
         : a == HillshadeAlgorithm::zevenbergen_thorne ? "zevenbergen_thorne"
                                                       : "multidirectional";
}

// gdaldem hillshade of `dem` with the ingest's defaults (azimuth 315, altitude 45, z 1); seconds.
double gdaldem(const std::string& dem, const std::string& dest, HillshadeAlgorithm a) {
  std::vector<std::string> args = {"-alg", gdaldem_alg(a), "-alt", "45", "-z", "1", "-compute_edges"};
  if (a == HillshadeAlgorithm::multidirectional)
    args.push_back("-multidirectional");  // gdaldem takes no azimuth with it
  else
    args.insert(args.end(), {"-az", "315"});
  std::vector<char*> argv;
  for (auto& s : args) argv.push_back(s.data());
  argv.push_back(nullptr);
  GDALDEMProcessingOptions* opts = GDALDEMProcessingOptionsNew(argv.data(), nullptr);
  GDALDatasetH src = GDALOpen(dem.c_str(), GA_ReadOnly);
  const auto t0 = std::chrono::steady_clock::now();
  int usage = 0;
  GDALDatasetH out = GDALDEMProcessing(dest.c_str(), src, "hillshade", nullptr, opts, &usage);
  const double s = seconds_since(t0);
  GDALDEMProcessingOptionsFree(opts);
  GDALClose(src);
  if (!out) throw Error(dest, "gdaldem hillshade failed: " + std::string(CPLGetLastErrorMsg()));
  GDALClose(out);
  return s;
}

// A smooth Gaussian hill (800 m high, sigma 400 m: slopes up to 1.2) on a 30 m UTM grid, and its
// exact shade: the kernels' truncation error shows where curvature is high.
constexpr int kHillSide = 128;  // 3.8 km: the hill fills the grid
constexpr double kHillCell = 30, kHillX0 = 500000, kHillY0 = 8700000;
double hill_z(double e, double n, double* dzde = nullptr, double* dzdn = nullptr) {
  const double ce = kHillX0 + kHillSide * kHillCell / 2, cn = kHillY0 - kHillSide * kHillCell / 2, s = 400;
  const double z = 800 * std::exp(-((e - ce) * (e - ce) + (n - cn) * (n - cn)) / (2 * s * s));
  if (dzde) *dzde = -z * (e - ce) / (s * s);
  if (dzdn) *dzdn = -z * (n - cn) / (s * s);
  return z;
}
double exact_shade(double dzde, double dzdn) {  // gdaldem's scale: 1 + 254 cos(angle to the sun)
  const double d = M_PI / 180, az = 315 * d, alt = 45 * d;
  const double nx = -dzde, ny = -dzdn, nz = 1, n = std::sqrt(nx * nx + ny * ny + 1);
  const double c = (nx * std::sin(az) * std::cos(alt) + ny * std::cos(az) * std::cos(alt) + nz * std::sin(alt)) / n;
  return c <= 0 ? 1.0 : 1.0 + 254.0 * c;
}

std::string write_hill(const Paths& paths) {
  const std::string path = (paths.out / "datasets" / "gaussian_hill.tif").string();
  GDALDatasetH ds =
      GDALCreate(GDALGetDriverByName("GTiff"), path.c_str(), kHillSide, kHillSide, 1, GDT_Float32, nullptr);
  if (!ds) throw Error(path, "GDAL cannot create it");
  double gt[6] = {kHillX0, kHillCell, 0, kHillY0, 0, -kHillCell};
  GDALSetGeoTransform(ds, gt);
  OGRSpatialReferenceH srs = OSRNewSpatialReference(nullptr);
  OSRImportFromEPSG(srs, 32633);
  GDALSetSpatialRef(ds, srs);
  OSRDestroySpatialReference(srs);
  std::vector<float> row(kHillSide);
  for (int j = 0; j < kHillSide; ++j) {
    for (int i = 0; i < kHillSide; ++i)
      row[i] = float(hill_z(kHillX0 + (i + 0.5) * kHillCell, kHillY0 - (j + 0.5) * kHillCell));
    if (GDALRasterIO(GDALGetRasterBand(ds, 1), GF_Write, 0, j, kHillSide, 1, row.data(), kHillSide, 1, GDT_Float32, 0,
                     0) != CE_None)
      throw Error(path, "GDAL write failed");
  }
  GDALClose(ds);
  return path;
}

nlohmann::json hillshade_trade(const Paths& paths, const SceneSet& scenes) {
  const std::string hill = write_hill(paths);
  Grid exact;
  exact.w = exact.h = kHillSide;
  for (int j = 0; j < kHillSide; ++j)
    for (int i = 0; i < kHillSide; ++i) {
      double de, dn;
      hill_z(kHillX0 + (i + 0.5) * kHillCell, kHillY0 - (j + 0.5) * kHillCell, &de, &dn);
      exact.v.push_back(exact_shade(de, dn));
    }
  nlohmann::json rows = nlohmann::json::array();
  for (HillshadeAlgorithm a :
       {HillshadeAlgorithm::horn, HillshadeAlgorithm::zevenbergen_thorne, HillshadeAlgorithm::multidirectional}) {
    nlohmann::json row = {{"algorithm", alg_name(a)}};
    // Real DEM: the ingest's shade against gdaldem's (same algorithm), interior samples.
    IngestOptions o{.dem = scenes.longyearbyen_dem,
                    .out = (paths.out / "datasets" / (std::string("ingest_shade_") + alg_name(a))).string(),
                    .hillshade = a,
                    .color = ColorMode::shade};
    const IngestResult r = timed_ingest(o);
    const std::string gd = "/vsimem/voxel_bench_shade.tif";
    row["gdaldem_seconds"] = gdaldem(scenes.longyearbyen_dem, gd, a);
    const Grid ours = read_level0(*open_dataset(o.out, std::make_shared<TileCache>()), true);
    row["ingest_seconds"] = r.seconds;
    row["vs_gdaldem_longyearbyen"] = diff(ours, read_gdal(gd), 1).json("grey");
    VSIUnlink(gd.c_str());
    // Synthetic hill: against the exact single-sun shade (multidirectional has no single sun).
    o.dem = hill;
    o.out = (paths.out / "datasets" / (std::string("ingest_hill_") + alg_name(a))).string();
    const IngestResult rh = timed_ingest(o);
    if (a != HillshadeAlgorithm::multidirectional) {
      const Grid hill_shade = read_level0(*open_dataset(o.out, std::make_shared<TileCache>()), true);
      row["vs_exact_gaussian_hill"] = diff(hill_shade, exact, 1).json("grey");
    } else {
      row["vs_exact_gaussian_hill"] = nullptr;
    }
    row["ingest_seconds_hill"] = rh.seconds;
    rows.push_back(row);
  }
  return rows;
}

}  // namespace

nlohmann::json run_ingest_trade(const Paths& paths, const SceneSet& scenes) {
  if (scenes.longyearbyen_dem.empty()) return {{"skipped", "data/longyearbyen_DEM_1995.tif is absent"}};
  GDALAllRegister();
  fs::create_directories(paths.out / "datasets");
  const Grid source = read_gdal(scenes.longyearbyen_dem);
  Baseline base;
  base.views = longyearbyen_views(open_dataset(scenes.longyearbyen_dataset, std::make_shared<TileCache>()));
  for (const auto& v : base.views) {
    progress("ingest trade: reference of " + v.title + " at " + std::to_string(kRenderW) + "x" +
             std::to_string(kRenderH));
    base.reference.push_back(render(*v.terrain, sized(v.camera), {}, quality_preset("reference"), depth_options()));
    base.high.push_back(render(*v.terrain, sized(v.camera), {}, quality_preset("high"), depth_options()));
  }
  nlohmann::json out = {{"dem", scenes.longyearbyen_dem},
                        {"image_size", {kRenderW, kRenderH}},
                        {"image_quality", "high"},
                        {"baseline", "16-bit dataset ingested without warping (reference and high)"}};
  out["bits"] = bits_trade(paths, scenes, source, base);
  out["warp"] = warp_trade(paths, scenes, source, base);
  out["hillshade"] = hillshade_trade(paths, scenes);
  out["notes"] = {
      "voxel ingest warps only with bilinear resampling (no option): the resampling rows use gdalwarp's "
      "engine for a round trip UTM 33N -> WGS 84 -> the original grid, then ingest the result unwarped",
      "hillshade time is the whole ingest's time (the shade is one pass of it); gdaldem's time is the "
      "shade alone"};
  return out;
}

}  // namespace voxel::bench
