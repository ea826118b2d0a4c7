// Colour ramps (--color relief --relief-colors FILE|NAME, issue 10): with --hillshade none the
// colour equals `gdaldem color-relief` (run here) on real DEMs, for a hand-written colour file
// using every syntax of the format and for the three named ramps in config/relief.
#include <fstream>

#include "ingest_test_support.hpp"
#include "voxel/core/error.hpp"

namespace {

using namespace ingest_test;

class Relief : public Scratch {
 protected:
  // Fraction of samples whose three channels are all within 1 level of gdaldem's, and the largest
  // difference seen.
  struct Match {
    double within1 = 0;
    int worst = 0;
  };
  Match compare_with_gdaldem(const std::string& dem, const std::string& ramp_arg, const std::string& ramp_file) {
    const std::string ref = path("gdaldem.tif");
    EXPECT_EQ(run_command("gdaldem color-relief -q '" + dem + "' '" + ramp_file + "' '" + ref + "'"), 0);
    voxel::IngestOptions o{.dem = dem,
                           .out = path("ds"),
                           .hillshade = voxel::HillshadeAlgorithm::none,
                           .color = voxel::ColorMode::relief,
                           .force = true,
                           .relief_colors = ramp_arg};
    voxel::ingest(o);
    DatasetReader ds(o.out);
    Match m;
    std::size_t ok = 0, n = 0;
    std::array<GdalGrid, 3> ours{ds.color0(0), ds.color0(1), ds.color0(2)};
    std::array<GdalGrid, 3> theirs{read_band(ref, 1), read_band(ref, 2), read_band(ref, 3)};
    EXPECT_EQ(ours[0].w, theirs[0].w);
    EXPECT_EQ(ours[0].h, theirs[0].h);
    if (ours[0].v.size() != theirs[0].v.size()) return m;
    for (std::size_t k = 0; k < ours[0].v.size(); ++k) {
      int d = 0;
      for (int c = 0; c < 3; ++c) d = std::max(d, int(std::abs(ours[c].v[k] - theirs[c].v[k])));
      m.worst = std::max(m.worst, d);
      ok += d <= 1;
      ++n;
    }
    m.within1 = double(ok) / double(n);
    return m;
  }
};

TEST_F(Relief, LongyearbyenEqualsGdaldemColorReliefForEverySyntaxOfTheColourFile) {
  const std::string src = shared_geotiff("longyearbyen_DEM_1995.tif");
  SKIP_WITHOUT_SHARED(src);
  // A copy: gdaldem may write statistics (.aux.xml) beside its input for the percentages.
  const std::string dem = path("longyearbyen.tif");
  fs::copy_file(src, dem);
  const std::string ramp = path("ramp.txt");
  std::ofstream(ramp) << "# comment line\n"
                         "/ another comment\n"
                         "nv 0 0 0 0\n"
                         "0% blue\n"
                         "100 30,120,60\n"
                         "300:150:170:90:255\n"
                         "600\tbrown\n"
                         "600 200 100 50\n"  // two entries at one elevation
                         "800 200 200 200 128\n"
                         "100% white\n";
  const Match m = compare_with_gdaldem(dem, ramp, ramp);
  EXPECT_GE(m.within1, 0.99);
  EXPECT_LE(m.worst, 1) << "measured: identical except at the entries' exact elevations";
}

TEST_F(Relief, NamedRampsEqualGdaldemWithTheShippedFiles) {
  const std::string dem = shared_geotiff("olinda_dem_utm25s.tif");  // coast, -1 .. 88 m
  SKIP_WITHOUT_SHARED(dem);
  for (const std::string name : {"hypsometric", "grey", "bathymetric"}) {
    const std::string file = std::string(VOXEL_SOURCE_DIR) + "/config/relief/" + name + ".txt";
    ASSERT_TRUE(fs::exists(file)) << file;
    const Match m = compare_with_gdaldem(dem, name, file);
    EXPECT_GE(m.within1, 0.99) << name;
    EXPECT_LE(m.worst, 1) << name;
  }
}

TEST_F(Relief, ReliefColourIsShadedUnlessHillshadeNone) {
  const std::string dem = path("slope.tif");
  write_dem(dem, 40, 30, {500000, 10, 0, 7000000, 0, -10}, "EPSG:32633", [](int i, int) { return 100.0 + 5 * i; });
  const std::string ramp = path("ramp.txt");
  std::ofstream(ramp) << "0 200 200 200\n1000 200 200 200\n";
  voxel::IngestOptions o{.dem = dem, .out = path("ds")};
  o.relief_colors = ramp;  // automatic colour: the ramp, shaded
  voxel::ingest(o);
  const double shade = plane_shade(0.5, 0, 315, 45);
  DatasetReader ds(o.out);
  EXPECT_EQ(ds.m.extra["color"], "relief ramp x shade / 255");
  EXPECT_NEAR(ds.color0(0).at(20, 15), std::lround(200 * shade / 255), 1.0);
}

TEST_F(Relief, BadColourFilesAndUnknownNamesAreClearErrors) {
  const std::string dem = path("plane.tif");
  write_dem(dem, 20, 20, {500000, 10, 0, 7000000, 0, -10}, "EPSG:32633", [](int i, int j) { return i + j; });
  auto expect = [&](const std::string& relief, const std::string& must_contain) {
    voxel::IngestOptions o{.dem = dem, .out = path("ds"), .color = voxel::ColorMode::relief, .relief_colors = relief};
    try {
      voxel::ingest(o);
      ADD_FAILURE() << "no error for " << relief;
    } catch (const voxel::Error& e) {
      EXPECT_EQ(e.subject(), "--relief-colors") << e.what();
      EXPECT_NE(std::string(e.what()).find(must_contain), std::string::npos) << e.what();
    }
    EXPECT_FALSE(fs::exists(path("ds")));
  };
  std::ofstream(path("bad_colour.txt")) << "0 0 0 0\n10 12 300 4\n";
  expect(path("bad_colour.txt"), "line 2");
  std::ofstream(path("bad_name.txt")) << "0 mauve\n";
  expect(path("bad_name.txt"), "mauve");
  std::ofstream(path("bad_pct.txt")) << "120% white\n";
  expect(path("bad_pct.txt"), "120%");
  std::ofstream(path("empty.txt")) << "# nothing\n";
  expect(path("empty.txt"), "no elevation");
  expect("rainbow", "hypsometric, grey, bathymetric");
  expect(path("missing.txt"), "no such colour file");
}

}  // namespace
