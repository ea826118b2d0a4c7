// Geographic requests: lat/lon through the dataset's CRS, the heading turned by the grid
// convergence, checked against GeographicLib's TransverseMercator near the east edge of UTM zone 33.
#include <gtest/gtest.h>
#include <GeographicLib/TransverseMercator.hpp>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "http_fixture.hpp"
#include "voxel/core/number_text.hpp"

using nlohmann::json;

namespace {

constexpr double kCell = 30;                // metres
constexpr double kLat = 60.0, kLon = 17.9;  // zone 33 spans 12..18 E: 2.9 degrees east of its meridian
constexpr double kCentralMeridian = 15;

struct Utm {
  double easting, northing, gamma, k;
};

Utm utm33(double lat, double lon) {
  const auto& tm = GeographicLib::TransverseMercator::UTM();
  Utm u{};
  tm.Forward(kCentralMeridian, lat, lon, u.easting, u.northing, u.gamma, u.k);
  u.easting += 500000;  // UTM false easting (north: no false northing)
  return u;
}

}  // namespace

class Geo : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new voxel::test::TempDir();
    Utm centre = utm33(kLat, kLon);
    // 300 x 200 cells of 30 m with the point of interest at cell (150, 100).
    origin_x_ = centre.easting - 150 * kCell;
    origin_y_ = centre.northing + 100 * kCell;
    std::filesystem::create_directories(*dir_ / "datasets");
    voxel::test::write_generated_dataset(*dir_ / "datasets/utm",
                                         voxel::test::utm33_dataset(kCell, origin_x_, origin_y_));
    server_ = new voxel::test::LiveServer(voxel::test::test_config(*dir_ / "datasets"));
  }
  static void TearDownTestSuite() {
    delete server_;
    delete dir_;
  }
  static voxel::test::TempDir* dir_;
  static voxel::test::LiveServer* server_;
  static double origin_x_, origin_y_;
};

voxel::test::TempDir* Geo::dir_ = nullptr;
voxel::test::LiveServer* Geo::server_ = nullptr;
double Geo::origin_x_ = 0, Geo::origin_y_ = 0;

TEST_F(Geo, PositionAndConvergenceMatchGeographicLib) {
  auto c = server_->client();
  for (double dlat : {-0.01, 0.0, 0.012})
    for (double dlon : {-0.02, 0.0, 0.025}) {
      const double lat = kLat + dlat, lon = kLon + dlon, heading = 30;
      std::string q = "/v1/render?dataset=utm&lat=" + std::to_string(lat) + "&lon=" + std::to_string(lon) +
                      "&alt=500&heading=30&width=32&height=24&quality=fast";
      auto res = c.Get(q.c_str());
      ASSERT_TRUE(res);
      ASSERT_EQ(res->status, 200) << res->body;
      json cam = voxel::test::parse_json(res->get_header_value("X-Voxel-Camera"));
      // std::to_string rounds to 6 decimals: use the values actually sent.
      Utm u = utm33(std::stod(std::to_string(lat)), std::stod(std::to_string(lon)));
      EXPECT_GT(u.gamma, 2.0) << "the test point must be far from the central meridian";
      EXPECT_NEAR(cam["x"].get<double>(), (u.easting - origin_x_) / kCell, 1e-4) << q;
      EXPECT_NEAR(cam["y"].get<double>(), (origin_y_ - u.northing) / kCell, 1e-4) << q;
      EXPECT_NEAR(cam["convergence"].get<double>(), u.gamma, 1e-5) << q;
      EXPECT_NEAR(cam["heading"].get<double>(), heading - u.gamma, 1e-5) << q;
      EXPECT_DOUBLE_EQ(cam["z"].get<double>(), 500 / kCell);
    }
}

TEST_F(Geo, GeographicRequestRendersTheSamePixelsAsItsCellCamera) {
  auto c = server_->client();
  auto geo = c.Get("/v1/render?dataset=utm&lat=60&lon=17.9&alt=2000&heading=200&pitch=-20&width=80&height=60");
  ASSERT_TRUE(geo);
  ASSERT_EQ(geo->status, 200) << geo->body;
  json cam = voxel::test::parse_json(geo->get_header_value("X-Voxel-Camera"));
  char q[512];
  std::snprintf(q, sizeof q,
                "/v1/render?dataset=utm&x=%.17g&y=%.17g&alt=2000&heading=%.17g&pitch=-20&width=80&height=60",
                cam["x"].get<double>(), cam["y"].get<double>(), cam["heading"].get<double>());
  auto cells = c.Get(q);
  ASSERT_TRUE(cells);
  ASSERT_EQ(cells->status, 200) << cells->body;
  auto a = voxel::test::decode_png_rgb(geo->body), b = voxel::test::decode_png_rgb(cells->body);
  EXPECT_EQ(a.rgb, b.rgb);
  // and the view really differs from one looking along grid north instead of true north
  auto grid = c.Get("/v1/render?dataset=utm&lat=60&lon=17.9&alt=2000&heading=197&pitch=-20&width=80&height=60");
  ASSERT_TRUE(grid);
  EXPECT_NE(voxel::test::decode_png_rgb(grid->body).rgb, a.rgb);
}

TEST_F(Geo, AglAddsTheGroundAndOutsideTheMapIsAnError) {
  auto c = server_->client();
  auto res = c.Get("/v1/render?dataset=utm&lat=60&lon=17.9&alt=100&alt_ref=agl&width=16&height=16");
  ASSERT_TRUE(res);
  ASSERT_EQ(res->status, 200) << res->body;
  double z = voxel::test::parse_json(res->get_header_value("X-Voxel-Camera"))["z"];
  EXPECT_GT(z, 100 / kCell);                 // above the 0..120 m hills ...
  EXPECT_LT(z, (100 + 120) / kCell + 1e-9);  // ... by 100 m
  voxel::test::expect_json_error(c.Get("/v1/render?dataset=utm&lat=10&lon=17.9&alt=100&alt_ref=agl"), 400, "lat",
                                 "far outside the map");
}

TEST_F(Geo, DatasetBoundsAreInLonLat) {
  auto res = server_->client().Get("/v1/datasets/utm");
  ASSERT_TRUE(res);
  ASSERT_EQ(res->status, 200);
  json d = voxel::test::parse_json(res->body);
  ASSERT_TRUE(d["bounds"].is_object()) << res->body;
  EXPECT_EQ(d["epsg"], 32633);
  EXPECT_LT(d["bounds"]["west"].get<double>(), kLon);
  EXPECT_GT(d["bounds"]["east"].get<double>(), kLon);
  EXPECT_LT(d["bounds"]["south"].get<double>(), kLat);
  EXPECT_GT(d["bounds"]["north"].get<double>(), kLat);
  // 300 cells of 30 m at 60 N span about 9 km / (111.4 km * cos 60) = 0.16 degrees of longitude.
  EXPECT_NEAR(d["bounds"]["east"].get<double>() - d["bounds"]["west"].get<double>(), 0.163, 0.01);
}

// Far off the data (issue 29: it answered 200 with nodata), a 404 whose message gives the bounds
// in cells and degrees, as GET /v1/datasets/utm reports them.
TEST_F(Geo, PointOutsideTheDataIs404WithTheBounds) {
  auto c = server_->client();
  auto res = c.Get("/v1/datasets/utm/point?lat=10&lon=10");
  ASSERT_TRUE(res);
  voxel::test::expect_json_error(res, 404, "lat", "lat/lon off the map");
  const std::string message = voxel::test::parse_json(res->body)["error"]["message"];
  json d = voxel::test::parse_json(c.Get("/v1/datasets/utm")->body);
  EXPECT_NE(message.find("cells x [0, " + std::to_string(d["width"].get<int>()) + "]"), std::string::npos) << message;
  EXPECT_NE(message.find("lon [" + voxel::number_text(d["bounds"]["west"].get<double>()) + ", "), std::string::npos)
      << message;
  EXPECT_NE(message.find("lat [" + voxel::number_text(d["bounds"]["south"].get<double>()) + ", "), std::string::npos)
      << message;
}

// Issue 29: `georeferenced` says whether lat/lon work (a UTM grid is georeferenced, not
// geographic); the old key `geographic` stays one release with the same value. Both datasets are
// written into the folder the server lists before it starts.
TEST(DatasetKeys, GeoreferencedReplacesGeographicWhichStaysOneRelease) {
  voxel::test::TempDir dir;
  std::filesystem::create_directories(dir / "datasets");
  voxel::test::write_generated_dataset(dir / "datasets/utm", voxel::test::utm33_dataset(30, 500000, 6650000));
  voxel::test::write_generated_dataset(dir / "datasets/plain");
  voxel::test::LiveServer server(voxel::test::test_config(dir / "datasets"));
  auto c = server.client();
  auto list = c.Get("/v1/datasets");
  ASSERT_TRUE(list);
  ASSERT_EQ(list->status, 200) << list->body;
  const json j = voxel::test::parse_json(list->body);
  const json& all = j["datasets"];
  ASSERT_EQ(all.size(), 2u) << list->body;
  for (const auto& d : all) {
    const bool georef = d["name"] == "utm";
    EXPECT_EQ(d["georeferenced"], georef) << d.dump();
    EXPECT_EQ(d["geographic"], georef) << d.dump();
    json one = voxel::test::parse_json(c.Get(("/v1/datasets/" + d["name"].get<std::string>()).c_str())->body);
    EXPECT_EQ(one["georeferenced"], georef) << one.dump();
  }
  const json doc = voxel::test::parse_json(c.Get("/v1/openapi.json")->body);
  const json& props = doc["components"]["schemas"]["DatasetSummary"]["properties"];
  EXPECT_EQ(props["geographic"]["deprecated"], true) << props.dump();
  EXPECT_FALSE(props["georeferenced"].contains("deprecated"));
}

// GET /point and a look-at point by lat/lon go through the same CRS conversion as the camera.
TEST_F(Geo, PointAndLookAtTakeLatLonThroughTheCrs) {
  auto c = server_->client();
  auto res = c.Get(("/v1/datasets/utm/point?lat=" + std::to_string(kLat) + "&lon=" + std::to_string(kLon)).c_str());
  ASSERT_TRUE(res);
  ASSERT_EQ(res->status, 200) << res->body;
  json p = voxel::test::parse_json(res->body);
  const Utm u = utm33(kLat, kLon);
  EXPECT_NEAR(p["x"].get<double>(), (u.easting - origin_x_) / kCell, 1e-4);
  EXPECT_NEAR(p["y"].get<double>(), (origin_y_ - u.northing) / kCell, 1e-4);
  EXPECT_NEAR(p["convergence_deg"].get<double>(), u.gamma, 1e-5);
  EXPECT_NEAR(p["lat"].get<double>(), kLat, 1e-9);
  char q[200];
  std::snprintf(q, sizeof q, "/v1/datasets/utm/point?x=%.17g&y=%.17g", p["x"].get<double>(), p["y"].get<double>());
  json by_cells = voxel::test::parse_json(c.Get(q)->body);
  EXPECT_NEAR(by_cells["height_m"].get<double>(), p["height_m"].get<double>(), 1e-9);
  EXPECT_NEAR(by_cells["lon"].get<double>(), kLon, 1e-7);
  // Camera 0.01 degrees south of the point, looking at it: heading is the grid bearing of the point.
  auto view = c.Get(("/v1/render?dataset=utm&lat=" + std::to_string(kLat - 0.01) + "&lon=" + std::to_string(kLon) +
                     "&alt=800&look_at_lat=" + std::to_string(kLat) + "&look_at_lon=" + std::to_string(kLon) +
                     "&width=32&height=24&quality=fast")
                        .c_str());
  ASSERT_TRUE(view);
  ASSERT_EQ(view->status, 200) << view->body;
  json cam = voxel::test::parse_json(view->get_header_value("X-Voxel-Camera"));
  const double dx = p["x"].get<double>() - cam["x"].get<double>(), dy = p["y"].get<double>() - cam["y"].get<double>();
  double bearing = std::atan2(dx, -dy) * 180 / std::numbers::pi;
  if (bearing < 0) bearing += 360;
  EXPECT_NEAR(cam["heading"].get<double>(), bearing, 1e-6);
  // Due true north is grid heading -gamma here (about -2.9 degrees): the look-at is in the grid.
  EXPECT_NEAR(std::fmod(bearing + u.gamma + 540.0, 360.0) - 180.0, 0.0, 0.05) << "gamma " << u.gamma;
}

// The geographic look-at across the antimeridian, against a heading derived by hand: a dataset in
// UTM zone 60 (central meridian 177 E) around 52 N 180, the camera at 179.97 E looking at 179.97 W
// on the same latitude, 0.06 degrees of longitude east. By symmetry the geodesic runs due east at
// its midpoint (180 E), where true east is grid heading 90 - gamma, with the convergence gamma =
// dl sin(lat) + dl^3 sin(lat) cos^2(lat) / 3 (dl = 3 degrees = 0.05236 rad from the meridian):
// 2.36403 + 0.00082 = 2.36485 degrees, so the grid heading is 87.6351 (the straight line in the
// grid and the geodesic part by under 1e-6 rad over 4 km). Taking the target as 359.94 degrees to
// the west would turn the camera round (about 270). Tolerance 0.005 degrees: the convergence
// series' next terms and eta^2 = e'^2 cos^2(lat) = 0.0026 of its cubic term.
TEST(GeoAntimeridian, LookAtAcrossTheAntimeridianFacesEast) {
  voxel::test::TempDir dir;
  const auto& tm = GeographicLib::TransverseMercator::UTM();
  double e = 0, n = 0, gamma = 0, k = 0;
  tm.Forward(177, 52, 180, e, n, gamma, k);  // only to place the dataset round 52 N 180
  e += 500000;
  voxel::test::GeneratedDataset spec;
  spec.cell_size_m = kCell;
  spec.extra = {{"crs", {{"wkt", "EPSG:32660"}, {"epsg", 32660}}},
                {"geotransform", {e - 150 * kCell, kCell, 0, n + 100 * kCell, 0, -kCell}}};
  std::filesystem::create_directories(dir / "datasets");
  voxel::test::write_generated_dataset(dir / "datasets/dateline", spec);
  voxel::test::LiveServer server(voxel::test::test_config(dir / "datasets"));
  auto view = server.client().Get(
      "/v1/render?dataset=dateline&lat=52&lon=179.97&alt=800&look_at_lat=52&look_at_lon=-179.97"
      "&width=32&height=24&quality=fast");
  ASSERT_TRUE(view);
  ASSERT_EQ(view->status, 200) << view->body;
  json cam = voxel::test::parse_json(view->get_header_value("X-Voxel-Camera"));
  std::printf("look-at across the antimeridian: grid heading %.5f (derived 87.63515)\n", cam["heading"].get<double>());
  EXPECT_NEAR(cam["heading"].get<double>(), 90 - 2.36485, 0.005) << cam.dump();
}
