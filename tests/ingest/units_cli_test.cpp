// `voxel ingest --z-unit` and `voxel info` as users meet them (issue 26): a DEM in feet under a
// compound CRS prints its unit and "EPSG:26913+8228"; an unknown unit or a bad --z-unit is exit 2
// with a message naming it, and no dataset.
#include "ingest_test_support.hpp"
#include "support/run_command.hpp"

namespace {

using namespace ingest_test;

std::string q(const std::string& s) { return "'" + s + "'"; }

class UnitsCli : public Scratch {
 protected:
  std::pair<int, std::string> voxel(const std::string& args) {
    return voxel::test::run_command("timeout 120 " + q(VOXEL_BINARY) + " " + args);
  }
  // 2300 .. 2900 m of terrain in feet, with a band UnitType when given.
  std::string feet_dem(const std::string& name, const std::string& srs, const char* unit_type) {
    const std::string p = path(name);
    write_dem(p, 40, 30, {450000, 10, 0, 4470000, 0, -10}, srs,
              [](int i, int j) { return (2600 + 300 * std::sin(i / 7.0) * std::cos(j / 5.0)) / 0.3048; });
    if (unit_type) {
      GDALDatasetH ds = GDALOpen(p.c_str(), GA_Update);
      GDALSetRasterUnitType(GDALGetRasterBand(ds, 1), unit_type);
      GDALClose(ds);
    }
    return p;
  }
};

TEST_F(UnitsCli, InfoPrintsTheUnitAndTheCompoundCrsAsHorizontalPlusVertical) {
  const auto [rc, out] =
      voxel("ingest " + q(feet_dem("ft.tif", "EPSG:26913+8228", nullptr)) + " --out " + q(path("ds")));
  ASSERT_EQ(rc, 0) << out;
  const auto [rc2, info] = voxel("info " + q(path("ds")));
  ASSERT_EQ(rc2, 0) << info;
  EXPECT_NE(info.find("unit        ft (0.3048 m per unit, from band UnitType 'foot')"), std::string::npos) << info;
  EXPECT_NE(info.find("crs         EPSG:26913+8228"), std::string::npos) << info;
  // Heights in metres: at most 2900 m, where feet read as metres would reach 9500.
  const DatasetReader d(path("ds"));
  EXPECT_LT(d.m.max_m, 2901);
  EXPECT_GT(d.m.max_m, 2800);
}

TEST_F(UnitsCli, ZUnitOverridesAndInfoSaysSo) {
  const auto [rc, out] =
      voxel("ingest " + q(feet_dem("ft.tif", "EPSG:26913", nullptr)) + " --z-unit ftUS --out " + q(path("ds")));
  ASSERT_EQ(rc, 0) << out;
  const auto [rc2, info] = voxel("info " + q(path("ds")));
  EXPECT_NE(info.find("unit        ftUS (0.30480060960121"), std::string::npos) << info;
  EXPECT_NE(info.find("m per unit, from --z-unit)"), std::string::npos) << info;
  EXPECT_NE(info.find("crs         EPSG:26913"), std::string::npos) << info;
}

TEST_F(UnitsCli, AnUnknownUnitIsExit2NamingTheUnitAndZUnit) {
  const std::string dem = feet_dem("odd.tif", "EPSG:26913", "cubits");
  const auto [rc, out] = voxel("ingest " + q(dem) + " --out " + q(path("ds")));
  EXPECT_EQ(rc, 2) << out;
  EXPECT_NE(out.find("'cubits'"), std::string::npos) << out;
  EXPECT_NE(out.find("--z-unit"), std::string::npos) << out;
  EXPECT_FALSE(fs::exists(path("ds")));
}

TEST_F(UnitsCli, ABadZUnitIsExit2NamingIt) {
  const auto [rc, out] =
      voxel("ingest " + q(feet_dem("ft.tif", "EPSG:26913", nullptr)) + " --z-unit yards --out " + q(path("ds")));
  EXPECT_EQ(rc, 2) << out;
  EXPECT_NE(out.find("--z-unit: 'yards'"), std::string::npos) << out;
  EXPECT_FALSE(fs::exists(path("ds")));
}

}  // namespace
