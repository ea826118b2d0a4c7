// XYZ tiles warped from a dataset's pyramid by GDAL (see tile_warp.hpp). The source is a MEM
// dataset over the window of level k that the tile needs, with the manifest's CRS and the
// geotransform of level k (level-0 geotransform with its cell terms scaled by 2^k, origin moved to
// the window); the target a MEM dataset of 256 x 256 pixels in EPSG:3857 with the tile's box.
#include "tile_warp.hpp"

#include <cpl_conv.h>
#include <cpl_string.h>
#include <gdal.h>
#include <gdalwarper.h>
#include <ogr_srs_api.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <memory>
#include <mutex>
#include <string>

#include "voxel/core/error.hpp"

namespace voxel::server {
namespace {

struct DatasetCloser {
  void operator()(GDALDatasetH ds) const {
    if (ds) GDALClose(ds);
  }
};
using DatasetPtr = std::unique_ptr<std::remove_pointer_t<GDALDatasetH>, DatasetCloser>;

struct SrsCloser {
  void operator()(OGRSpatialReferenceH s) const {
    if (s) OSRDestroySpatialReference(s);
  }
};
using SrsPtr = std::unique_ptr<std::remove_pointer_t<OGRSpatialReferenceH>, SrsCloser>;

struct TransformCloser {
  void operator()(OGRCoordinateTransformationH t) const {
    if (t) OCTDestroyCoordinateTransformation(t);
  }
};

[[noreturn]] void gdal_failed(const std::string& what) {
  const char* msg = CPLGetLastErrorMsg();
  throw Error("tiles", what + (msg && *msg ? std::string(" (GDAL: ") + msg + ")" : std::string()));
}

SrsPtr srs_from(const std::string& text) {
  SrsPtr srs(OSRNewSpatialReference(nullptr));
  if (OSRSetFromUserInput(srs.get(), text.c_str()) != OGRERR_NONE) throw Error("manifest.crs", "cannot be parsed");
  OSRSetAxisMappingStrategy(srs.get(), OAMS_TRADITIONAL_GIS_ORDER);
  return srs;
}

std::string wkt_of(OGRSpatialReferenceH srs) {
  char* text = nullptr;
  OSRExportToWkt(srs, &text);
  std::string out = text ? text : "";
  CPLFree(text);
  return out;
}

// The dataset's level-0 geotransform (GDAL order) from the manifest; GeoRef::from_manifest has
// already checked its shape when the entry has a georef.
std::array<double, 6> geotransform_of(const Manifest& m) {
  std::array<double, 6> gt{};
  for (int k = 0; k < 6; ++k) gt[k] = m.extra["geotransform"][k].get<double>();
  return gt;
}

DatasetPtr mem_dataset(int w, int h, int bands, GDALDataType type, const std::array<double, 6>& gt,
                       const std::string& wkt) {
  GDALDriverH mem = GDALGetDriverByName("MEM");
  if (!mem) gdal_failed("GDAL's MEM driver is not registered");
  DatasetPtr ds(GDALCreate(mem, "", w, h, bands, type, nullptr));
  if (!ds) gdal_failed("cannot create a " + std::to_string(w) + " x " + std::to_string(h) + " MEM dataset");
  GDALSetGeoTransform(ds.get(), const_cast<double*>(gt.data()));
  GDALSetProjection(ds.get(), wkt.c_str());
  return ds;
}

// Level-0 cell box [x0, x1] x [y0, y1] of a mercator box: its outline (17 points a side) through
// the dataset's CRS and the inverse geotransform. False when no point transforms.
bool cells_of(const MercatorBox& box, OGRSpatialReferenceH dataset_srs, const std::array<double, 6>& gt,
              std::array<double, 4>& cells) {
  SrsPtr mercator = srs_from("EPSG:3857");
  std::unique_ptr<std::remove_pointer_t<OGRCoordinateTransformationH>, TransformCloser> to_dataset(
      OCTNewCoordinateTransformation(mercator.get(), dataset_srs));
  if (!to_dataset) gdal_failed("no transformation from EPSG:3857 to the dataset's CRS");
  std::array<double, 6> inv{};
  if (!GDALInvGeoTransform(const_cast<double*>(gt.data()), inv.data()))
    throw Error("manifest.geotransform", "is singular");
  constexpr int kSteps = 16;
  std::vector<double> xs, ys;
  for (int i = 0; i <= kSteps; ++i) {
    const double t = double(i) / kSteps;
    const double mx = box.west + t * (box.east - box.west), my = box.south + t * (box.north - box.south);
    for (const auto& [px, py] :
         {std::pair{mx, box.south}, std::pair{mx, box.north}, std::pair{box.west, my}, std::pair{box.east, my}}) {
      xs.push_back(px);
      ys.push_back(py);
    }
  }
  std::vector<int> ok(xs.size());
  OCTTransformEx(to_dataset.get(), int(xs.size()), xs.data(), ys.data(), nullptr, ok.data());
  cells = {1e300, 1e300, -1e300, -1e300};
  bool any = false;
  for (std::size_t i = 0; i < xs.size(); ++i) {
    if (!ok[i] || !std::isfinite(xs[i]) || !std::isfinite(ys[i])) continue;
    const double cx = inv[0] + inv[1] * xs[i] + inv[2] * ys[i], cy = inv[3] + inv[4] * xs[i] + inv[5] * ys[i];
    cells = {std::min(cells[0], cx), std::min(cells[1], cy), std::max(cells[2], cx), std::max(cells[3], cy)};
    any = true;
  }
  return any;
}

// Copies samples [x0, x0 + w) x [y0, y0 + h) of level k into the source bands, tile by tile.
void fill_source(const Terrain& terrain, int k, int x0, int y0, int w, int h, TileLayer layer, GDALDatasetH src) {
  const TerrainInfo& info = terrain.info();
  const int ts = info.tile_size;
  std::vector<std::uint8_t> rgba;
  std::vector<float> metres;
  if (layer == TileLayer::color)
    rgba.assign(std::size_t(w) * h * 4, 0);
  else
    metres.assign(std::size_t(w) * h, std::numeric_limits<float>::quiet_NaN());
  for (int ty = y0 / ts; ty <= (y0 + h - 1) / ts; ++ty)
    for (int tx = x0 / ts; tx <= (x0 + w - 1) / ts; ++tx) {
      const auto tile = terrain.tile(k, tx, ty);
      for (int j = 0; j < tile->h; ++j) {
        const int row = ty * ts + j - y0;
        if (row < 0 || row >= h) continue;
        for (int i = 0; i < tile->w; ++i) {
          const int col = tx * ts + i - x0;
          if (col < 0 || col >= w) continue;
          const std::size_t s = std::size_t(j) * tile->w + i, o = std::size_t(row) * w + col;
          const bool nodata = tile->code[s] == info.nodata_code;
          if (layer == TileLayer::color) {
            const Rgb c = tile->color[s];
            rgba[o * 4] = c.r;
            rgba[o * 4 + 1] = c.g;
            rgba[o * 4 + 2] = c.b;
            rgba[o * 4 + 3] = nodata ? 0 : 255;
          } else if (!nodata) {
            metres[o] = float(info.offset + info.scale * tile->code[s]);
          }
        }
      }
    }
  const CPLErr err =
      layer == TileLayer::color
          ? GDALDatasetRasterIO(src, GF_Write, 0, 0, w, h, rgba.data(), w, h, GDT_Byte, 4, nullptr, 4, 4 * w, 1)
          : GDALDatasetRasterIO(src, GF_Write, 0, 0, w, h, metres.data(), w, h, GDT_Float32, 1, nullptr, 4, 4 * w, 0);
  if (err != CE_None) gdal_failed("cannot fill the source window");
}

void warp(GDALDatasetH src, GDALDatasetH dst, TileLayer layer) {
  void* transformer = GDALCreateGenImgProjTransformer2(src, dst, nullptr);  // exact: no approximation
  if (!transformer) gdal_failed("no transformation from the dataset to the tile");
  GDALWarpOptions* wo = GDALCreateWarpOptions();
  wo->hSrcDS = src;
  wo->hDstDS = dst;
  wo->eResampleAlg = GRA_Bilinear;
  wo->pfnTransformer = GDALGenImgProjTransform;
  wo->pTransformerArg = transformer;
  wo->dfWarpMemoryLimit = 64.0 * 1024 * 1024;
  const int bands = layer == TileLayer::color ? 3 : 1;
  wo->nBandCount = bands;
  wo->panSrcBands = static_cast<int*>(CPLMalloc(sizeof(int) * bands));
  wo->panDstBands = static_cast<int*>(CPLMalloc(sizeof(int) * bands));
  for (int b = 0; b < bands; ++b) wo->panSrcBands[b] = wo->panDstBands[b] = b + 1;
  if (layer == TileLayer::color) {
    wo->nSrcAlphaBand = 4;
    wo->nDstAlphaBand = 4;
  } else {
    wo->padfSrcNoDataReal = static_cast<double*>(CPLMalloc(sizeof(double)));
    wo->padfDstNoDataReal = static_cast<double*>(CPLMalloc(sizeof(double)));
    wo->padfSrcNoDataReal[0] = wo->padfDstNoDataReal[0] = std::numeric_limits<double>::quiet_NaN();
    wo->papszWarpOptions = CSLSetNameValue(wo->papszWarpOptions, "INIT_DEST", "NO_DATA");
  }
  GDALWarpOperationH op = GDALCreateWarpOperation(wo);
  const CPLErr err = op ? GDALChunkAndWarpImage(op, 0, 0, kTilePixels, kTilePixels) : CE_Failure;
  if (op) GDALDestroyWarpOperation(op);
  GDALDestroyGenImgProjTransformer(transformer);
  wo->pTransformerArg = nullptr;
  GDALDestroyWarpOptions(wo);
  if (err != CE_None) gdal_failed("the warp failed");
}

}  // namespace

std::optional<TilePixels> warp_tile(const DatasetEntry& d, const LonLatBox& bounds, TileLayer layer, int z, int x,
                                    int y) {
  static std::once_flag registered;
  std::call_once(registered, [] { GDALAllRegister(); });
  if (!d.georef || !d.manifest) throw Error("tiles", "dataset \"" + d.name + "\" has no georeference");
  const TerrainInfo& info = d.terrain->info();
  // The part of the tile over the data (the dataset's box with a sample's margin), in mercator.
  const MercatorBox tile = tile_box(z, x, y);
  const auto sw = lonlat_to_mercator(bounds.west, bounds.south), ne = lonlat_to_mercator(bounds.east, bounds.north);
  const double margin = std::max(ne[0] - sw[0], ne[1] - sw[1]) / std::max(info.width, info.height);
  const MercatorBox part{std::max(tile.west, sw[0] - margin), std::max(tile.south, sw[1] - margin),
                         std::min(tile.east, ne[0] + margin), std::min(tile.north, ne[1] + margin)};
  if (!(part.west < part.east && part.south < part.north)) return std::nullopt;

  const std::string crs_text = d.manifest->extra["crs"]["wkt"].get<std::string>();
  SrsPtr dataset_srs = srs_from(crs_text);
  const std::array<double, 6> gt0 = geotransform_of(*d.manifest);
  std::array<double, 4> cells{};
  if (!cells_of(part, dataset_srs.get(), gt0, cells)) return std::nullopt;
  // Level-0 cells per tile pixel over the part; the level with at most that many per sample.
  const double pixel = (tile.east - tile.west) / kTilePixels;
  const double per_pixel = std::max((cells[2] - cells[0]) / ((part.east - part.west) / pixel),
                                    (cells[3] - cells[1]) / ((part.north - part.south) / pixel));
  int k = std::clamp(int(std::floor(std::log2(std::max(per_pixel, 1.0)) + 1e-9)), 0, info.levels - 1);
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  for (;; ++k) {
    const double s = std::ldexp(1.0, k);
    // Two samples of margin: bilinear reads one beyond each side of its footprint.
    x0 = std::max(0, int(std::floor(cells[0] / s)) - 2);
    y0 = std::max(0, int(std::floor(cells[1] / s)) - 2);
    x1 = std::min(info.level_width(k), int(std::ceil(cells[2] / s)) + 2);
    y1 = std::min(info.level_height(k), int(std::ceil(cells[3] / s)) + 2);
    if ((x1 - x0 <= kMaxWindow && y1 - y0 <= kMaxWindow) || k == info.levels - 1) break;
  }
  if (x1 <= x0 || y1 <= y0) return std::nullopt;
  if (x1 - x0 > kMaxWindow || y1 - y0 > kMaxWindow)
    throw Error("tiles", "the tile needs more than " + std::to_string(kMaxWindow) + " samples a side");

  const int w = x1 - x0, h = y1 - y0;
  const double s = std::ldexp(1.0, k);
  const std::array<double, 6> gtk = {gt0[0] + gt0[1] * s * x0 + gt0[2] * s * y0, gt0[1] * s, gt0[2] * s,
                                     gt0[3] + gt0[4] * s * x0 + gt0[5] * s * y0, gt0[4] * s, gt0[5] * s};
  const bool color = layer == TileLayer::color;
  DatasetPtr src = mem_dataset(w, h, color ? 4 : 1, color ? GDT_Byte : GDT_Float32, gtk, wkt_of(dataset_srs.get()));
  fill_source(*d.terrain, k, x0, y0, w, h, layer, src.get());
  const double side = tile.east - tile.west;
  const std::array<double, 6> gt_tile = {tile.west, side / kTilePixels, 0, tile.north, 0, -side / kTilePixels};
  DatasetPtr dst = mem_dataset(kTilePixels, kTilePixels, color ? 4 : 1, color ? GDT_Byte : GDT_Float32, gt_tile,
                               wkt_of(srs_from("EPSG:3857").get()));
  if (!color) {
    GDALRasterBandH band = GDALGetRasterBand(dst.get(), 1);
    GDALSetRasterNoDataValue(band, std::numeric_limits<double>::quiet_NaN());
    GDALFillRaster(band, std::numeric_limits<double>::quiet_NaN(), 0);
  }
  warp(src.get(), dst.get(), layer);

  TilePixels out;
  out.level = k;
  const int n = kTilePixels;
  CPLErr err;
  if (color) {
    out.rgba.resize(std::size_t(n) * n * 4);
    err = GDALDatasetRasterIO(dst.get(), GF_Read, 0, 0, n, n, out.rgba.data(), n, n, GDT_Byte, 4, nullptr, 4, 4 * n, 1);
  } else {
    out.height_m.resize(std::size_t(n) * n);
    err = GDALDatasetRasterIO(dst.get(), GF_Read, 0, 0, n, n, out.height_m.data(), n, n, GDT_Float32, 1, nullptr, 4,
                              4 * n, 0);
  }
  if (err != CE_None) gdal_failed("cannot read the warped tile");
  return out;
}

std::vector<std::uint8_t> terrain_rgb(const std::vector<float>& height_m) {
  std::vector<std::uint8_t> out(height_m.size() * 4, 0);
  for (std::size_t i = 0; i < height_m.size(); ++i) {
    const float h = height_m[i];
    if (!std::isfinite(h)) continue;
    const auto code = std::uint32_t(std::clamp(std::llround((double(h) + 10000.0) * 10.0), 0LL, (1LL << 24) - 1));
    out[i * 4] = std::uint8_t(code >> 16);
    out[i * 4 + 1] = std::uint8_t(code >> 8);
    out[i * 4 + 2] = std::uint8_t(code);
    out[i * 4 + 3] = 255;
  }
  return out;
}

}  // namespace voxel::server
