// One vocabulary (issue 12): the renderer names its own fields in errors ("camera.fov_deg"), the
// parameter table (voxel/render/params.hpp) names the query parameter and the
// `voxel render` flag for each, and an HTTP client gets `param` = the query parameter.
#include <gtest/gtest.h>

#include <algorithm>

#include "http_fixture.hpp"
#include "voxel/render/params.hpp"
#include "voxel/render/render.hpp"

using voxel::test::expect_json_error;
using voxel::test::parse_json;

namespace {

class FieldNames : public voxel::test::HttpSuite {};

TEST(FieldNamesTable, EveryFieldTheRendererNamesHasARowOrIsTheServersOwn) {
  for (const std::string& field : voxel::render_error_fields()) {
    const auto names = voxel::names_of_field(field);
    const bool internal = voxel::internal_field(field);
    EXPECT_TRUE(names || internal) << field << " has no row in the parameter table (and is not internal)";
    EXPECT_FALSE(names && internal) << field << " is both a parameter and internal";
    if (names) {
      EXPECT_FALSE(names->param.empty()) << field;
      EXPECT_EQ(names->flag.rfind("--", 0), 0u) << field << ": " << names->flag;
    }
  }
}

TEST(FieldNamesTable, RendererFieldsMapToTheirParameterAndFlag) {
  struct Case {
    const char *field, *param, *flag;
  } cases[] = {{"camera.fov_deg", "fov", "--fov"},
               {"camera.z", "alt", "--alt"},
               {"camera.pitch_deg", "pitch", "--pitch"},
               {"camera.heading_deg", "heading", "--heading"},
               {"camera.distance", "distance", "--distance"},
               {"camera.width", "width", "--width"},
               {"scene.fog_distance", "fog", "--fog"},
               {"scene.sea_level", "sea_level", "--sea-level"},
               {"scene.vertical_exaggeration", "exaggeration", "--exaggeration"},
               {"scene.refraction", "refraction", "--refraction"},
               {"quality", "quality", "--quality"}};
  for (const auto& c : cases) {
    const auto names = voxel::names_of_field(c.field);
    ASSERT_TRUE(names) << c.field;
    EXPECT_EQ(names->param, c.param) << c.field;
    EXPECT_EQ(names->flag, c.flag) << c.field;
  }
  EXPECT_FALSE(voxel::names_of_field("camera.near"));
  EXPECT_FALSE(voxel::names_of_field("/render/fov"));  // flyover spec pointers pass unchanged
  EXPECT_FALSE(voxel::names_of_field(""));
}

TEST(FieldNamesTable, EveryRowsFieldIsUnique) {
  std::vector<std::string> seen;
  for (const auto& p : voxel::render_params(100, 100, 100)) {
    if (p.field.empty()) continue;
    EXPECT_EQ(std::count(seen.begin(), seen.end(), p.field), 0) << p.field << " set by two parameters";
    seen.push_back(p.field);
  }
}

// Values only the renderer's validate()/validate_scene() refuse (the server has no check of its
// own for them): the 400 names the query parameter, and the message is the renderer's.
TEST_F(FieldNames, RendererErrorsReachClientsUnderTheQueryParameter) {
  auto c = client();
  const std::string base = "/v1/render?dataset=hills&x=150&y=190&alt=150&width=96&height=64&quality=fast";
  struct Case {
    const char *extra, *param, *needle;
  } cases[] = {{"&fov=0.05", "fov", "0.05 is outside [0.1, 179] degrees"},
               {"&fov=179.5", "fov", "179.5 is outside [0.1, 179] degrees"},
               {"&pitch=90", "pitch", "90 is outside (-90, 90) degrees"},
               {"&distance=-1", "distance", "-1 must be > 0 cells"},
               {"&fog=0", "fog", "0 must be a distance > 0 cells"},
               {"&refraction=1", "refraction", "1 is outside [-1, 1)"}};
  for (const auto& k : cases) {
    auto res = c.Get((base + k.extra).c_str());
    expect_json_error(res, 400, k.param, k.extra);
    ASSERT_TRUE(res);
    const std::string message = parse_json(res->body)["error"]["message"];
    EXPECT_NE(message.find(k.needle), std::string::npos) << k.extra << ": " << message;
    EXPECT_EQ(message.find("camera."), std::string::npos) << k.extra << ": " << message;
    EXPECT_EQ(message.find("scene."), std::string::npos) << k.extra << ": " << message;
  }
}

}  // namespace
