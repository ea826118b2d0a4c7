// Bad input: each is a voxel::Error whose subject names the file or option, and nothing is left
// at (or beside) the target folder.
#include <unistd.h>
#include <fstream>

#include "ingest_test_support.hpp"
#include "voxel/core/error.hpp"

namespace {

using namespace ingest_test;

class BadInput : public Scratch {
 protected:
  // Runs ingest expecting an Error whose subject is `subject`; returns its message.
  std::string expect_error(const voxel::IngestOptions& o, const std::string& subject) {
    try {
      voxel::ingest(o);
    } catch (const voxel::Error& e) {
      EXPECT_EQ(e.subject(), subject) << e.what();
      return e.what();
    }
    ADD_FAILURE() << "no error for subject " << subject;
    return {};
  }
  // Nothing named like the target (dataset or temporary folder) exists in the scratch folder.
  void expect_no_dataset(const std::string& name) {
    for (const auto& entry : fs::directory_iterator(dir_))
      EXPECT_EQ(entry.path().filename().string().find(name), std::string::npos) << entry.path();
  }
  voxel::IngestOptions options(const std::string& dem) { return voxel::IngestOptions{.dem = dem, .out = path("ds")}; }
  std::string good_dem() {
    const std::string dem = path("good.tif");
    write_dem(dem, 40, 30, {500000, 10, 0, 7000000, 0, -10}, "EPSG:32633", [](int i, int j) { return i + j; });
    return dem;
  }
};

TEST_F(BadInput, MissingFile) {
  auto msg = expect_error(options(path("nope.tif")), path("nope.tif"));
  EXPECT_NE(msg.find("does not exist"), std::string::npos);
  expect_no_dataset("ds");
}

TEST_F(BadInput, NotARaster) {
  std::ofstream(path("notes.tif")) << "this is text, not a GeoTIFF\n";
  auto msg = expect_error(options(path("notes.tif")), path("notes.tif"));
  EXPECT_NE(msg.find("not a raster"), std::string::npos);
  expect_no_dataset("ds");
}

TEST_F(BadInput, NoGeoreferencingWithoutCellSize) {
  write_dem(path("plain.tif"), 10, 10, {}, "", [](int i, int) { return i; });
  auto msg = expect_error(options(path("plain.tif")), path("plain.tif"));
  EXPECT_NE(msg.find("--cell-size"), std::string::npos);
  expect_no_dataset("ds");
}

TEST_F(BadInput, CellSizeOnAGeoreferencedDem) {
  auto o = options(good_dem());
  o.cell_size = 5;
  expect_error(o, "--cell-size");
}

TEST_F(BadInput, ImageryThatDoesNotOverlapTheDem) {
  auto o = options(good_dem());
  // Same CRS, 100 km east of the DEM.
  write_rgb(path("far.tif"), 20, 20, {600000, 10, 0, 7000000, 0, -10}, "EPSG:32633",
            [](int, int) { return 0x804020u; });
  o.imagery = {path("far.tif")};
  auto msg = expect_error(o, path("far.tif"));
  EXPECT_NE(msg.find("does not overlap"), std::string::npos);
  expect_no_dataset("ds");
}

TEST_F(BadInput, ImageryWithoutGeoreferencing) {
  auto o = options(good_dem());
  write_dem(
      path("img.tif"), 10, 10, {}, "", [](int, int) { return 7; }, std::nullopt, GDT_Byte);
  o.imagery = {path("img.tif")};
  expect_error(o, path("img.tif"));
}

TEST_F(BadInput, AllNodataDem) {
  write_dem(
      path("void.tif"), 20, 20, {0, 10, 0, 0, 0, -10}, "EPSG:32633", [](int, int) { return -9999; }, -9999.0);
  auto msg = expect_error(options(path("void.tif")), path("void.tif"));
  EXPECT_NE(msg.find("no valid elevation"), std::string::npos);
  expect_no_dataset("ds");
}

TEST_F(BadInput, AllNanDem) {
  write_dem(path("nan.tif"), 20, 20, {0, 10, 0, 0, 0, -10}, "EPSG:32633", [](int, int) { return std::nan(""); });
  expect_error(options(path("nan.tif")), path("nan.tif"));
}

TEST_F(BadInput, OneByOneDem) {
  write_dem(path("dot.tif"), 1, 1, {0, 10, 0, 0, 0, -10}, "EPSG:32633", [](int, int) { return 5; });
  auto msg = expect_error(options(path("dot.tif")), path("dot.tif"));
  EXPECT_NE(msg.find("1 x 1"), std::string::npos);
  expect_no_dataset("ds");
}

TEST_F(BadInput, GridLargerThanTheFormatAllows) {
  auto o = options(good_dem());
  o.resolution = 1e-5;  // 400 m x 300 m at 0.01 mm: 4e7 samples a side, over the format's 2^24
  auto msg = expect_error(o, "--resolution");
  EXPECT_NE(msg.find("limit of 16777216 samples a side"), std::string::npos) << msg;
  expect_no_dataset("ds");
}

TEST_F(BadInput, GridLargerThanTheDiskIsRefusedNamingTheFigures) {
  auto o = options(good_dem());
  o.resolution = 1e-4;  // 400 m x 300 m at 0.1 mm: 1.2e13 samples, about 55 TiB of work raster and tiles
  auto msg = expect_error(o, "--resolution");
  EXPECT_NE(msg.find("4000000 x 3000000 samples"), std::string::npos) << msg;
  EXPECT_NE(msg.find("GiB free"), std::string::npos) << msg;
  EXPECT_NE(msg.find("coarser --resolution"), std::string::npos) << msg;
  expect_no_dataset("ds");
}

TEST_F(BadInput, OutputParentIsAFile) {
  auto o = options(good_dem());
  std::ofstream(path("file")) << "x";
  o.out = path("file/ds");
  expect_error(o, o.out);
  expect_no_dataset("ds");
}

TEST_F(BadInput, UnwritableOutputFolder) {
  auto o = options(good_dem());
  fs::create_directories(path("locked"));
  fs::permissions(path("locked"), fs::perms::owner_read | fs::perms::owner_exec);
  o.out = path("locked/ds");
  if (::access(path("locked").c_str(), W_OK) == 0) {
    // root ignores permission bits: use a folder no one can create entries in instead.
    o.out = "/proc/voxel_ingest_test_ds";
  }
  try {
    voxel::ingest(o);
    ADD_FAILURE() << "no error";
  } catch (const voxel::Error& e) {
    EXPECT_EQ(e.subject(), o.out) << e.what();
  }
  EXPECT_FALSE(fs::exists(o.out));
  fs::permissions(path("locked"), fs::perms::owner_all);
  EXPECT_TRUE(fs::is_empty(path("locked")));
}

TEST_F(BadInput, ExistingDatasetWithoutForce) {
  auto o = options(good_dem());
  voxel::ingest(o);
  auto msg = expect_error(o, o.out);
  EXPECT_NE(msg.find("--force"), std::string::npos);
}

TEST_F(BadInput, OptionsOutsideTheirDomain) {
  const std::string dem = good_dem();
  using Options = voxel::IngestOptions;
  const std::pair<void (*)(Options&), const char*> cases[] = {
      {[](Options& o) { o.bits = 12; }, "--bits"},
      {[](Options& o) { o.tile = 8; }, "--tile"},
      {[](Options& o) { o.altitude = 0; }, "--altitude"},
      {[](Options& o) { o.altitude = 91; }, "--altitude"},
      {[](Options& o) { o.z_factor = -1; }, "--z-factor"},
      {[](Options& o) { o.exaggeration = 0; }, "--exaggeration"},
      {[](Options& o) { o.target_crs = "EPSG:999999"; }, "--target-crs"},
      {[](Options& o) { o.target_crs = "EPSG:4326"; }, "--target-crs"},  // geographic: not a metric grid
      {[](Options& o) { o.color = voxel::ColorMode::imagery; }, "--color"}};
  for (const auto& [change, flag] : cases) {
    auto o = options(dem);
    change(o);
    expect_error(o, flag);
  }
  expect_no_dataset("ds");
}

TEST_F(BadInput, CrsWithoutATransformationToWgs84) {
  // A local engineering CRS (the fuzzer's find): ingested, it made a dataset that nothing opened.
  const std::string dem = path("local_crs.tif");
  write_dem(dem, 24, 20, {500000, 10, 0, 7000000, 0, -10}, "LOCAL_CS[\"site grid\",UNIT[\"metre\",1]]",
            [](int i, int j) { return i + j; });
  const std::string msg = expect_error(options(dem), dem);
  EXPECT_NE(msg.find("WGS 84"), std::string::npos) << msg;
  EXPECT_NE(msg.find("--cell-size"), std::string::npos) << msg;
  expect_no_dataset("ds");
}

TEST_F(BadInput, CrsNameThatIsNotUtf8IsWrittenWithReplacementCharacters) {
  // A DEM whose CRS name is binary got through the whole ingest and then failed to write its
  // manifest (JSON text must be UTF-8). The bytes that are not are written as U+FFFD.
  // A user-defined transverse Mercator (no EPSG code for GDAL to put its own name back from).
  const std::string wkt =
      "PROJCS[\"grid \xff\xfe\x0c\",GEOGCS[\"WGS 84\",DATUM[\"WGS_1984\",SPHEROID[\"WGS 84\",6378137,"
      "298.257223563]],PRIMEM[\"Greenwich\",0],UNIT[\"degree\",0.0174532925199433]],"
      "PROJECTION[\"Transverse_Mercator\"],PARAMETER[\"latitude_of_origin\",0],PARAMETER[\"central_meridian\","
      "15.1],PARAMETER[\"scale_factor\",0.9996],PARAMETER[\"false_easting\",500000],"
      "PARAMETER[\"false_northing\",0],UNIT[\"metre\",1]]";
  const std::string dem = path("binary_crs_name.tif");
  write_dem(dem, 24, 20, {500000, 10, 0, 7000000, 0, -10}, wkt, [](int i, int j) { return i + j; });
  const voxel::IngestResult r = voxel::ingest(options(dem));
  EXPECT_EQ(r.width, 24);
  const voxel::Manifest m = voxel::read_manifest(path("ds"));  // parses: valid UTF-8 JSON
  const std::string stored = m.extra.at("crs").at("wkt").get<std::string>();
  EXPECT_NE(stored.find("grid \xEF\xBF\xBD"), std::string::npos) << stored;
  EXPECT_EQ(stored.find('\xff'), std::string::npos) << stored;
}

TEST_F(BadInput, DemWithMoreBandsIsReadFromItsFirst) {
  // Heights are band 1 (0..48 m), the others 1000 m higher; a geographic DEM is warped, here
  // through a view of band 1 alone (a fuzzed TIFF with 28526 bands took 2 GB to set up every band:
  // that input is replayed from tests/fuzz/regressions by scripts/fuzz.sh).
  const std::string dem = path("three_bands.tif");
  write_dem(
      dem, 30, 20, {15.0, 0.001, 0, 78.2, 0, -0.0005}, "EPSG:4326", [](int i, int j) { return i + j; }, std::nullopt,
      GDT_Float32, 3);
  voxel::ingest(options(dem));
  const voxel::Manifest m = voxel::read_manifest(path("ds"));
  EXPECT_GE(m.min_m, -0.5);
  EXPECT_LE(m.max_m, 48.5);
  EXPECT_GT(m.max_m, 30.0);
}

}  // namespace
