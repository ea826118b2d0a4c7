// VRT inputs (issue 31, item 7): by default a VRT's sources, nested VRTs' too, must lie in the
// input's folder (no absolute path out, no symlink out) and VRTRawRasterBand is disabled, so an
// input cannot embed a system file; IngestOptions::allow_vrt_sources (--allow-vrt-sources) lifts
// both. Fails on the ingest that read any source a VRT named.
#include <fstream>

#include "ingest_test_support.hpp"
#include "voxel/core/error.hpp"

namespace {

using namespace ingest_test;

class VrtSources : public Scratch {
 protected:
  void SetUp() override {
    Scratch::SetUp();
    fs::create_directories(dir_ / "inputs");
    fs::create_directories(dir_ / "elsewhere");
    write_dem(path("elsewhere/dem.tif"), 40, 30, {500000, 10, 0, 7000000, 0, -10}, "EPSG:32633",
              [](int i, int j) { return i + j; });
    fs::copy_file(path("elsewhere/dem.tif"), path("inputs/dem.tif"));
  }
  // A VRT of 40 x 30 samples whose one band is `band` (the XML of a VRTRasterBand).
  std::string write_vrt(const std::string& name, const std::string& band) {
    std::ofstream(path("inputs/" + name))
        << R"(<VRTDataset rasterXSize="40" rasterYSize="30"><SRS>EPSG:32633</SRS>)"
        << "<GeoTransform>500000, 10, 0, 7000000, 0, -10</GeoTransform>" << band << "</VRTDataset>\n";
    return path("inputs/" + name);
  }
  std::string simple_vrt(const std::string& name, const std::string& source, bool relative) {
    return write_vrt(name,
                     R"(<VRTRasterBand dataType="Float32" band="1"><SimpleSource><SourceFilename relativeToVRT=")" +
                         std::string(relative ? "1" : "0") + "\">" + source +
                         "</SourceFilename><SourceBand>1</SourceBand></SimpleSource></VRTRasterBand>");
  }
  // A raw band over a file of 1200 bytes beside the VRT (any file would do).
  std::string raw_vrt() {
    std::ofstream(path("inputs/secret.bin")) << std::string(1200, 'x');
    return write_vrt("raw.vrt", R"(<VRTRasterBand dataType="Byte" band="1" subClass="VRTRawRasterBand">)"
                                R"(<SourceFilename relativeToVRT="1">secret.bin</SourceFilename>)"
                                "<ImageOffset>0</ImageOffset><PixelOffset>1</PixelOffset><LineOffset>40</LineOffset>"
                                "</VRTRasterBand>");
  }
  voxel::IngestOptions options(const std::string& dem, bool allow = false) {
    voxel::IngestOptions o{.dem = dem, .out = path("ds")};
    o.allow_vrt_sources = allow;
    o.force = true;
    return o;
  }
  // The Error ingest throws for `o` ("" when it ingests).
  static std::string error_of(const voxel::IngestOptions& o) {
    try {
      voxel::ingest(o);
    } catch (const voxel::Error& e) {
      EXPECT_EQ(e.subject(), o.dem) << e.what();
      return e.what();
    }
    return "";
  }
};

}  // namespace

TEST_F(VrtSources, ASourceInTheVrtsFolderIsRead) {
  EXPECT_EQ(error_of(options(simple_vrt("in.vrt", "dem.tif", true))), "");
  EXPECT_EQ(error_of(options(simple_vrt("abs.vrt", path("inputs/dem.tif"), false))), "");
}

TEST_F(VrtSources, ASourceOutsideTheVrtsFolderIsRefused) {
  const std::string e = error_of(options(simple_vrt("out.vrt", path("elsewhere/dem.tif"), false)));
  EXPECT_NE(e.find("outside the input's folder"), std::string::npos) << e;
  EXPECT_NE(error_of(options(simple_vrt("up.vrt", "../elsewhere/dem.tif", true))), "");
  EXPECT_FALSE(fs::exists(path("ds")));
}

TEST_F(VrtSources, ASymlinkOrANestedVrtLeadingOutIsRefused) {
  fs::create_symlink(path("elsewhere/dem.tif"), path("inputs/link.tif"));
  EXPECT_NE(error_of(options(simple_vrt("link.vrt", "link.tif", true))).find("outside"), std::string::npos);
  simple_vrt("inner.vrt", path("elsewhere/dem.tif"), false);
  const std::string outer = write_vrt(
      "outer.vrt", R"(<VRTRasterBand dataType="Float32" band="1"><SimpleSource><SourceFilename relativeToVRT="1">)"
                   "inner.vrt</SourceFilename><SourceBand>1</SourceBand></SimpleSource></VRTRasterBand>");
  EXPECT_NE(error_of(options(outer)).find("outside"), std::string::npos);
}

TEST_F(VrtSources, ARawRasterBandIsRefused) {
  const std::string e = error_of(options(raw_vrt()));
  EXPECT_NE(e, "");
  EXPECT_FALSE(fs::exists(path("ds")));
}

TEST_F(VrtSources, AllowVrtSourcesReadsAnySource) {
  EXPECT_EQ(error_of(options(simple_vrt("out.vrt", path("elsewhere/dem.tif"), false), true)), "");
  EXPECT_EQ(error_of(options(raw_vrt(), true)), "");
}
