// --bands R,G,B picks the imagery bands (Landsat natural colour 3,2,1) and --resampling chooses
// the warp kernel of the DEM and the imagery (issue 10).
#include <set>

#include "ingest_test_support.hpp"
#include "voxel/core/error.hpp"

namespace {

using namespace ingest_test;

class Bands : public Scratch {};

TEST_F(Bands, OlindaNaturalColourSwapsTheChannelsOfTheDefaultBands) {
  const std::string dem = shared_geotiff("olinda_dem_utm25s.tif"), img = shared_geotiff("olinda_L7_ETMs.tif");
  SKIP_WITHOUT_SHARED(dem);
  auto ingest = [&](std::vector<int> bands, const std::string& out) {
    // The DEM's grid: on the imagery's, the DEM's last columns lie beyond the image and take the
    // tint, whose channels do not swap with the bands.
    voxel::IngestOptions o{
        .dem = dem, .imagery = {img}, .out = path(out), .grid_from = voxel::GridFrom::dem, .bands = std::move(bands)};
    voxel::ingest(o);
    return DatasetReader(o.out);
  };
  const DatasetReader natural = ingest({3, 2, 1}, "natural"), plain = ingest({}, "plain");
  EXPECT_EQ(natural.m.extra["imagery"]["bands"], nlohmann::json({3, 2, 1}));
  EXPECT_EQ(natural.color0(0).v, plain.color0(2).v);  // red of 3,2,1 is band 3, the default's blue
  EXPECT_EQ(natural.color0(2).v, plain.color0(0).v);
  EXPECT_EQ(natural.color0(1).v, plain.color0(1).v);
  // A band the file lacks is an error naming --bands.
  voxel::IngestOptions o{.dem = dem, .imagery = {img}, .out = path("bad"), .bands = {7, 2, 1}};
  try {
    voxel::ingest(o);
    ADD_FAILURE() << "no error";
  } catch (const voxel::Error& e) {
    EXPECT_EQ(e.subject(), "--bands") << e.what();
  }
}

TEST_F(Bands, NearestResamplingKeepsSourceHeightsAndIsRecorded) {
  // RMNP is geographic, so it is warped to UTM: with nearest every height is a source value
  // (integer metres), with bilinear most are not.
  const std::string dem = shared_geotiff("rmnp_dem.tif");
  SKIP_WITHOUT_SHARED(dem);
  const auto src = read_band(dem);
  std::set<int> values(src.v.begin(), src.v.end());
  auto fraction_of_source_values = [&](voxel::Resampling r, const std::string& out) {
    voxel::IngestOptions o{.dem = dem, .out = path(out), .fill_distance = 0, .resampling = r};
    voxel::ingest(o);
    DatasetReader ds(o.out);
    EXPECT_EQ(ds.m.extra["georeferencing"]["resampling"], r == voxel::Resampling::nearest ? "near" : "bilinear");
    int hits = 0, n = 0;
    for (int j = 0; j < ds.m.height; j += 7)
      for (int i = 0; i < ds.m.width; i += 7) {
        if (ds.code(0, i, j) == 0) continue;  // nodata outside the footprint
        const double h = ds.metres(0, i, j);
        hits += values.count(int(std::lround(h))) && std::abs(h - std::lround(h)) <= ds.m.scale / 2 + 1e-6;
        ++n;
      }
    return double(hits) / n;
  };
  EXPECT_EQ(fraction_of_source_values(voxel::Resampling::nearest, "near"), 1.0);
  EXPECT_LT(fraction_of_source_values(voxel::Resampling::bilinear, "bilinear"), 0.5);
}

}  // namespace
