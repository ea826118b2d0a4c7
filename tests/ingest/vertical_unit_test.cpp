// Heights in feet become metres (issue 26): the same terrain stored in metres, in feet declared by
// the band's UnitType, in feet declared by a compound CRS's vertical part (NAVD88 height (ft),
// EPSG:8228) and in US survey feet ingests to the same heights within the quantisation;
// --z-unit overrides what the file says; a unit nobody knows is refused, never read as metres.
#include <cpl_conv.h>

#include "ingest_test_support.hpp"
#include "voxel/core/error.hpp"

namespace {

using namespace ingest_test;

constexpr double kFoot = 0.3048, kUsFoot = 1200.0 / 3937.0;
const std::array<double, 6> kGt = {450000, 10, 0, 4470000, 0, -10};  // UTM 13N, 10 m cells
constexpr int kW = 64, kH = 48;

// Mountain terrain in metres (2300 .. 2900 m): relief large enough that a unit error shows.
double terrain_m(int i, int j) { return 2600 + 300 * std::sin(i / 9.0) * std::cos(j / 7.0) + 2.0 * i; }

void set_unit_type(const std::string& path, const char* unit) {
  GDALDatasetH ds = GDALOpen(path.c_str(), GA_Update);
  ASSERT_NE(ds, nullptr) << path;
  GDALSetRasterUnitType(GDALGetRasterBand(ds, 1), unit);
  GDALClose(ds);
}

class VerticalUnits : public Scratch {
 protected:
  // The terrain written in metres per source unit `to_metres`, with a band UnitType when given.
  std::string dem(const std::string& name, double to_metres, const char* unit_type,
                  const std::string& srs = "EPSG:26913") {
    const std::string p = path(name);
    write_dem(p, kW, kH, kGt, srs, [&](int i, int j) { return terrain_m(i, j) / to_metres; });
    if (unit_type) set_unit_type(p, unit_type);
    return p;
  }
  voxel::IngestResult ingest(const std::string& dem_path, const std::string& out, const std::string& z_unit = "") {
    voxel::IngestOptions o;
    o.dem = dem_path;
    o.out = path(out);
    o.tile = 32;
    o.z_unit = z_unit;
    return voxel::ingest(o);
  }
  // Level-0 heights of two datasets agree sample for sample within both quantisation bounds
  // (plus the float32 rounding of the source values, below 1e-3 m at these heights).
  static void expect_same_heights(const std::string& a_dir, const std::string& b_dir) {
    const DatasetReader a(a_dir), b(b_dir);
    const GdalGrid ha = a.heights0(), hb = b.heights0();
    ASSERT_EQ(ha.w, hb.w);
    ASSERT_EQ(ha.h, hb.h);
    const double tolerance = a.m.scale / 2 + b.m.scale / 2 + 1e-3;
    double worst = 0;
    for (std::size_t k = 0; k < ha.v.size(); ++k) worst = std::max(worst, std::abs(ha.v[k] - hb.v[k]));
    EXPECT_LE(worst, tolerance) << a_dir << " vs " << b_dir;
  }
  static nlohmann::json elevation(const voxel::IngestResult& r) { return r.manifest["elevation"]; }
};

TEST_F(VerticalUnits, FeetInTheBandUnitTypeIngestToTheSameHeightsAsMetres) {
  const auto metres = ingest(dem("m.tif", 1, nullptr), "m");
  const auto feet = ingest(dem("ft.tif", kFoot, "ft"), "ft");
  expect_same_heights(path("m"), path("ft"));
  EXPECT_NEAR(feet.max_m, metres.max_m, 1e-3);
  EXPECT_EQ(elevation(feet)["source_unit"], "ft");
  EXPECT_DOUBLE_EQ(elevation(feet)["unit_factor"].get<double>(), kFoot);
  EXPECT_NE(elevation(feet)["unit_from"].get<std::string>().find("band UnitType 'ft'"), std::string::npos);
  EXPECT_EQ(elevation(metres)["source_unit"], "m");
  EXPECT_DOUBLE_EQ(elevation(metres)["unit_factor"].get<double>(), 1.0);
  EXPECT_NE(elevation(metres)["unit_from"].get<std::string>().find("none declared"), std::string::npos);
}

// A VRT made by gdal_translate carries the compound CRS and no UnitType: the vertical CRS's axis
// unit is all that says "feet". The horizontal unit stays metres (cell size 10 m, not 3.048).
TEST_F(VerticalUnits, FeetInACompoundCrsVerticalPartIngestToTheSameHeightsAsMetres) {
  ingest(dem("m.tif", 1, nullptr), "m");
  const std::string unitless_feet = dem("ft_plain.tif", kFoot, nullptr);
  const std::string vrt = path("ft_navd88.vrt");
  ASSERT_EQ(run_command("gdal_translate -q -of VRT -a_srs EPSG:26913+8228 '" + unitless_feet + "' '" + vrt + "'"), 0);
  const auto feet = ingest(vrt, "ft");
  expect_same_heights(path("m"), path("ft"));
  EXPECT_EQ(elevation(feet)["source_unit"], "ft");
  EXPECT_DOUBLE_EQ(elevation(feet)["unit_factor"].get<double>(), kFoot);
  EXPECT_NE(elevation(feet)["unit_from"].get<std::string>().find("vertical CRS EPSG:8228"), std::string::npos)
      << elevation(feet)["unit_from"];
  const auto& crs = feet.manifest["crs"];
  EXPECT_EQ(crs["horizontal_epsg"], 26913);
  EXPECT_EQ(crs["vertical_epsg"], 8228);
  EXPECT_DOUBLE_EQ(feet.manifest["cell_size_m"][0].get<double>(), 10.0);
}

// GDAL's GeoTIFF driver writes a compound CRS's vertical unit as VerticalUnitsGeoKey and reports
// it back as the band UnitType ("foot"): the first source of trust, with the same result.
TEST_F(VerticalUnits, CompoundCrsGeoTiffReportsItsFeetAsUnitType) {
  ingest(dem("m.tif", 1, nullptr), "m");
  const auto feet = ingest(dem("ft.tif", kFoot, nullptr, "EPSG:26913+8228"), "ft");
  expect_same_heights(path("m"), path("ft"));
  EXPECT_EQ(elevation(feet)["source_unit"], "ft");
  EXPECT_EQ(feet.manifest["crs"]["vertical_epsg"], 8228);
}

TEST_F(VerticalUnits, UsSurveyFeetIngestToTheSameHeightsAsMetres) {
  ingest(dem("m.tif", 1, nullptr), "m");
  const auto feet = ingest(dem("ftus.tif", kUsFoot, "US survey foot"), "ftus");
  expect_same_heights(path("m"), path("ftus"));
  EXPECT_EQ(elevation(feet)["source_unit"], "ftUS");
  EXPECT_DOUBLE_EQ(elevation(feet)["unit_factor"].get<double>(), kUsFoot);
}

TEST_F(VerticalUnits, ZUnitOverridesWhatTheDemDeclares) {
  ingest(dem("m.tif", 1, nullptr), "m");
  // Feet without any declaration: --z-unit ft, or the factor itself.
  const std::string plain = dem("ft_plain.tif", kFoot, nullptr);
  const auto by_name = ingest(plain, "by_name", "ft");
  expect_same_heights(path("m"), path("by_name"));
  EXPECT_EQ(elevation(by_name)["unit_from"], "--z-unit");
  const auto by_factor = ingest(plain, "by_factor", "0.3048");
  expect_same_heights(path("m"), path("by_factor"));
  EXPECT_EQ(elevation(by_factor)["source_unit"], "0.3048");
  EXPECT_DOUBLE_EQ(elevation(by_factor)["unit_factor"].get<double>(), kFoot);
  // A file that says feet, read as metres on the user's word: the raw numbers, 3.28 x higher.
  const auto as_metres = ingest(dem("ft.tif", kFoot, "foot"), "as_metres", "m");
  EXPECT_NEAR(as_metres.max_m, by_name.max_m / kFoot, 0.01);
  EXPECT_EQ(elevation(as_metres)["source_unit"], "m");
}

TEST_F(VerticalUnits, AnUnknownUnitIsRefusedNamingItAndZUnit) {
  const std::string furlongs = dem("furlong.tif", 201.168, "furlong");
  try {
    ingest(furlongs, "out");
    FAIL() << "a DEM in furlongs was ingested";
  } catch (const voxel::Error& e) {
    EXPECT_EQ(e.subject(), furlongs);
    EXPECT_NE(e.message().find("'furlong'"), std::string::npos) << e.what();
    EXPECT_NE(e.message().find("--z-unit"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(path("out")));
  // The user's word settles it.
  const auto r = ingest(furlongs, "out", "201.168");
  EXPECT_NEAR(r.max_m, ingest(dem("m.tif", 1, nullptr), "m").max_m, 1e-3);
}

TEST_F(VerticalUnits, AZUnitThatIsNeitherAUnitNorAPositiveFactorIsRefused) {
  const std::string d = dem("m.tif", 1, nullptr);
  for (const char* bad : {"yards", "0", "-0.3", "nan", "inf", "0.3x", " "}) {
    try {
      ingest(d, "out", bad);
      ADD_FAILURE() << "--z-unit '" << bad << "' was accepted";
    } catch (const voxel::Error& e) {
      EXPECT_EQ(e.subject(), "--z-unit") << e.what();
    }
    EXPECT_FALSE(fs::exists(path("out"))) << bad;
  }
}

TEST_F(VerticalUnits, TheSpellingsGdalAndOgrUseAreKnown) {
  const std::vector<std::pair<const char*, double>> spellings = {
      {"m", 1},          {"metre", 1},         {"Meter", 1},         {"metres", 1},
      {"ft", kFoot},     {"foot", kFoot},      {"feet", kFoot},      {"Foot (International)", kFoot},
      {"ftUS", kUsFoot}, {"us-ft", kUsFoot},   {"Foot_US", kUsFoot}, {"US survey foot", kUsFoot},
      {"cm", 0.01},      {"millimetre", 0.001}};
  int n = 0;
  for (const auto& [unit, factor] : spellings) {
    const std::string name = "d" + std::to_string(n++);
    const auto r = ingest(dem(name + ".tif", factor, unit), name);
    EXPECT_DOUBLE_EQ(elevation(r)["unit_factor"].get<double>(), factor) << unit;
    EXPECT_NEAR(r.max_m, 2600 + 300 + 2.0 * (kW - 1), 300) << unit;  // metres, whatever the unit
  }
}

// The band's own scale/offset gives source units; the unit factor then gives metres.
TEST_F(VerticalUnits, BandScaleAndOffsetApplyBeforeTheUnit) {
  ingest(dem("m.tif", 1, nullptr), "m");
  const std::string p = path("scaled.tif");
  // feet = 5000 + 0.5 * code
  write_dem(
      p, kW, kH, kGt, "EPSG:26913", [](int i, int j) { return std::round((terrain_m(i, j) / kFoot - 5000) / 0.5); },
      std::nullopt, GDT_Int16);
  GDALDatasetH ds = GDALOpen(p.c_str(), GA_Update);
  ASSERT_NE(ds, nullptr);
  GDALRasterBandH b = GDALGetRasterBand(ds, 1);
  GDALSetRasterScale(b, 0.5);
  GDALSetRasterOffset(b, 5000);
  GDALSetRasterUnitType(b, "ft");
  GDALClose(ds);
  ingest(p, "scaled");
  // The Int16 codes round to 0.25 ft = 0.076 m: that, not the quantisation, bounds this pair.
  const DatasetReader a(path("m")), s(path("scaled"));
  const GdalGrid ha = a.heights0(), hs = s.heights0();
  double worst = 0;
  for (std::size_t k = 0; k < ha.v.size(); ++k) worst = std::max(worst, std::abs(ha.v[k] - hs.v[k]));
  EXPECT_LE(worst, 0.25 * kFoot + a.m.scale / 2 + s.m.scale / 2 + 1e-3);
}

}  // namespace
