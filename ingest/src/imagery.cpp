#include "imagery.hpp"

#include <gdal_utils.h>

#include "gdal_util.hpp"
#include "voxel/core/error.hpp"

namespace voxel::ingest_detail {

namespace {

std::vector<char*> argv_of(std::vector<std::string>& args) {
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  return argv;
}

// A virtual 8-bit RGB(A) view of one imagery file: its plan's bands, stretched.
DatasetPtr rgb_view(GDALDatasetH src, const std::string& path, const BandPlan& plan) {
  std::vector<std::string> args = {"-of", "VRT", "-ot", "Byte"};
  if (plan.palette) {
    args.insert(args.end(), {"-expand", "rgba"});
  } else {
    for (int b : plan.colour) args.insert(args.end(), {"-b", std::to_string(b)});
    if (plan.alpha) args.insert(args.end(), {"-b", std::to_string(plan.alpha)});
  }
  if (plan.stretch.kind != Stretch::Kind::none) {
    // A nodata value survives the VRT as that value: stretched pixels go to [1, 255] and nodata
    // to 0, so that no valid pixel is read as nodata by the warper.
    bool nodata = false;
    for (int b : plan.colour) {
      int has = 0;
      GDALGetRasterNoDataValue(GDALGetRasterBand(src, b), &has);
      nodata = nodata || has;
    }
    const std::string out_low = nodata ? "1" : "0";
    for (int i = 0; i < 3; ++i)
      args.insert(args.end(), {"-scale_" + std::to_string(i + 1), std::to_string(plan.range[std::size_t(i)][0]),
                               std::to_string(plan.range[std::size_t(i)][1]), out_low, "255"});
    if (nodata) args.insert(args.end(), {"-a_nodata", "0"});
  }
  auto argv = argv_of(args);
  GDALTranslateOptions* opts = GDALTranslateOptionsNew(argv.data(), nullptr);
  int usage_error = 0;
  DatasetPtr view(GDALTranslate("", src, opts, &usage_error));
  GDALTranslateOptionsFree(opts);
  if (!view) throw Error(path, "cannot select RGB bands" + last_gdal_error());
  return view;
}

// One whole band read or written as bytes; throws naming `subject` on failure.
void band_io(GDALDatasetH ds, int b, GDALRWFlag flag, std::vector<std::uint8_t>& buf, int w, int h,
             const std::string& subject) {
  if (GDALRasterIO(GDALGetRasterBand(ds, b), flag, 0, 0, w, h, buf.data(), w, h, GDT_Byte, 0, 0) != CE_None)
    throw Error(subject, "cannot read or write warped imagery" + last_gdal_error());
}

}  // namespace

namespace {

// Warps every file onto `grid` (composited, later files on top); with `require_overlap`, a file
// that covers nothing is an error.
Imagery warp_onto(const std::vector<std::string>& paths, const Grid& grid, bool require_overlap,
                  const ImageryOptions& options) {
  if (grid.wkt.empty()) throw Error("--imagery", "needs a georeferenced DEM (the DEM has no CRS)");
  ensure_gdal();
  const int w = grid.width, h = grid.height;
  DatasetPtr dst(GDALCreate(GDALGetDriverByName("MEM"), "", w, h, 4, GDT_Byte, nullptr));
  if (!dst) throw Error("--imagery", "cannot allocate the imagery grid" + last_gdal_error());
  GDALSetGeoTransform(dst.get(), const_cast<double*>(grid.gt.data()));
  GDALSetProjection(dst.get(), grid.wkt.c_str());
  GDALSetRasterColorInterpretation(GDALGetRasterBand(dst.get(), 4), GCI_AlphaBand);

  for (std::size_t k = 0; k < paths.size(); ++k) {
    const std::string& path = paths[k];
    DatasetPtr src = open_raster(path);
    double gt[6];
    if (GDALGetGeoTransform(src.get(), gt) != CE_None || GDALGetSpatialRef(src.get()) == nullptr)
      throw Error(path, "has no georeferencing (CRS and geotransform), so it cannot be placed on the DEM");
    const BandPlan plan =
        k < options.plans.size() ? options.plans[k] : plan_bands(src.get(), path, options.bands, options.stretch);
    DatasetPtr view = rgb_view(src.get(), path, plan);
    // Coverage of this file alone decides "does not overlap": warp into a scratch alpha first.
    DatasetPtr probe(GDALCreate(GDALGetDriverByName("MEM"), "", w, h, 4, GDT_Byte, nullptr));
    GDALSetGeoTransform(probe.get(), const_cast<double*>(grid.gt.data()));
    GDALSetProjection(probe.get(), grid.wkt.c_str());
    std::vector<std::string> args = {"-r", options.resampling, "-dstalpha", "-et", "0", "-wo", "SAMPLE_GRID=YES"};
    auto argv = argv_of(args);
    GDALWarpAppOptions* opts = GDALWarpAppOptionsNew(argv.data(), nullptr);
    GDALDatasetH srcs[] = {view.get()};
    int usage_error = 0;
    CPLErrorReset();
    GDALDatasetH res = GDALWarp(nullptr, probe.get(), 1, srcs, opts, &usage_error);
    GDALWarpAppOptionsFree(opts);
    if (!res) throw Error(path, "cannot be warped onto the DEM grid" + last_gdal_error());
    std::vector<std::uint8_t> a(std::size_t(w) * h);
    band_io(probe.get(), 4, GF_Read, a, w, h, path);
    bool any = false;
    for (auto v : a) any = any || v != 0;
    if (!any && !require_overlap) continue;
    if (!any) throw Error(path, "does not overlap the DEM " + std::string("(no imagery pixel falls on the DEM grid)"));
    // Composite over what earlier files painted ("later files win"), by alpha.
    std::vector<std::uint8_t> band(a.size()), prev(a.size());
    for (int b = 1; b <= 4; ++b) {
      band_io(probe.get(), b, GF_Read, band, w, h, path);
      band_io(dst.get(), b, GF_Read, prev, w, h, path);
      for (std::size_t k = 0; k < a.size(); ++k) {
        const int al = a[k];
        prev[k] = b == 4 ? std::uint8_t(std::max<int>(prev[k], al))
                         : std::uint8_t((band[k] * al + prev[k] * (255 - al) + 127) / 255);
      }
      band_io(dst.get(), b, GF_Write, prev, w, h, path);
    }
  }

  Imagery out;
  out.rgb = RgbRaster(w, h);
  out.alpha = Raster<std::uint8_t>(w, h);
  int bands[3] = {1, 2, 3};
  if (GDALDatasetRasterIO(dst.get(), GF_Read, 0, 0, w, h, out.rgb.rgb.data(), w, h, GDT_Byte, 3, bands, 3,
                          std::int64_t(3) * w, 1) != CE_None ||
      GDALRasterIO(GDALGetRasterBand(dst.get(), 4), GF_Read, 0, 0, w, h, out.alpha.v.data(), w, h, GDT_Byte, 0, 0) !=
          CE_None)
    throw Error("--imagery", "cannot read the warped imagery" + last_gdal_error());
  return out;
}

}  // namespace

Imagery warp_imagery(const std::vector<std::string>& paths, const Grid& grid, int y0, int y1,
                     const ImageryOptions& options) {
  Grid strip = grid;
  strip.height = y1 - y0;
  strip.gt[0] = grid.gt[0] + grid.gt[2] * y0;
  strip.gt[3] = grid.gt[3] + grid.gt[5] * y0;
  return warp_onto(paths, strip, false, options);
}

void check_imagery_overlap(const std::vector<std::string>& paths, const Grid& grid, const ImageryOptions& options) {
  const int f = std::max(1, (std::max(grid.width, grid.height) + 511) / 512);
  Grid coarse = grid;
  coarse.width = (grid.width + f - 1) / f;
  coarse.height = (grid.height + f - 1) / f;
  for (int k : {1, 2, 4, 5}) coarse.gt[k] *= f;
  for (std::size_t k = 0; k < paths.size(); ++k) {
    ImageryOptions one = options;
    one.plans.clear();
    if (k < options.plans.size()) one.plans = {options.plans[k]};
    warp_onto({paths[k]}, coarse, true, one);
  }
}

void plan_imagery(const std::vector<std::string>& paths, ImageryOptions& options) {
  ensure_gdal();
  options.plans.clear();
  for (const auto& path : paths) {
    DatasetPtr src = open_raster(path);
    options.plans.push_back(plan_bands(src.get(), path, options.bands, options.stretch));
  }
}

}  // namespace voxel::ingest_detail
