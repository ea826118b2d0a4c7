// GET /v1/datasets/NAME says what unit the source heights were in and, for a compound CRS, its
// horizontal and vertical EPSG codes (issue 26); datasets that do not record them answer null.
#include <gtest/gtest.h>

#include "server_test_support.hpp"

namespace {

using nlohmann::json;

class DatasetUnit : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new voxel::test::TempDir();
    std::filesystem::create_directories(*dir_ / "datasets");
    // As `voxel ingest` writes a DEM in NAVD88 feet on NAD83 / UTM 13N (docs/design.md keys).
    voxel::test::GeneratedDataset feet;
    feet.cell_size_m = 10;
    feet.extra = {
        {"crs", {{"wkt", "EPSG:26913+8228"}, {"epsg", 0}, {"horizontal_epsg", 26913}, {"vertical_epsg", 8228}}},
        {"geotransform", {450000, 10, 0, 4470000, 0, -10}},
        {"elevation",
         {{"source_unit", "ft"}, {"unit_factor", 0.3048}, {"unit_from", "vertical CRS EPSG:8228 axis unit 'foot'"}}}};
    voxel::test::write_generated_dataset(*dir_ / "datasets/navd88ft", feet);
    voxel::test::write_generated_dataset(*dir_ / "datasets/hills");  // no unit recorded, no CRS
    server_ = new voxel::test::LiveServer(voxel::test::test_config(*dir_ / "datasets"));
  }
  static void TearDownTestSuite() {
    delete server_;
    delete dir_;
    server_ = nullptr;
    dir_ = nullptr;
  }
  static json details(const std::string& name) {
    auto res = server_->client().Get(("/v1/datasets/" + name).c_str());
    if (!res || res->status != 200) return {};
    return voxel::test::parse_json(res->body);
  }
  static inline voxel::test::TempDir* dir_ = nullptr;
  static inline voxel::test::LiveServer* server_ = nullptr;
};

TEST_F(DatasetUnit, ACompoundCrsAnswersItsHorizontalAndVerticalCodesAndTheUnit) {
  const json d = details("navd88ft");
  ASSERT_TRUE(d.is_object());
  EXPECT_EQ(d["epsg"], 26913) << d.dump();
  EXPECT_EQ(d["vertical_epsg"], 8228) << d.dump();
  ASSERT_TRUE(d["unit"].is_object()) << d.dump();
  EXPECT_EQ(d["unit"]["source_unit"], "ft");
  EXPECT_DOUBLE_EQ(d["unit"]["unit_factor"].get<double>(), 0.3048);
  EXPECT_EQ(d["unit"]["from"], "vertical CRS EPSG:8228 axis unit 'foot'");
}

TEST_F(DatasetUnit, ADatasetWithoutThemAnswersNull) {
  const json d = details("hills");
  ASSERT_TRUE(d.is_object());
  EXPECT_TRUE(d["unit"].is_null()) << d.dump();
  EXPECT_TRUE(d["vertical_epsg"].is_null()) << d.dump();
  EXPECT_TRUE(d["epsg"].is_null()) << d.dump();
}

}  // namespace
