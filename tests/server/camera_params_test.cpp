// One camera everywhere: docs/api.md's parameter table is exactly what the server's OpenAPI
// document says (generated from the parameter table, voxel/render/params.hpp), every parameter's `voxel render`
// flag exists, and every documented default is the default the server really uses (a request
// giving it explicitly has the same ETag as one leaving it out).
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "http_fixture.hpp"

using voxel::test::parse_json;

namespace {

class CameraParams : public voxel::test::HttpSuite {};

std::string number(double v) {
  char buf[64];
  if (v == std::floor(v) && std::abs(v) < 1e15)
    std::snprintf(buf, sizeof buf, "%.0f", v);
  else
    std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

std::string range_of(const nlohmann::json& s) {
  // Overlays (issue 29): booleans, texts of 1 to maxLength characters, repeatable texts.
  if (s.value("type", "") == "boolean") return "`true`, `false`";
  if (s.value("type", "") == "array")
    return "at most " + number(s["maxItems"].get<double>()) + ", each " + range_of(s["items"]);
  if (s.contains("maxLength"))
    return number(s["minLength"].get<double>()) + "-" + number(s["maxLength"].get<double>()) + " characters";
  if (s.contains("enum")) {
    std::string out;
    for (const auto& e : s["enum"]) {
      if (!out.empty()) out += ", ";
      out += '`';
      out += e.get<std::string>();
      out += '`';
    }
    return out;
  }
  if (!s.contains("minimum") && !s.contains("maximum")) return s.contains("pattern") ? "`RRGGBB`" : "";
  const bool lo_open = s.value("exclusiveMinimum", false), hi_open = s.value("exclusiveMaximum", false);
  const std::string lo = s.contains("minimum") ? number(s["minimum"].get<double>()) : "-inf";
  const std::string hi = s.contains("maximum") ? number(s["maximum"].get<double>()) : "inf";
  return std::string(lo_open ? "(" : "[") + lo + ", " + hi + (hi_open || !s.contains("maximum") ? ")" : "]");
}

std::string default_of(const nlohmann::json& p) {
  const auto& s = p["schema"];
  if (p.value("required", false)) return "required";
  if (!s.contains("default")) return "none";
  if (s["default"].is_boolean()) return s["default"].get<bool>() ? "`true`" : "`false`";
  if (!s["default"].is_string()) return number(s["default"].get<double>());
  std::string quoted = "`";
  quoted += s["default"].get<std::string>();
  quoted += '`';
  return quoted;
}

// The rows docs/api.md must hold between its camera-params markers.
std::string expected_table(const nlohmann::json& doc) {
  std::ostringstream t;
  t << "| parameter (HTTP, viewer URL) | `voxel render` | flyover spec | renderer field | unit | range | default |\n";
  t << "|---|---|---|---|---|---|---|\n";
  for (const auto& p : doc["paths"]["/v1/render"]["get"]["parameters"]) {
    if (!p.contains("x-voxel-flag")) continue;
    const std::string unit = p["x-voxel-unit"];
    const std::string field = p.value("x-voxel-field", "");
    const std::string spec = p["x-voxel-spec"];  // empty for jpeg_quality: frames are PNG
    t << "| `" << p["name"].get<std::string>() << "` | `" << p["x-voxel-flag"].get<std::string>() << "` | "
      << (spec.empty() ? "" : "`" + spec + "`") << " | " << (field.empty() ? "" : "`" + field + "`") << " | "
      << (unit.empty() ? "" : unit) << " | " << range_of(p["schema"]) << " | " << default_of(p) << " |\n";
  }
  return t.str();
}

std::string read_file(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string voxel_render_help() {
  std::string out;
  FILE* p = popen((std::string(VOXEL_BINARY) + " render --help 2>&1").c_str(), "r");
  char buf[4096];
  std::size_t n;
  while (p && (n = fread(buf, 1, sizeof buf, p)) > 0) out.append(buf, n);
  if (p) pclose(p);
  return out;
}

}  // namespace

TEST(CameraParamsDocs, DocsTableIsTheOneTheServerDocumentGives) {
  // The default config (limits as config/voxel.json), as the docs describe it.
  voxel::ServerConfig config;
  config.bind = "127.0.0.1";
  config.port = 0;
  config.datasets = "";
  config.log_level = "off";
  voxel::test::LiveServer server(config);
  auto c = server.client();
  auto res = c.Get("/v1/openapi.json");
  ASSERT_TRUE(res);
  const auto doc = parse_json(res->body);
  const std::string expected = expected_table(doc);
  const std::string docs = read_file(std::string(VOXEL_SOURCE_DIR) + "/docs/api.md");
  const std::string begin = "<!-- camera-params:begin (checked by tests/server/camera_params_test.cpp) -->\n";
  const std::string end = "<!-- camera-params:end -->";
  const auto b = docs.find(begin), e = docs.find(end);
  ASSERT_NE(b, std::string::npos) << "docs/api.md lacks the marker " << begin;
  ASSERT_NE(e, std::string::npos);
  const std::string actual = docs.substr(b + begin.size(), e - b - begin.size());
  EXPECT_EQ(actual, expected) << "docs/api.md's table differs from the server; the table should read:\n" << expected;
}

TEST_F(CameraParams, EveryParameterHasItsVoxelRenderFlag) {
  auto c = client();
  const auto doc = parse_json(c.Get("/v1/openapi.json")->body);
  const std::string help = voxel_render_help();
  for (const auto& p : doc["paths"]["/v1/render"]["get"]["parameters"]) {
    if (!p.contains("x-voxel-flag")) continue;
    std::string flag = p["x-voxel-flag"];
    flag = flag.substr(0, flag.find(' '));
    EXPECT_NE(help.find(flag), std::string::npos) << flag << " missing from voxel render --help";
  }
}

TEST_F(CameraParams, DocumentedDefaultsAreTheServersDefaults) {
  auto c = client();
  const auto doc = parse_json(c.Get("/v1/openapi.json")->body);
  const std::string base = "/v1/render?dataset=hills&x=150&y=190&alt=150";
  auto plain = c.Get(base.c_str());
  ASSERT_TRUE(plain);
  ASSERT_EQ(plain->status, 200) << plain->body;
  const std::string etag = plain->get_header_value("ETag");
  int checked = 0;
  for (const auto& p : doc["paths"]["/v1/render"]["get"]["parameters"]) {
    if (!p["schema"].contains("default")) continue;
    const auto& d = p["schema"]["default"];
    const std::string value = d.is_string()    ? d.get<std::string>()
                              : d.is_boolean() ? std::string(d.get<bool>() ? "true" : "false")
                                               : number(d.get<double>());
    const std::string q = base + "&" + p["name"].get<std::string>() + "=" + value;
    auto r = c.Get(q.c_str(), {{"If-None-Match", etag}});
    ASSERT_TRUE(r) << q;
    EXPECT_EQ(r->status, 304) << q << ": the documented default is not the server's";
    ++checked;
  }
  EXPECT_GE(checked, 9);
}
