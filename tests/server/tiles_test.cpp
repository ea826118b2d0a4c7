// Web maps on a real server: XYZ colour tiles, Terrain-RGB and TileJSON of a georeferenced
// dataset (300 x 200 cells of 30 m in UTM 33N near 60 N, 15.3 E). Heights decode to GET /point's
// within the bounds measured below; colour tiles match gdalwarp (gdal-bin) of the same source.
#include <gdal.h>
#include <gtest/gtest.h>
#include <ogr_srs_api.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "server_test_support.hpp"
#include "web_mercator.hpp"

namespace {

using nlohmann::json;
using voxel::server::lonlat_to_tile;
using voxel::server::mercator_to_lonlat;
using voxel::server::tile_box;

constexpr double kCell = 30, kLon = 15.3, kLat = 60.1;
constexpr int kW = 300, kH = 200;

struct Rgba {
  int w = 0, h = 0;
  std::vector<std::uint8_t> px;  // 4 bytes a pixel
  const std::uint8_t* at(int c, int r) const { return px.data() + (std::size_t(r) * w + c) * 4; }
};

// A 3- or 4-band 8-bit raster read by GDAL (alpha 255 when there is no fourth band).
Rgba read_rgba(const std::string& path) {
  Rgba out;
  GDALDatasetH ds = GDALOpen(path.c_str(), GA_ReadOnly);
  if (!ds) return out;
  out.w = GDALGetRasterXSize(ds);
  out.h = GDALGetRasterYSize(ds);
  const int bands = std::min(4, GDALGetRasterCount(ds));
  out.px.assign(std::size_t(out.w) * out.h * 4, 255);
  int list[4] = {1, 2, 3, 4};
  if (GDALDatasetRasterIO(ds, GF_Read, 0, 0, out.w, out.h, out.px.data(), out.w, out.h, GDT_Byte, bands, list, 4,
                          4 * out.w, 1) != CE_None)
    out.w = out.h = 0;
  GDALClose(ds);
  return out;
}

Rgba decode_rgba_png(const std::string& bytes) {
  static int n = 0;
  const std::string name = "/vsimem/tiles_test_" + std::to_string(n++) + ".png";
  VSIFCloseL(VSIFileFromMemBuffer(name.c_str(), reinterpret_cast<GByte*>(const_cast<char*>(bytes.data())),
                                  vsi_l_offset(bytes.size()), FALSE));
  Rgba out = read_rgba(name);
  VSIUnlink(name.c_str());
  return out;
}

class Tiles : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    GDALAllRegister();
    // The UTM 33N position of (kLon, kLat) by OGR, the dataset centred there.
    OGRSpatialReferenceH wgs = OSRNewSpatialReference(nullptr), utm = OSRNewSpatialReference(nullptr);
    OSRSetFromUserInput(wgs, "EPSG:4326");
    OSRSetFromUserInput(utm, "EPSG:32633");
    OSRSetAxisMappingStrategy(wgs, OAMS_TRADITIONAL_GIS_ORDER);
    OSRSetAxisMappingStrategy(utm, OAMS_TRADITIONAL_GIS_ORDER);
    OGRCoordinateTransformationH t = OCTNewCoordinateTransformation(wgs, utm);
    double e = kLon, n = kLat;
    OCTTransform(t, 1, &e, &n, nullptr);
    OCTDestroyCoordinateTransformation(t);
    OSRDestroySpatialReference(wgs);
    OSRDestroySpatialReference(utm);
    dir_ = new voxel::test::TempDir();
    std::filesystem::create_directories(*dir_ / "datasets");
    voxel::test::write_generated_dataset(*dir_ / "datasets/utm",
                                         voxel::test::utm33_dataset(kCell, e - kW / 2 * kCell, n + kH / 2 * kCell));
    voxel::test::write_generated_dataset(*dir_ / "datasets/plain");
    server_ = new voxel::test::LiveServer(voxel::test::test_config(*dir_ / "datasets"));
  }
  static void TearDownTestSuite() {
    delete server_;
    delete dir_;
  }
  static std::string dataset_dir() { return *dir_ / "datasets/utm"; }
  static voxel::test::TempDir* dir_;
  static voxel::test::LiveServer* server_;
};

voxel::test::TempDir* Tiles::dir_ = nullptr;
voxel::test::LiveServer* Tiles::server_ = nullptr;

// The tile holding the dataset's centre at zoom z.
std::string centre_tile(int z) {
  const auto t = lonlat_to_tile(kLon, kLat, z);
  return std::to_string(z) + "/" + std::to_string(int(t[0])) + "/" + std::to_string(int(t[1]));
}

TEST_F(Tiles, TileJsonHasBoundsZoomsAndAbsoluteTileUrls) {
  auto c = server_->client();
  auto res = c.Get("/v1/datasets/utm/tilejson.json");
  ASSERT_TRUE(res);
  ASSERT_EQ(res->status, 200) << res->body;
  EXPECT_EQ(res->get_header_value("Content-Type"), "application/json");
  const json j = voxel::test::parse_json(res->body);
  EXPECT_EQ(j["tilejson"], "3.0.0");
  // 30 m cells at 60.1 N: zoom 12 pixels are 19.1 m (every cell shown), zoom 11 holds the 9 km map.
  EXPECT_EQ(j["maxzoom"], 12);
  EXPECT_EQ(j["minzoom"], 11);
  const std::string url = j["tiles"][0];
  EXPECT_EQ(url, "http://127.0.0.1:" + std::to_string(server_->port()) + "/v1/datasets/utm/tiles/{z}/{x}/{y}.png");
  const json b = j["bounds"];
  EXPECT_LT(b[0].get<double>(), kLon);
  EXPECT_GT(b[2].get<double>(), kLon);
  EXPECT_LT(b[1].get<double>(), kLat);
  EXPECT_GT(b[3].get<double>(), kLat);
  // 9 km wide at 60 N is 0.16 degrees of longitude; 6 km is 0.054 degrees of latitude.
  EXPECT_NEAR(b[2].get<double>() - b[0].get<double>(), 9000 / (111320 * std::cos(kLat * M_PI / 180)), 0.01);
  EXPECT_NEAR(b[3].get<double>() - b[1].get<double>(), 6000 / 111400.0, 0.003);
  EXPECT_FALSE(j.contains("encoding"));

  auto dem = c.Get("/v1/datasets/utm/tilejson.json?layer=terrain-rgb");
  ASSERT_TRUE(dem);
  ASSERT_EQ(dem->status, 200) << dem->body;
  const json d = voxel::test::parse_json(dem->body);
  EXPECT_EQ(d["encoding"], "mapbox");
  EXPECT_NE(d["tiles"][0].get<std::string>().find("/v1/datasets/utm/terrain-rgb/{z}/{x}/{y}.png"), std::string::npos);
}

TEST_F(Tiles, TileIsA256PixelPngWithEtagAnd304) {
  auto c = server_->client();
  const std::string path = "/v1/datasets/utm/tiles/" + centre_tile(12) + ".png";
  auto res = c.Get(path.c_str());
  ASSERT_TRUE(res);
  ASSERT_EQ(res->status, 200) << res->body;
  EXPECT_EQ(res->get_header_value("Content-Type"), "image/png");
  EXPECT_NE(res->get_header_value("Cache-Control").find("max-age="), std::string::npos);
  const Rgba img = decode_rgba_png(res->body);
  EXPECT_EQ(img.w, 256);
  EXPECT_EQ(img.h, 256);
  const std::string etag = res->get_header_value("ETag");
  ASSERT_FALSE(etag.empty());
  auto again = c.Get(path.c_str(), {{"If-None-Match", etag}});
  ASSERT_TRUE(again);
  EXPECT_EQ(again->status, 304);
  EXPECT_TRUE(again->body.empty());
  auto dem = c.Get(("/v1/datasets/utm/terrain-rgb/" + centre_tile(12) + ".png").c_str());
  ASSERT_TRUE(dem);
  ASSERT_EQ(dem->status, 200) << dem->body;
  EXPECT_EQ(dem->get_header_value("Content-Type"), "image/png");
  EXPECT_NE(dem->get_header_value("ETag"), etag);  // another layer, another tag
}

TEST_F(Tiles, BadCoordinatesAre400NamingTheParameterAndOutsideIs404) {
  auto c = server_->client();
  auto param_of = [&](const std::string& path, int status) {
    auto res = c.Get(path.c_str());
    EXPECT_TRUE(res) << path;
    if (!res) return std::string();
    EXPECT_EQ(res->status, status) << path << ": " << res->body;
    const json j = voxel::test::parse_json(res->body);
    return j["error"]["param"].is_string() ? j["error"]["param"].get<std::string>() : std::string();
  };
  EXPECT_EQ(param_of("/v1/datasets/utm/tiles/13/0/0.png", 400), "z");  // past maxzoom 12
  EXPECT_EQ(param_of("/v1/datasets/utm/tiles/-1/0/0.png", 400), "z");
  EXPECT_EQ(param_of("/v1/datasets/utm/tiles/2/4/0.png", 400), "x");  // x in [0, 4)
  EXPECT_EQ(param_of("/v1/datasets/utm/terrain-rgb/2/0/abc.png", 400), "y");
  EXPECT_EQ(param_of("/v1/datasets/utm/tiles/12/0/0.png", 404), "");       // far outside the bounds
  EXPECT_EQ(param_of("/v1/datasets/plain/tiles/0/0/0.png", 404), "name");  // no georeference
  EXPECT_EQ(param_of("/v1/datasets/plain/tilejson.json", 404), "name");
  EXPECT_EQ(param_of("/v1/datasets/nope/tilejson.json", 404), "name");
  EXPECT_EQ(param_of("/v1/datasets/utm/tilejson.json?layer=dem", 400), "layer");
  EXPECT_EQ(param_of("/v1/datasets/utm/tiles/12/0/0.png?size=3", 400), "size");
}

struct HeightErrors {
  double max = 0;
  int compared = 0;
};

// Terrain-RGB of tile z at the dataset's centre against GET /point at pixel centres (every 8th
// pixel, away from the map's outer cell where /point clamps and GDAL renormalises).
HeightErrors terrain_rgb_errors(voxel::test::LiveServer& server, int z, int* level) {
  auto c = server.client();
  const auto t = lonlat_to_tile(kLon, kLat, z);
  const int tx = int(t[0]), ty = int(t[1]);
  auto res = c.Get(("/v1/datasets/utm/terrain-rgb/" + std::to_string(z) + "/" + std::to_string(tx) + "/" +
                    std::to_string(ty) + ".png")
                       .c_str());
  HeightErrors e;
  EXPECT_TRUE(res);
  if (!res) return e;
  EXPECT_EQ(res->status, 200) << res->body;
  *level = std::stoi(res->get_header_value("X-Voxel-Level"));
  const Rgba img = decode_rgba_png(res->body);
  EXPECT_EQ(img.w, 256);
  const auto box = tile_box(z, tx, ty);
  const double px = (box.east - box.west) / 256;
  for (int r = 4; r < 256; r += 8)
    for (int col = 4; col < 256; col += 8) {
      const std::uint8_t* p = img.at(col, r);
      const auto ll = mercator_to_lonlat(box.west + (col + 0.5) * px, box.north - (r + 0.5) * px);
      char q[160];
      std::snprintf(q, sizeof q, "/v1/datasets/utm/point?lat=%.12f&lon=%.12f", ll[1], ll[0]);
      auto pt = c.Get(q);
      if (!pt || pt->status != 200) {
        EXPECT_EQ(p[3], 0) << "a pixel off the data is transparent: " << col << ", " << r;
        continue;
      }
      const json j = voxel::test::parse_json(pt->body);
      const double x = j["x"], y = j["y"];
      if (x < 1 || y < 1 || x > kW - 1 || y > kH - 1) continue;
      EXPECT_EQ(p[3], 255) << col << ", " << r;
      const double decoded = -10000 + (p[0] * 65536.0 + p[1] * 256.0 + p[2]) * 0.1;
      e.max = std::max(e.max, std::abs(decoded - j["height_m"].get<double>()));
      ++e.compared;
    }
  return e;
}

TEST_F(Tiles, TerrainRgbDecodesToTheDatasetHeights) {
  int level = -1;
  // Zoom 12 reads level 0: GDAL's bilinear and /point's are the same interpolation of the same
  // samples, so what is left is Terrain-RGB's 0.1 m step (0.05 m) and float32 metres. Measured
  // 0.0500 m; bound 0.05 + 0.001.
  const HeightErrors fine = terrain_rgb_errors(*server_, 12, &level);
  EXPECT_EQ(level, 0);
  EXPECT_GT(fine.compared, 200);
  EXPECT_LE(fine.max, 0.051);
  // Zoom 10 (2.6 cells a pixel) reads level 1 (1.3 samples a pixel). Reducing, GDAL's warper
  // widens its bilinear kernel by that ratio, so a pixel is a weighted mean over ~2.6 cells of the
  // hills (curvature up to 0.26 m a cell squared) rather than the point value /point gives.
  // Measured 0.371 m; bound 0.45.
  const HeightErrors coarse = terrain_rgb_errors(*server_, 10, &level);
  EXPECT_EQ(level, 1);
  EXPECT_GT(coarse.compared, 10);
  EXPECT_LE(coarse.max, 0.45);
  std::printf(
      "terrain-rgb vs /point: zoom 12 (level 0) max %.4f m over %d pixels; zoom 10 (level 1) max %.4f m "
      "over %d\n",
      fine.max, fine.compared, coarse.max, coarse.compared);
}

// The colour tile against gdalwarp (gdal-bin) of level 0's colour as a GeoTIFF with the dataset's
// CRS and geotransform, to the same box and size, bilinear, exact transformer.
TEST_F(Tiles, ColourTileMatchesGdalwarpOfTheSameSource) {
  if (std::system("command -v gdalwarp >/dev/null 2>&1") != 0) GTEST_SKIP() << "gdalwarp (gdal-bin) is missing";
  const voxel::Manifest m = voxel::read_manifest(dataset_dir());
  const std::string src = *dir_ / "level0_color.tif", out = *dir_ / "warped.tif";
  {
    GDALDatasetH ds = GDALCreate(GDALGetDriverByName("GTiff"), src.c_str(), m.width, m.height, 3, GDT_Byte, nullptr);
    ASSERT_NE(ds, nullptr);
    double gt[6];
    for (int k = 0; k < 6; ++k) gt[k] = m.extra["geotransform"][k].get<double>();
    GDALSetGeoTransform(ds, gt);
    OGRSpatialReferenceH srs = OSRNewSpatialReference(nullptr);
    OSRSetFromUserInput(srs, "EPSG:32633");
    GDALSetSpatialRef(ds, srs);
    OSRDestroySpatialReference(srs);
    for (int ty = 0; ty * m.tile_size < m.height; ++ty)
      for (int tx = 0; tx * m.tile_size < m.width; ++tx) {
        const Rgba t = read_rgba(voxel::tile_path(dataset_dir(), 0, tx, ty, true));
        ASSERT_GT(t.w, 0);
        int list[3] = {1, 2, 3};
        ASSERT_EQ(
            GDALDatasetRasterIO(ds, GF_Write, tx * m.tile_size, ty * m.tile_size, t.w, t.h,
                                const_cast<std::uint8_t*>(t.px.data()), t.w, t.h, GDT_Byte, 3, list, 4, 4 * t.w, 1),
            CE_None);
      }
    GDALClose(ds);
  }
  const auto t = lonlat_to_tile(kLon, kLat, 12);
  const auto box = tile_box(12, int(t[0]), int(t[1]));
  char cmd[1024];
  std::snprintf(cmd, sizeof cmd,
                "gdalwarp -q -overwrite -t_srs EPSG:3857 -te %.10f %.10f %.10f %.10f -ts 256 256 -r bilinear -et 0 "
                "-dstalpha '%s' '%s'",
                box.west, box.south, box.east, box.north, src.c_str(), out.c_str());
  ASSERT_EQ(std::system(cmd), 0) << cmd;
  const Rgba want = read_rgba(out);
  auto res = server_->client().Get(("/v1/datasets/utm/tiles/" + centre_tile(12) + ".png").c_str());
  ASSERT_TRUE(res);
  ASSERT_EQ(res->status, 200) << res->body;
  const Rgba got = decode_rgba_png(res->body);
  ASSERT_EQ(want.w, 256);
  ASSERT_EQ(got.w, 256);
  int max_diff = 0, compared = 0, alpha_disagree = 0;
  for (int r = 0; r < 256; ++r)
    for (int col = 0; col < 256; ++col) {
      const std::uint8_t *a = got.at(col, r), *b = want.at(col, r);
      if ((a[3] == 0) != (b[3] == 0)) ++alpha_disagree;
      if (a[3] != 255 || b[3] != 255) continue;
      for (int ch = 0; ch < 3; ++ch) max_diff = std::max(max_diff, std::abs(int(a[ch]) - int(b[ch])));
      ++compared;
    }
  std::printf("colour tile vs gdalwarp: %d opaque pixels, max channel difference %d, %d differ in coverage\n", compared,
              max_diff, alpha_disagree);
  EXPECT_GT(compared, 10000);
  // Measured 0: the same warper, kernel and transformer over the same samples; 1 admits rounding.
  EXPECT_LE(max_diff, 1);
  EXPECT_LE(alpha_disagree, 256);  // the data's edge only (one pixel row or column of the tile)
}

}  // namespace
