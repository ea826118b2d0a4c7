// No PROJ on the render path (issue 27): a fresh `voxel serve` opens a georeferenced dataset and
// renders views without PROJ opening its database (its file descriptors, read in /proc, name no
// proj.db); the first geographic request opens it and answers as an eagerly built GeoRef does.
// A child process, not an in-process server: this test process uses PROJ itself (ingest).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "server_test_support.hpp"
#include "voxel/ingest/georef.hpp"
#include "voxel/ingest/ingest.hpp"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// Whether process `pid` has PROJ's database open (sqlite keeps proj.db open while the context lives).
bool has_proj_db_open(pid_t pid) {
  std::error_code ec;
  for (const auto& e : fs::directory_iterator("/proc/" + std::to_string(pid) + "/fd", ec)) {
    std::error_code link_ec;
    if (fs::read_symlink(e.path(), link_ec).filename() == "proj.db") return true;
  }
  EXPECT_FALSE(ec) << "cannot list /proc/" << pid << "/fd: " << ec.message();
  return false;
}

// The shipped Longyearbyen DEM ingested with the defaults into `out` (its parent made).
void ingest_longyearbyen(const fs::path& out) {
  fs::create_directories(out.parent_path());
  voxel::IngestOptions o;
  o.dem = std::string(VOXEL_SOURCE_DIR) + "/data/longyearbyen_DEM_1995.tif";
  o.out = out;
  voxel::ingest(o);
}

std::string view_url(const std::string& dataset) {
  return "/v1/render?dataset=" + dataset +
         "&x=666&y=492&heading=30&alt=300&alt_ref=agl&pitch=-10&width=320&height=180&distance=1500&quality=fast&format="
         "png";
}

TEST(ServerGeoRef, ViewsOpenNoProjAndGeoRequestsAnswerAsBefore) {
  voxel::test::TempDir dir;
  ingest_longyearbyen(dir / "datasets/lyb");
  // The same dataset as one ingested before crs.earth_radius_m: its views build the CRS (PROJ).
  fs::copy(dir / "datasets/lyb", dir / "datasets/old", fs::copy_options::recursive);
  json manifest = json::parse(std::ifstream(dir / "datasets/old/manifest.json"));
  ASSERT_TRUE(manifest["crs"].contains("earth_radius_m"));
  const double stored_radius = manifest["crs"]["earth_radius_m"].get<double>();
  manifest["crs"].erase("earth_radius_m");
  std::ofstream(dir / "datasets/old/manifest.json") << manifest.dump();

  // The stored radius is the one the CRS gives, to the bit (so views draw the same pixels).
  const voxel::Manifest m = voxel::read_manifest(dir / "datasets/lyb");
  const auto eager = voxel::GeoRef::make(manifest["crs"]["wkt"].get<std::string>(),
                                         manifest["geotransform"].get<std::array<double, 6>>(), m.width, m.height,
                                         manifest["crs"]["epsg"].get<int>());
  EXPECT_EQ(stored_radius, eager.earth_radius_m());

  const json config = {{"bind", "127.0.0.1"}, {"port", 0}, {"datasets", dir / "datasets"}, {"log_level", "warn"}};
  std::ofstream(dir / "serve.json") << config.dump();
  voxel::test::ChildProcess serve({VOXEL_BINARY, "serve", "--config", dir / "serve.json"}, {}, dir / "serve.err");
  httplib::Client c("127.0.0.1", voxel::test::start_voxel_serve(serve));
  c.set_read_timeout(60, 0);

  auto listing = c.Get("/v1/datasets");
  ASSERT_TRUE(listing && listing->status == 200);
  auto view = c.Get(view_url("lyb"));
  ASSERT_TRUE(view && view->status == 200) << (view ? view->body : "no answer");
  auto again = c.Get("/v1/render?dataset=lyb&x=200&y=300&heading=200&alt=300&alt_ref=agl&width=160&height=90");
  ASSERT_TRUE(again && again->status == 200) << (again ? again->body : "no answer");
  EXPECT_FALSE(has_proj_db_open(serve.pid())) << "opening a dataset and rendering views opened PROJ's database";

  // A geographic request builds the CRS: PROJ opens its database (so the check above can fail),
  // and the cells are the eager GeoRef's.
  auto point = c.Get("/v1/datasets/lyb/point?lat=78.05&lon=15.7");
  ASSERT_TRUE(point && point->status == 200) << (point ? point->body : "no answer");
  EXPECT_TRUE(has_proj_db_open(serve.pid()));
  const json p = json::parse(point->body);
  const auto cells = eager.lonlat_to_cells(15.7, 78.05);
  EXPECT_DOUBLE_EQ(p["x"].get<double>(), cells[0]);
  EXPECT_DOUBLE_EQ(p["y"].get<double>(), cells[1]);
  EXPECT_DOUBLE_EQ(p["convergence_deg"].get<double>(), eager.convergence_deg(15.7, 78.05));

  // A dataset without the stored radius renders the very same pixels through PROJ.
  auto old_view = c.Get(view_url("old"));
  ASSERT_TRUE(old_view && old_view->status == 200) << (old_view ? old_view->body : "no answer");
  const voxel::Image fresh = voxel::test::decode_png_rgb(view->body), old = voxel::test::decode_png_rgb(old_view->body);
  ASSERT_EQ(fresh.width, old.width);
  EXPECT_TRUE(fresh.rgb == old.rgb) << "the stored radius draws other pixels than the CRS's";
}

// A manifest whose CRS is unusable still opens (a view needs no CRS) and each geographic request
// is refused with the error opening it gave when the CRS was parsed there.
TEST(ServerGeoRef, AnUnusableCrsIsReportedByTheGeoRequest) {
  voxel::test::TempDir dir;
  ingest_longyearbyen(dir / "datasets/bad");
  json manifest = json::parse(std::ifstream(dir / "datasets/bad/manifest.json"));
  manifest["crs"]["wkt"] = "this is not a CRS";
  std::ofstream(dir / "datasets/bad/manifest.json") << manifest.dump();

  voxel::test::LiveServer live(voxel::test::test_config(dir / "datasets"));
  auto c = live.client();
  auto view = c.Get(view_url("bad"));
  ASSERT_TRUE(view);
  EXPECT_EQ(view->status, 200) << view->body;
  for (int i = 0; i < 2; ++i) {  // every time, not only the first
    auto point = c.Get("/v1/datasets/bad/point?lat=78.05&lon=15.7");
    ASSERT_TRUE(point);
    EXPECT_EQ(point->status, 500);
    EXPECT_NE(point->body.find("dataset \\\"bad\\\" cannot be opened: manifest.crs"), std::string::npos) << point->body;
  }
  auto geo_view = c.Get("/v1/render?dataset=bad&lat=78.05&lon=15.7&heading=0&alt=300&alt_ref=agl&width=64&height=36");
  ASSERT_TRUE(geo_view);
  EXPECT_EQ(geo_view->status, 500) << geo_view->body;
}

}  // namespace
