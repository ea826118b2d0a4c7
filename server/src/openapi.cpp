// The OpenAPI 3.0 description of the API, served at GET /v1/openapi.json. A test checks that its
// paths are exactly the registered routes and that each answers on a real server.
#include "router.hpp"

namespace voxel::server {
namespace {

using nlohmann::json;

json param(const std::string& name, const std::string& type, const std::string& description, bool required = false) {
  return {{"name", name}, {"in", "query"}, {"required", required}, {"description", description},
          {"schema", {{"type", type}}}};
}

json error_response(const std::string& description) {
  return {{"description", description},
          {"content", {{"application/json", {{"schema", {{"$ref", "#/components/schemas/Error"}}}}}}}};
}

json json_response(const std::string& description) {
  return {{"description", description}, {"content", {{"application/json", {{"schema", {{"type", "object"}}}}}}}};
}

json render_operation() {
  json params = json::array({
      param("dataset", "string", "Dataset folder name or configured map pair name.", true),
      param("x", "number", "Camera x in map cells (east); with y, instead of lat/lon."),
      param("y", "number", "Camera y in map cells (south)."),
      param("lat", "number", "Camera latitude, WGS 84 degrees [-90, 90]; with lon, instead of x/y."),
      param("lon", "number", "Camera longitude, WGS 84 degrees [-180, 180]."),
      param("alt", "number", "Camera altitude in metres.", true),
      param("alt_ref", "string", "msl (default): above the vertical datum; agl: above the ground below."),
      param("heading", "number", "Degrees clockwise from north (grid north for x/y, true north for lat/lon). Default 0."),
      param("pitch", "number", "Degrees, positive looks up, (-90, 90). Default 0."),
      param("fov", "number", "Horizontal field of view, degrees (0, 180). Default 90."),
      param("width", "integer", "Image width in pixels, 1..limits.max_width. Default 640."),
      param("height", "integer", "Image height in pixels, 1..limits.max_height. Default 480."),
      param("distance", "number", "Draw distance in cells, (0, limits.max_distance]. Default 1000."),
      param("quality", "string", "fast, balanced (default), high or reference; given a second time as a number 1..100, the JPEG/WebP quality (quality=fast&quality=85)."),
      param("sky", "string", "Flat sky colour RRGGBB; default: the sky gradient."),
      param("fog", "number", "Fog distance in cells (> 0); default: no fog."),
      param("format", "string", "png, jpeg or webp: the view (absent: the Accept header, else output.default_format); depth: 16-bit grey PNG, code = depth / distance * 65534, 65535 = sky."),
  });
  return {{"summary", "Render one view as PNG"},
          {"parameters", params},
          {"responses",
           {{"200", {{"description", "The view (or its depth)"}, {"content", {{"image/png", {{"schema", {{"type", "string"}, {"format", "binary"}}}}}}}}},
            {"304", {{"description", "Not modified (If-None-Match matched the strong ETag)"}}},
            {"400", error_response("A parameter is missing, repeated, not a number or out of range")},
            {"404", error_response("Unknown dataset")},
            {"413", error_response("Over a server limit (width, height, pixels, distance)")},
            {"503", error_response("Every render slot is busy; see Retry-After")}}}};
}

json simple_get(const std::string& summary, const std::string& content_type) {
  return {{"summary", summary},
          {"responses", {{"200", {{"description", summary}, {"content", {{content_type, {{"schema", {{"type", content_type == "application/json" ? "object" : "string"}}}}}}}}}}}};
}

}  // namespace

json openapi_document() {
  json paths;
  paths["/v1/render"]["get"] = render_operation();
  paths["/v1/datasets"]["get"] = {{"summary", "List datasets"}, {"responses", {{"200", json_response("{\"datasets\": [...]}")}}}};
  paths["/v1/datasets/{name}"]["get"] = {
      {"summary", "Describe one dataset: size, levels, lon/lat bounds, height range, periodic"},
      {"parameters", json::array({{{"name", "name"}, {"in", "path"}, {"required", true}, {"schema", {{"type", "string"}}}}})},
      {"responses", {{"200", json_response("The dataset")}, {"400", error_response("Malformed name")}, {"404", error_response("Unknown dataset")}}}};
  paths["/v1/flyover"]["post"] = {
      {"summary", "Render a flyover spec (docs/flyover.md) as a streamed ZIP of PNG frames"},
      {"parameters", json::array({param("dataset", "string", "Dataset name.", true),
                                  param("frames", "string", "Inclusive 0-based frame range A-B; default all.")})},
      {"requestBody", {{"required", true}, {"content", {{"application/json", {{"schema", {{"type", "object"}}}}}}}}},
      {"responses", {{"200", {{"description", "ZIP of frame_NNNNN.png and frames.json"}, {"content", {{"application/zip", {{"schema", {{"type", "string"}, {"format", "binary"}}}}}}}}},
                     {"400", error_response("Bad spec (param is the JSON pointer)")},
                     {"408", error_response("Body too slow")},
                     {"413", error_response("Body, frames or frame size over a limit")},
                     {"503", error_response("Busy; see Retry-After")}}}};
  paths["/healthz"]["get"] = simple_get("Liveness", "application/json");
  paths["/readyz"]["get"] = {{"summary", "Readiness (503 while starting or draining)"},
                             {"responses", {{"200", json_response("Ready")}, {"503", json_response("Not ready")}}}};
  paths["/metrics"]["get"] = simple_get("Prometheus metrics (text format 0.0.4)", "text/plain");
  paths["/v1/openapi.json"]["get"] = simple_get("This document", "application/json");
  paths["/"]["get"] = simple_get("The web viewer", "text/html");
  json error_schema = {
      {"type", "object"},
      {"required", {"error"}},
      {"properties",
       {{"error",
         {{"type", "object"},
          {"required", {"status", "param", "message"}},
          {"properties", {{"status", {{"type", "integer"}}}, {"param", {{"type", "string"}, {"nullable", true}}}, {"message", {{"type", "string"}}}}}}}}}};
  return {{"openapi", "3.0.3"},
          {"info", {{"title", "voxel render service"}, {"version", VOXEL_VERSION}}},
          {"paths", paths},
          {"components", {{"schemas", {{"Error", error_schema}}}}}};
}

void add_openapi_route(Router& router) {
  router.get("/v1/openapi.json", "/v1/openapi.json", [](const httplib::Request&, httplib::Response& res) {
    res.set_header("Cache-Control", "public, max-age=60");
    res.set_content(openapi_document().dump(2) + "\n", "application/json");
  });
}

}  // namespace voxel::server
