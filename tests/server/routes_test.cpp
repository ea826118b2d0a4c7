// The other routes against a real server: datasets, health, readiness, metrics, OpenAPI, unknown
// routes, structured logs.
#include <gtest/gtest.h>

#include <regex>
#include <set>
#include <sstream>

#include "http_fixture.hpp"
#include "metrics_probe.hpp"
#include "voxel/render/camera.hpp"

using voxel::test::expect_json_error;
using voxel::test::hills_query;
using voxel::test::metric;
using voxel::test::parse_json;

class Routes : public voxel::test::HttpSuite {};

TEST_F(Routes, DatasetsAreListedAndDescribed) {
  auto c = client();
  auto list = c.Get("/v1/datasets");
  ASSERT_TRUE(list);
  ASSERT_EQ(list->status, 200);
  auto j = parse_json(list->body);
  ASSERT_EQ(j["datasets"].size(), 1u) << list->body;
  EXPECT_EQ(j["datasets"][0]["name"], "hills");
  auto one = c.Get("/v1/datasets/hills");
  ASSERT_TRUE(one);
  ASSERT_EQ(one->status, 200);
  auto d = parse_json(one->body);
  EXPECT_EQ(d["width"], 300);
  EXPECT_EQ(d["height"], 200);
  EXPECT_EQ(d["levels"], 2);
  EXPECT_EQ(d["periodic"], false);
  EXPECT_EQ(d["height_range_m"]["max"], 120.0);
  EXPECT_TRUE(d["bounds"].is_null());  // not georeferenced
  EXPECT_FALSE(d["version"].get<std::string>().empty());
}

TEST_F(Routes, BadDatasetNamesAreRefusedNeverResolved) {
  auto c = client();
  expect_json_error(c.Get("/v1/datasets/nope"), 404, "name", "unknown");
  expect_json_error(c.Get("/v1/datasets/..%2F..%2Fetc%2Fpasswd"), 400, "name", "traversal");
  expect_json_error(c.Get("/v1/datasets/hills%2F..%2Fhills"), 400, "name", "slash");
  expect_json_error(c.Get("/v1/datasets/a/b"), 400, "name", "raw slash");
  expect_json_error(c.Get("/v1/datasets/.hidden"), 400, "name", "dot file");
  expect_json_error(c.Get("/v1/datasets/hills?x=1"), 400, "x", "unknown parameter");
}

TEST_F(Routes, UnknownRoutesAndMethodsAreJson404) {
  auto c = client();
  expect_json_error(c.Get("/v2/render"), 404, "", "unknown path");
  expect_json_error(c.Get("/v1/renderx"), 404, "", "prefix");
  expect_json_error(c.Post("/v1/render", "", "text/plain"), 404, "", "wrong method");
}

TEST_F(Routes, HealthAndReadiness) {
  auto c = client();
  auto h = c.Get("/healthz");
  auto r = c.Get("/readyz");
  ASSERT_TRUE(h && r);
  EXPECT_EQ(h->status, 200);
  EXPECT_EQ(r->status, 200);
  EXPECT_EQ(parse_json(r->body)["status"], "ready");
}

TEST_F(Routes, MetricsCountRequestsByRouteAndStatus) {
  auto c = client();
  const std::string ok = "voxel_http_requests_total{route=\"/v1/render\",status=\"200\"}";
  const std::string bad = "voxel_http_requests_total{route=\"/v1/render\",status=\"400\"}";
  auto before = c.Get("/metrics");
  ASSERT_TRUE(before);
  EXPECT_EQ(before->get_header_value("Content-Type"), "text/plain; version=0.0.4; charset=utf-8");
  double ok0 = std::max(0.0, metric(before->body, ok)), bad0 = std::max(0.0, metric(before->body, bad));
  double renders0 = std::max(0.0, metric(before->body, "voxel_render_duration_seconds_count"));
  for (int i = 0; i < 3; ++i) ASSERT_EQ(c.Get(hills_query("&fov=" + std::to_string(70 + i)).c_str())->status, 200);
  ASSERT_EQ(c.Get(hills_query("&fov=500").c_str())->status, 400);
  auto after = c.Get("/metrics");
  ASSERT_TRUE(after);
  EXPECT_EQ(metric(after->body, ok), ok0 + 3);
  EXPECT_EQ(metric(after->body, bad), bad0 + 1);
  EXPECT_EQ(metric(after->body, "voxel_render_duration_seconds_count"), renders0 + 3);
  EXPECT_GE(metric(after->body, "voxel_http_request_duration_seconds_bucket{route=\"/v1/render\",le=\"+Inf\"}"), 4);
  EXPECT_GT(metric(after->body, "voxel_tile_cache_misses_total"), 0);
  EXPECT_GT(metric(after->body, "voxel_tile_cache_hits_total"), 0);
  EXPECT_GT(metric(after->body, "voxel_tile_cache_bytes"), 0);
  EXPECT_EQ(metric(after->body, "voxel_tile_cache_budget_bytes"), 64.0 * 1024 * 1024);
  // Every line is a comment or "name{labels} number".
  std::istringstream in(after->body);
  std::string line;
  std::regex sample(R"(^[a-z_]+(\{[a-z_]+="[^"]*"(,[a-z_]+="[^"]*")*\})? [-+0-9.e]+(Inf)?$)");
  while (std::getline(in, line))
    if (line[0] != '#') {
      EXPECT_TRUE(std::regex_match(line, sample)) << line;
    }
}

TEST_F(Routes, OpenApiDescribesExactlyTheRealRoutes) {
  auto c = client();
  auto res = c.Get("/v1/openapi.json");
  ASSERT_TRUE(res);
  ASSERT_EQ(res->status, 200);
  auto doc = parse_json(res->body);
  EXPECT_EQ(doc["openapi"], "3.0.3");
  std::set<std::string> documented, registered;
  for (auto& [path, ops] : doc["paths"].items())
    for (auto& [method, op] : ops.items()) {
      std::string m = method;
      for (auto& ch : m) ch = char(std::toupper(ch));
      documented.insert(m + " " + path);
    }
  for (auto& r : server_->server().routes()) registered.insert(r.method + " " + r.path);
  EXPECT_EQ(documented, registered);
  // Every documented route answers on the real server (a route, not the unknown-route 404).
  for (const auto& route : documented) {
    auto space = route.find(' ');
    std::string method = route.substr(0, space), path = route.substr(space + 1);
    path = std::regex_replace(path, std::regex(R"(\{name\})"), "hills");
    if (path == "/v1/render") path = hills_query();
    if (path.size() > 6 && path.substr(path.size() - 6) == "/point") path += "?x=10&y=10";
    // Web-map tiles need a georeference, which hills has not: the route answers 404 naming it
    // (tests/server/tiles_test.cpp has them on a georeferenced dataset).
    const bool web_map = path.find("{z}") != std::string::npos || path.find("tilejson") != std::string::npos;
    path = std::regex_replace(path, std::regex(R"(\{z\}/\{x\}/\{y\})"), "0/0/0");
    auto r =
        method == "GET" ? c.Get(path.c_str()) : c.Post((path + "?dataset=hills").c_str(), "{}", "application/json");
    ASSERT_TRUE(r) << route;
    EXPECT_EQ(r->body.find("no route"), std::string::npos) << route << ": " << r->body;
    if (web_map) {
      EXPECT_EQ(r->status, 404) << route;
      EXPECT_NE(r->body.find("no georeference"), std::string::npos) << route << ": " << r->body;
    } else if (method == "GET") {
      EXPECT_EQ(r->status, 200) << route;
    }
  }
  // Every render parameter the server reads is documented.
  std::set<std::string> params;
  for (auto& p : doc["paths"]["/v1/render"]["get"]["parameters"]) params.insert(p["name"]);
  for (const char* p : {"dataset", "x", "y", "lat", "lon", "alt", "alt_ref", "heading", "pitch", "fov", "width",
                        "height", "distance", "quality", "sky", "fog", "format"})
    EXPECT_TRUE(params.count(p)) << p;
}

TEST_F(Routes, ViewerPageIsServed) {
  auto c = client();
  auto res = c.Get("/");
  ASSERT_TRUE(res);
  ASSERT_EQ(res->status, 200);
  EXPECT_EQ(res->get_header_value("Content-Type"), "text/html; charset=utf-8");
  EXPECT_NE(res->body.find("<canvas id=\"view\""), std::string::npos);
  EXPECT_NE(res->body.find("/v1/render?"), std::string::npos);
  // The viewer starts at the server's camera defaults, written in from the parameter table.
  const std::string begin = "/*camera-defaults*/";
  const std::size_t a = res->body.find(begin), b = res->body.find("/*end*/", a);
  ASSERT_NE(a, std::string::npos);
  ASSERT_NE(b, std::string::npos);
  const std::string text = res->body.substr(a + begin.size(), b - a - begin.size());
  // The server's JSON has no spaces; the page's fallback for file:// does: so this was written in.
  EXPECT_EQ(text.find(' '), std::string::npos) << text;
  const auto defaults = nlohmann::json::parse(text);
  const voxel::Camera cam;
  EXPECT_EQ(defaults.at("fov").get<double>(), cam.fov_deg);
  EXPECT_EQ(defaults.at("distance").get<double>(), cam.distance);
  EXPECT_EQ(defaults.at("heading").get<double>(), cam.heading_deg);
  EXPECT_EQ(defaults.at("pitch").get<double>(), cam.pitch_deg);
}

TEST(Logs, OneJsonLinePerRequestWithStatusAndTime) {
  voxel::test::TempDir dir;
  voxel::test::write_hills_datasets(dir);
  std::ostringstream log;
  auto config = voxel::test::test_config(dir / "datasets");
  config.log_level = "info";
  {
    voxel::test::LiveServer server(config, &log);
    auto c = server.client();
    ASSERT_EQ(c.Get(hills_query().c_str())->status, 200);
    ASSERT_EQ(c.Get("/v1/render?dataset=hills&x=oops")->status, 400);
    ASSERT_EQ(c.Get("/missing")->status, 404);
    server.stop();
  }
  std::istringstream in(log.str());
  std::string line;
  std::vector<nlohmann::json> requests;
  while (std::getline(in, line)) {
    auto j = parse_json(line);
    ASSERT_TRUE(j.is_object()) << line;
    EXPECT_TRUE(j.contains("ts") && j.contains("level")) << line;
    if (j["msg"] == "request" && j["path"] != "/healthz") requests.push_back(j);
  }
  ASSERT_EQ(requests.size(), 3u) << log.str();
  EXPECT_EQ(requests[0]["status"], 200);
  EXPECT_EQ(requests[0]["route"], "/v1/render");
  EXPECT_GT(requests[0]["ms"].get<double>(), 0);
  EXPECT_EQ(requests[1]["status"], 400);
  EXPECT_EQ(requests[1]["level"], "warn");
  EXPECT_EQ(requests[1]["error"]["param"], "x");
  EXPECT_EQ(requests[2]["status"], 404);
  EXPECT_EQ(requests[2]["route"], "unmatched");
}
