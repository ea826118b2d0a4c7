// Imagery bands and stretch (issue 26): bands chosen by their colour interpretation (a warning
// when guessed), a percent-clip stretch computed from the pixels, and bad values refused.
#include "ingest_test_support.hpp"
#include "voxel/core/error.hpp"

namespace {

using namespace ingest_test;

class Stretch : public Scratch {
 protected:
  std::string dem = shared_geotiff("olinda_dem_utm25s.tif"), img = shared_geotiff("olinda_L7_ETMs.tif");
  voxel::IngestResult ingest(const std::string& out, std::vector<int> bands, const std::string& stretch) {
    voxel::IngestOptions o;
    o.dem = dem;
    o.imagery = {img};
    o.out = path(out);
    o.bands = std::move(bands);
    o.stretch = stretch;
    o.hillshade = voxel::HillshadeAlgorithm::none;  // the colour is the imagery alone
    return voxel::ingest(o);
  }
};

// Mean of channel ch over the samples where `where` holds.
template <class Pred>
double mean_where(const GdalGrid& g, Pred where) {
  double sum = 0;
  std::int64_t n = 0;
  for (int j = 0; j < g.h; ++j)
    for (int i = 0; i < g.w; ++i)
      if (where(i, j)) {
        sum += g.at(i, j);
        ++n;
      }
  return n ? sum / double(n) : 0;
}

TEST_F(Stretch, OlindaWarnsWithoutBandsAndNaturalColourStretchedHasABlueOceanAndIsBrighter) {
  SKIP_WITHOUT_SHARED(dem);
  SKIP_WITHOUT_SHARED(img);
  const auto plain = ingest("plain", {}, "");
  ASSERT_EQ(plain.warnings.size(), 1u);
  EXPECT_NE(plain.warnings[0].find("Gray"), std::string::npos) << plain.warnings[0];
  EXPECT_NE(plain.warnings[0].find("Undefined"), std::string::npos) << plain.warnings[0];
  EXPECT_NE(plain.warnings[0].find("--bands"), std::string::npos) << plain.warnings[0];

  const auto stretched = ingest("p2-98", {3, 2, 1}, "p2-98");
  const auto none = ingest("none", {3, 2, 1}, "none");
  EXPECT_TRUE(stretched.warnings.empty());
  const DatasetReader s(path("p2-98")), n(path("none"));
  const auto& src = s.m.extra["sources"][1];
  EXPECT_EQ(src["role"], "imagery");
  EXPECT_EQ(src["bands"], nlohmann::json({3, 2, 1}));
  EXPECT_EQ(src["stretch"], "p2-98");
  EXPECT_EQ(n.m.extra["sources"][1]["stretch"], "none");

  // The ocean: the scene's east, at sea level (the DEM is 0 or nodata there).
  const auto z = s.heights0();
  const auto r = s.color0(0), g = s.color0(1), b = s.color0(2);
  auto ocean = [&](int i, int j) { return i > 0.9 * z.w && z.at(i, j) <= 1.0; };
  std::int64_t ocean_samples = 0;
  for (int j = 0; j < z.h; ++j)
    for (int i = 0; i < z.w; ++i) ocean_samples += ocean(i, j);
  ASSERT_GT(ocean_samples, 500);
  EXPECT_GT(mean_where(b, ocean), mean_where(r, ocean) + 10) << "blue above red in the ocean";

  auto brightness = [](const DatasetReader& ds) {
    double sum = 0;
    for (int ch = 0; ch < 3; ++ch) sum += mean_where(ds.color0(ch), [](int, int) { return true; });
    return sum / 3;
  };
  const double bs = brightness(s), bn = brightness(n);
  EXPECT_GE(bs, 1.5 * bn) << "p2-98 " << bs << ", none " << bn;
}

TEST_F(Stretch, BadStretchAndBandValuesAreRefusedNamingTheOption) {
  SKIP_WITHOUT_SHARED(dem);
  SKIP_WITHOUT_SHARED(img);
  struct Case {
    std::vector<int> bands;
    std::string stretch, option;
  };
  const Case cases[] = {{{}, "p98-2", "--stretch"},  {{}, "p-1-50", "--stretch"}, {{}, "pfoo", "--stretch"},
                        {{}, "p2-101", "--stretch"}, {{0, 2, 1}, "", "--bands"},  {{7, 2, 1}, "", "--bands"}};
  for (const auto& c : cases) {
    try {
      ingest("bad", c.bands, c.stretch);
      ADD_FAILURE() << c.stretch << " accepted";
    } catch (const voxel::Error& e) {
      EXPECT_EQ(e.subject(), c.option) << e.what();
    }
    EXPECT_FALSE(fs::exists(path("bad")));
  }
}

TEST_F(Stretch, EightBitRgbIsNotStretchedUnlessAsked) {
  // A dull RGB image (values 100..140): unchanged by default, spread to 0..255 with minmax.
  const std::string dem = path("dem.tif"), rgb = path("rgb.tif");
  write_dem(dem, 40, 30, {500000, 10, 0, 7000000, 0, -10}, "EPSG:32633", [](int, int) { return 100.0; });
  write_rgb(rgb, 40, 30, {500000, 10, 0, 7000000, 0, -10}, "EPSG:32633", [](int i, int) {
    const unsigned v = 100 + i;
    return (v << 16) | (v << 8) | v;
  });
  auto run = [&](const std::string& out, const std::string& stretch) {
    voxel::IngestOptions o;
    o.dem = dem;
    o.imagery = {rgb};
    o.out = path(out);
    o.stretch = stretch;
    o.hillshade = voxel::HillshadeAlgorithm::none;
    o.resampling = voxel::Resampling::nearest;
    voxel::ingest(o);
    return DatasetReader(o.out).color0(0);
  };
  const auto plain = run("plain", ""), minmax = run("minmax", "minmax");
  EXPECT_EQ(plain.at(0, 10), 100);
  EXPECT_EQ(plain.at(39, 10), 139);
  EXPECT_EQ(minmax.at(0, 10), 0);
  EXPECT_EQ(minmax.at(39, 10), 255);
}

}  // namespace
