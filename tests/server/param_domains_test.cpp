// One domain per parameter (issue 25): for every row of the parameter table
// (voxel/render/params.hpp), values just inside and just outside each end, NaN and infinities,
// choices and non-choices go through the three real parsers: GET /v1/render's request parser,
// `voxel render`'s flags (CLI11 and ViewFlags, as cli_render.cpp runs them up to the render) and
// the flyover spec parser. Each must refuse exactly the values the table refuses, with an error
// naming that parameter (its query name, its flag, its JSON pointer).
#include <gtest/gtest.h>

#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "commands.hpp"
#include "http_error.hpp"
#include "query.hpp"
#include "render_request.hpp"
#include "server_test_support.hpp"
#include "spec.hpp"
#include "support/run_command.hpp"
#include "voxel/core/error.hpp"
#include "voxel/core/rgb_hex.hpp"
#include "voxel/overlay/label_text.hpp"
#include "voxel/render/params.hpp"
#include "voxel/render/quality.hpp"

namespace {

using nlohmann::json;
using voxel::RenderParam;

// A value as each front end is given it: the text of a query value or a flag, and its JSON.
struct Value {
  std::string text;
  json spec;
};

std::string exact(double v) {
  char text[40];
  std::snprintf(text, sizeof text, "%.17g", v);
  return text;
}

Value number(double v) { return {exact(v), json(v)}; }

// Just inside and just outside each end (the next double), NaN and the infinities.
std::vector<Value> number_values(const RenderParam& p) {
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<Value> out = {number(std::nan("")), number(inf), number(-inf)};
  auto ends = [&](double end, double outward) {
    const bool whole = p.type == "integer";
    const double inside = whole ? end - outward : end == 0 ? -outward * 1e-300 : std::nextafter(end, -outward * inf);
    const double outside = whole ? end + outward : end == 0 ? outward * 1e-300 : std::nextafter(end, outward * inf);
    for (double v : {end, inside, outside}) out.push_back(number(v));
  };
  if (p.minimum) ends(*p.minimum, -1);
  if (p.maximum) ends(*p.maximum, 1);
  if (!p.maximum) out.push_back(number(1e308));
  if (p.type == "integer") out.push_back(number(*p.minimum + 0.5));
  return out;
}

// The overlay rows (issue 29): booleans, and free texts under the table's text rule (labels, the
// title, the font's path: `voxel render` opens the font only when it draws an overlay).
bool overlay_row(const RenderParam& p) { return p.type == "boolean" || p.max_length > 0; }

std::vector<Value> overlay_values(const RenderParam& p) {
  if (p.type == "boolean") return {{"true", true}, {"false", false}, {"nope", "nope"}, {"1", "1"}, {"", ""}};
  const std::string at = p.name == "label" ? "@10,20" : "";
  std::vector<Value> out;
  for (const std::string& t :
       {std::string("Peak"), std::string("Piz Pal\xC3\xBC"), std::string("P\x01k"), std::string("a\tb"),
        std::string(p.max_length, 'a'), std::string(p.max_length + 1, 'a'), std::string("\xFF\xFE"), std::string()})
    out.push_back({t + at, t + at});
  if (p.name == "label")
    for (const char* t : {"Peak", "Peak@95,0", "Peak@10,181", "Peak@x,1", "@10,20"}) out.push_back({t, t});
  return out;
}

std::vector<Value> string_values(const RenderParam& p) {
  if (overlay_row(p)) return overlay_values(p);
  std::vector<Value> out;
  if (!p.values.empty()) {
    for (const std::string& v : p.values) out.push_back({v, v});
    for (const char* v : {"nope", ""}) out.push_back({v, v});
    if (p.name == "quality") out.push_back({"Fast", "Fast"});
    return out;
  }
  // A colour: RRGGBB in a query or a flag, [r, g, b] in a spec; what is not one stays text.
  for (const char* v : {"FF00FF", "#00ff7f", "000000", "GGGGGG", "12345", "FF00FF0", ""}) {
    auto c = voxel::parse_rgb_hex(v);
    out.push_back({v, c ? json::array({c->r, c->g, c->b}) : json(v)});
  }
  return out;
}

// What the table says of the value: refused or not.
bool table_refuses(const RenderParam& p, const Value& v) {
  if (p.type == "boolean") return voxel::choice_error(p, v.text).has_value();
  if (p.name == "label") {
    try {
      (void)voxel::overlay::parse_label(v.text, "label");
      return false;
    } catch (const voxel::Error&) {
      return true;
    }
  }
  if (p.max_length > 0) return voxel::text_error(p, v.text).has_value();
  if (p.type != "string") return voxel::domain_error(p, v.spec.get<double>()).has_value();
  if (!p.values.empty()) return voxel::choice_error(p, v.text).has_value();
  return !voxel::parse_rgb_hex(v.text);
}

// ---- GET /v1/render: the request parser under limits equal to the renderer's CameraLimits{}.

using Query = std::vector<std::pair<std::string, std::string>>;

// The other parameters a row needs beside it (a position, the look-at point's partner, ...).
Query http_companions(const std::string& name) {
  Query q = {{"dataset", "d"}};
  const bool geo = name == "lat" || name == "lon";
  if (geo) q.push_back({name == "lat" ? "lon" : "lat", "0"});
  if (!geo && name != "x") q.push_back({"x", "10"});
  if (!geo && name != "y") q.push_back({"y", "10"});
  if (name != "alt") q.push_back({"alt", "100"});
  if (name == "look_at_x") q.push_back({"look_at_y", "0"});
  if (name == "look_at_y") q.push_back({"look_at_x", "0"});
  if (name == "look_at_lat") q.push_back({"look_at_lon", "0"});
  if (name == "look_at_lon") q.push_back({"look_at_lat", "0"});
  if (name == "look_at_alt") q.insert(q.end(), {{"look_at_x", "0"}, {"look_at_y", "0"}});
  if (name.rfind("look_at_", 0) == 0 && name != "look_at_alt") q.push_back({"look_at_alt", "100"});
  return q;
}

// The parameter the HTTP parser named in its refusal, or "" when it accepted.
std::string http_refusal(const RenderParam& p, const Value& v) {
  Query query = http_companions(p.name);
  query.push_back({p.name, v.text});
  std::multimap<std::string, std::string> params;
  std::string target = "/v1/render?";
  for (const auto& [key, value] : query) {
    params.emplace(key, value);
    target += key + "=x&";  // the raw target only counts keys
  }
  voxel::ServerLimits limits;
  const voxel::CameraLimits camera;
  limits.max_width = limits.max_height = camera.max_side;
  limits.max_pixels = camera.max_pixels;
  limits.max_distance = camera.max_distance;
  try {
    voxel::server::QueryReader reader(params, target);
    (void)voxel::server::parse_render_request(reader, limits);
  } catch (const voxel::server::HttpError& e) {
    return e.param.empty() ? "(no param) " + std::string(e.what()) : e.param;
  }
  return "";
}

// ---- voxel render: CLI11 with ViewFlags, then what cli_render.cpp runs before rendering.

class ParamDomains : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new voxel::test::TempDir();
    // A world in plate carree (1 degree cells), so that every latitude and longitude is a cell.
    voxel::test::GeneratedDataset spec;
    spec.width = 360;
    spec.height = 180;
    spec.levels = 1;
    spec.extra = {{"crs", {{"wkt", "EPSG:4326"}, {"epsg", 4326}}}, {"geotransform", {-180, 1, 0, 90, 0, -1}}};
    voxel::test::write_generated_dataset(*dir_ / "world", spec);
  }
  static void TearDownTestSuite() {
    delete dir_;
    dir_ = nullptr;
  }
  static voxel::test::TempDir* dir_;
};
voxel::test::TempDir* ParamDomains::dir_ = nullptr;

std::vector<std::string> cli_args(const RenderParam& p, const Value& v) {
  const std::string flag = p.flag.substr(0, p.flag.find(' '));
  std::vector<std::string> a;
  const bool geo = p.name == "lat" || p.name == "lon";
  if (geo) a.push_back(p.name == "lat" ? "--lon=0" : "--lat=0");
  if (!geo && p.name != "x") a.push_back("--x=10");
  if (!geo && p.name != "y") a.push_back("--y=10");
  if (p.name == "look_at_x") return a.push_back("--look-at=" + v.text + ",0,100"), a;
  if (p.name == "look_at_y") return a.push_back("--look-at=0," + v.text + ",100"), a;
  if (p.name == "look_at_lat") a.insert(a.end(), {"--look-at-lon=0", "--look-at-alt=100"});
  if (p.name == "look_at_lon") a.insert(a.end(), {"--look-at-lat=0", "--look-at-alt=100"});
  if (p.name == "look_at_alt") a.push_back("--look-at=0,0");
  a.push_back(flag + "=" + v.text);
  return a;
}

// An output flag (--jpeg-quality) is not a ViewFlags flag: the real `voxel render` decides, on an
// 8 x 8 view (exit 2 and the flag named: refused; exit 0: accepted).
std::string cli_output_refusal(const RenderParam& p, const Value& v, const std::string& dataset) {
  const std::string out = dataset + "_out.jpg";
  const auto [code, text] = voxel::test::run_command(std::string(VOXEL_BINARY) + " render --dataset " + dataset +
                                                     " --x 10 --y 10 --alt 100 --width 8 --height 8 --out " + out +
                                                     " '" + p.flag + "=" + v.text + "'");
  if (code == 0) return "";
  return code == 2 && text.find(p.flag) != std::string::npos ? p.flag : "(exit " + std::to_string(code) + ") " + text;
}

// The flag the CLI named in its refusal, or "" when it accepted.
std::string cli_refusal(const RenderParam& p, const Value& v, const std::string& dataset) {
  if (p.name == "jpeg_quality" || overlay_row(p)) return cli_output_refusal(p, v, dataset);
  std::vector<std::string> args = cli_args(p, v);
  args.push_back("--dataset=" + dataset);
  CLI::App app;
  voxel::ViewFlags flags;
  flags.add_to(app);
  try {
    std::vector<std::string> reversed(args.rbegin(), args.rend());  // CLI11 parses a reversed vector
    app.parse(reversed);
    (void)flags.quality_choice();  // the preset (empty: balanced) and the tolerance, as voxel render
    const voxel::Scene scene = flags.scene();
    const auto terrain = flags.open_terrain();
    voxel::validate(flags.camera(*terrain));
    voxel::validate_scene(scene);
  } catch (const CLI::ParseError& e) {
    const std::string what = e.what();
    const std::string flag = p.flag.substr(0, p.flag.find(' '));
    return what.find(flag) != std::string::npos ? flag : "(CLI11) " + what;
  } catch (const voxel::Error& e) {
    if (auto names = voxel::names_of_field(e.subject())) return names->flag.substr(0, names->flag.find(' '));
    return e.subject();
  }
  return "";
}

// ---- A flyover spec: the spec parser (what plan_flyover runs before it looks at the terrain).

std::string spec_refusal(const RenderParam& p, const Value& v, std::string& pointer) {
  if (p.spec.empty()) return "";  // not a spec field (jpeg_quality: frames are PNG)
  json k0 = {{"t", 0}, {"x", 10}, {"y", 10}, {"alt", 100}}, k1 = {{"t", 1}, {"x", 20}, {"y", 10}, {"alt", 100}};
  json spec = {{"fps", 10}};
  const std::string field = p.spec.substr(p.spec.find('.') + 1);
  if (p.spec.rfind("keyframes[].", 0) == 0) {
    if (p.name == "lat" || p.name == "lon") {
      k0 = {{"t", 0}, {"lat", 0}, {"lon", 0}, {"alt", 100}};
      k1 = {{"t", 1}, {"lat", 0.1}, {"lon", 0.1}, {"alt", 100}};
    }
    k0[field] = v.spec;
    if (p.name == "heading" || p.name == "pitch") k1[field] = 0;  // every keyframe has it, or none
    pointer = "/keyframes/0/" + field;
  } else if (p.spec.rfind("target.", 0) == 0) {
    json t = field == "lat" || field == "lon" ? json{{"lat", 0}, {"lon", 0}, {"alt", 100}}
                                              : json{{"x", 0}, {"y", 0}, {"alt", 100}};
    t[field] = v.spec;
    spec["target"] = t;
    pointer = "/target/" + field;
  } else if (p.name == "label") {  // an array of labels in a spec
    spec["render"] = {{field, json::array({v.spec})}};
    pointer = "/render/" + field + "/0";
  } else {
    spec["render"] = {{field, v.spec}};
    pointer = "/render/" + field;
  }
  spec["keyframes"] = {k0, k1};
  voxel::FlyoverLimits limits;
  limits.max_pixels_per_frame = voxel::CameraLimits{}.max_pixels;
  try {
    (void)voxel::flyover::parse_spec(spec, limits);
  } catch (const voxel::Error& e) {
    return e.subject();
  }
  return "";
}

}  // namespace

TEST_F(ParamDomains, EveryParserRefusesExactlyWhatTheTableRefuses) {
  const std::string dataset = *dir_ / "world";
  int checked = 0;
  for (const RenderParam& p : voxel::render_params()) {
    const std::vector<Value> values = p.type == "string" || p.type == "boolean" ? string_values(p) : number_values(p);
    const std::string flag = p.flag.substr(0, p.flag.find(' '));
    for (const Value& v : values) {
      SCOPED_TRACE(p.name + " = \"" + v.text + "\"");
      const bool refused = table_refuses(p, v);
      std::string pointer;
      const std::string http = http_refusal(p, v), cli = cli_refusal(p, v, dataset), spec = spec_refusal(p, v, pointer);
      // A row that is no HTTP parameter (the font) is an unknown parameter there, whatever its value.
      EXPECT_EQ(http, refused || !p.http ? p.name : "") << "GET /v1/render";
      // CLI11 reads `--north-arrow=` as the bare flag, its true: the one value a flag cannot refuse.
      if (!(p.type == "boolean" && v.text.empty())) EXPECT_EQ(cli, refused ? flag : "") << "voxel render";
      if (!p.spec.empty()) EXPECT_EQ(spec, refused ? pointer : "") << "flyover spec";
      ++checked;
    }
  }
  EXPECT_GE(checked, 200);  // every row, several values each
}

// The domains the parsers used to disagree on (issue 25), so that a change of one shows here too.
TEST_F(ParamDomains, TheFormerDisagreementsAreOneDomainNow) {
  const std::string dataset = *dir_ / "world";
  const struct Case {
    const char* name;
    double value;
    bool refused;
  } cases[] = {{"lon", 200, true},           {"lon", -540, true},      {"x", 2e9, false},
               {"x", 1099511627777, true},   {"fog", 2e9, false},      {"exaggeration", 1000, false},
               {"exaggeration", 1001, true}, {"sea_level", 1e8, true}, {"look_at_alt", 1e8, true}};
  for (const Case& k : cases) {
    SCOPED_TRACE(std::string(k.name) + " = " + exact(k.value));
    const RenderParam& p = voxel::render_param(k.name);
    const Value v = number(k.value);
    std::string pointer;
    EXPECT_EQ(http_refusal(p, v).empty(), !k.refused);
    EXPECT_EQ(cli_refusal(p, v, dataset).empty(), !k.refused);
    EXPECT_EQ(spec_refusal(p, v, pointer).empty(), !k.refused);
  }
}
