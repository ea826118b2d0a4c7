// The OpenAPI 3.0 description of the API, served at GET /v1/openapi.json. A test checks that its
// paths are exactly the registered routes and that each answers on a real server; another runs
// `redocly lint` (recommended rules) on it; the render parameters come from the
// parameter table (voxel/render/params.hpp).
#include "router.hpp"
#include "voxel/config/config.hpp"
#include "voxel/render/params.hpp"

namespace voxel::server {
namespace {

using nlohmann::json;

json ref(const std::string& schema) { return {{"$ref", "#/components/schemas/" + schema}}; }

json query(const std::string& name, json schema, const std::string& description, bool required = false) {
  return {{"name", name}, {"in", "query"}, {"required", required}, {"description", description}, {"schema", schema}};
}

json name_param() {
  return {{"name", "name"},
          {"in", "path"},
          {"required", true},
          {"description", "Dataset name (1-128 of A-Z a-z 0-9 . _ -)."},
          {"schema", {{"type", "string"}, {"pattern", "^[A-Za-z0-9_-][A-Za-z0-9._-]{0,127}$"}}}};
}

json error_response(const std::string& description) {
  return {{"description", description}, {"content", {{"application/json", {{"schema", ref("Error")}}}}}};
}

json json_response(const std::string& description, const std::string& schema) {
  return {{"description", description}, {"content", {{"application/json", {{"schema", ref(schema)}}}}}};
}

json binary_response(const std::string& description, const std::vector<std::string>& types) {
  json content;
  for (const auto& t : types) content[t] = {{"schema", {{"type", "string"}, {"format", "binary"}}}};
  return {{"description", description}, {"content", content}};
}

json operation(const std::string& id, const std::string& tag, const std::string& summary, json responses) {
  return {{"operationId", id}, {"tags", {tag}}, {"summary", summary}, {"responses", responses}};
}

json camera_schema(const RenderParam& p) {
  if (p.type == "boolean") return {{"type", "boolean"}, {"default", p.default_value}};
  if (p.max_count > 0) {  // repeatable (label=...&label=...): an array in form style, exploded
    json item = {{"type", p.type}, {"minLength", 1}};
    if (p.max_length > 0) item["maxLength"] = p.max_length;
    return {{"type", "array"}, {"maxItems", p.max_count}, {"items", item}};
  }
  json s = {{"type", p.type}};
  if (p.max_length > 0) {
    s["minLength"] = 1;
    s["maxLength"] = p.max_length;
  }
  if (p.minimum) s["minimum"] = *p.minimum;
  if (p.maximum) s["maximum"] = *p.maximum;
  if (p.exclusive_minimum) s["exclusiveMinimum"] = true;
  if (p.exclusive_maximum) s["exclusiveMaximum"] = true;
  if (!p.default_value.is_null()) s["default"] = p.default_value;
  if (!p.values.empty()) s["enum"] = p.values;
  if (!p.pattern.empty()) s["pattern"] = p.pattern;
  return s;
}

json path_integer(const std::string& name, const std::string& description) {
  return {{"name", name},
          {"in", "path"},
          {"required", true},
          {"description", description},
          {"schema", {{"type", "integer"}, {"minimum", 0}, {"maximum", 16777215}}}};
}

// Web maps (routes_tiles.cpp): XYZ colour tiles, Terrain-RGB and their TileJSON.
void add_tile_operations(json& paths) {
  const json zxy = json::array(
      {name_param(),
       path_integer("z", "Zoom, 0 to the TileJSON's maxzoom (the zoom whose pixels are no larger than a cell)."),
       path_integer("x", "Column, 0 to 2^z - 1 from the antimeridian eastwards."),
       path_integer("y", "Row, 0 to 2^z - 1 from the north (XYZ, not TMS).")});
  auto tile_op = [&](const std::string& id, const std::string& summary, const std::string& body) {
    json op = operation(id, "maps", summary,
                        {{"200", binary_response(body, {"image/png"})},
                         {"304", {{"description", "Not modified (If-None-Match matched the strong ETag)"}}},
                         {"400", error_response("Malformed name, z out of [0, maxzoom], x or y out of [0, 2^z)")},
                         {"404", error_response("Unknown or ungeoreferenced dataset, or a tile outside its bounds")},
                         {"503", error_response("Every render slot is busy; see Retry-After")}});
    op["parameters"] = zxy;
    return op;
  };
  paths["/v1/datasets/{name}/tiles/{z}/{x}/{y}.png"]["get"] =
      tile_op("mapTile", "A Web Mercator (EPSG:3857) XYZ tile of the dataset's colour",
              "256 x 256 RGBA PNG, bilinear from the matching pyramid level; alpha 0 off the data and on nodata");
  paths["/v1/datasets/{name}/terrain-rgb/{z}/{x}/{y}.png"]["get"] =
      tile_op("terrainRgbTile", "A Mapbox Terrain-RGB tile of the dataset's heights",
              "256 x 256 RGBA PNG: metres = -10000 + (R * 65536 + G * 256 + B) * 0.1; alpha 0 on nodata");
  json tilejson = operation(
      "tileJson", "maps", "TileJSON 3.0.0 of the colour tiles or (layer=terrain-rgb) of the Terrain-RGB tiles",
      {{"200",
        {{"description",
          "tilejson, tiles (absolute URLs from the Host header), bounds, center, minzoom, maxzoom; "
          "encoding mapbox for terrain-rgb"},
         {"content", {{"application/json", {{"schema", {{"type", "object"}}}}}}}}},
       {"304", {{"description", "Not modified"}}},
       {"400", error_response("Malformed name or layer, or a bad Host header")},
       {"404", error_response("Unknown or ungeoreferenced dataset")}});
  tilejson["parameters"] = json::array(
      {name_param(), query("layer", {{"type", "string"}, {"enum", {"tiles", "terrain-rgb"}}, {"default", "tiles"}},
                           "tiles: the colour (a raster source); terrain-rgb: the heights (a raster-dem source).")});
  paths["/v1/datasets/{name}/tilejson.json"]["get"] = tilejson;
  auto script = [](const std::string& id, const std::string& summary, const std::string& type) {
    return operation(
        id, "maps", summary,
        {{"200", {{"description", "The vendored file"}, {"content", {{type, {{"schema", {{"type", "string"}}}}}}}}},
         {"404", error_response("Never: the route exists")}});
  };
  paths["/web/maplibre-gl.js"]["get"] = script(
      "mapLibreScript", "MapLibre GL JS (vendored, BSD-3-Clause), for web maps of the tiles", "application/javascript");
  paths["/web/maplibre-gl.css"]["get"] = script("mapLibreStyle", "MapLibre GL JS's style sheet", "text/css");
}

json render_operation(const ServerConfig& config) {
  json params =
      json::array({query("dataset", {{"type", "string"}}, "Dataset folder name or configured map pair name.", true)});
  for (const RenderParam& p :
       render_params(config.limits.max_width, config.limits.max_height, config.limits.max_distance)) {
    if (!p.http) continue;  // the font: the server's own (output.font)
    json q =
        query(p.name, camera_schema(p), p.description + (p.unit.empty() ? "" : " Unit: " + p.unit + "."), p.required);
    q["x-voxel-flag"] = p.flag;
    q["x-voxel-spec"] = p.spec;
    q["x-voxel-unit"] = p.unit;
    if (!p.field.empty()) q["x-voxel-field"] = p.field;  // the renderer's name in its errors
    params.push_back(q);
  }
  params.push_back(
      query("format",
            {{"type", "string"}, {"enum", {"png", "jpeg", "webp", "depth"}}, {"default", config.output.default_format}},
            "png, jpeg or webp: the view (absent: the Accept header decides, else the default); depth: "
            "16-bit grey PNG, code = depth / distance * 65534, 65535 = sky. The JPEG/WebP quality 1..100 "
            "is `jpeg_quality`."));
  json op = operation("renderView", "render", "Render one view",
                      {{"200", binary_response("The view (or its depth)", {"image/png", "image/jpeg", "image/webp"})},
                       {"304", {{"description", "Not modified (If-None-Match matched the strong ETag)"}}},
                       {"400", error_response("A parameter is missing, repeated, not a number or out of range")},
                       {"404", error_response("Unknown dataset")},
                       {"413", error_response("Over a server limit (width, height, pixels, distance)")},
                       {"503", error_response("Every render slot is busy, or the client went away; see Retry-After")},
                       {"504", error_response("The render passed its lane's deadline; see Retry-After")}});
  // A view that shows nothing is still a 200, with one Warning header per fact (docs/api.md).
  op["responses"]["200"]["headers"]["Warning"] = {
      {"description",
       "Present when the view shows nothing: 199 voxel \"camera below the terrain\" or 199 voxel \"no terrain "
       "in view\" (one header each)"},
      {"schema", {{"type", "string"}}}};
  op["responses"]["200"]["headers"]["X-Voxel-Tolerance"] = {
      {"description",
       "The screen-space tolerance the render worked to, pixels: the tolerance given, or with budget_ms the "
       "largest one its paced sweep used; 0 for a preset's full schedule (no step skipped); exact for "
       "quality=reference"},
      {"schema", {{"type", "string"}}}};
  op["responses"]["200"]["headers"]["X-Voxel-Quality"] = {
      {"description",
       "The preset the render used: quality as given, or the one budget_ms chose when quality was not given"},
      {"schema", {{"type", "string"}}}};
  op["responses"]["200"]["headers"]["X-Voxel-Predicted-Ms"] = {
      {"description",
       "With budget_ms, once the server has rendered this dataset, size and preset: the cost model's time for "
       "the preset and tolerance it chose, ms (the render's own time is X-Voxel-Render-Ms)"},
      {"schema", {{"type", "string"}}}};
  op["parameters"] = params;
  op["x-voxel-max-pixels"] = config.limits.max_pixels;  // width * height (the viewer reads it)
  return op;
}

json flyover_operation(const ServerConfig& config) {
  json op = operation("renderFlyover", "flyover", "Render a flyover spec as a streamed ZIP of PNG frames or one video",
                      {{"200", binary_response("ZIP of frame_NNNNN.png and frames.json, or the video",
                                               {"application/zip", "video/mp4", "video/webm", "image/gif"})},
                       {"400", error_response("Bad spec (param is the JSON pointer of the field) or parameter")},
                       {"404", error_response("Unknown dataset")},
                       {"408", error_response("Body slower than timeouts.body_ms")},
                       {"413", error_response("Body, frames or frame size over a limit")},
                       {"503", error_response("Busy; see Retry-After")}});
  op["parameters"] =
      json::array({query("dataset", {{"type", "string"}}, "Dataset name.", true),
                   query("frames", {{"type", "string"}, {"pattern", "^[0-9]+(-[0-9]+)?$"}},
                         "Inclusive 0-based frame range A-B (or one frame A); default every frame."),
                   query("format", {{"type", "string"}, {"enum", {"zip", "mp4", "webm", "gif"}}, {"default", "zip"}},
                         "zip: PNG frames; mp4: H.264; webm: VP9; gif: a palette per frame.")});
  op["requestBody"] = {{"required", true},
                       {"description", "The flyover spec (docs/flyover.md), at most " +
                                           std::to_string(config.limits.max_body_bytes) + " bytes."},
                       {"content", {{"application/json", {{"schema", ref("FlyoverSpec")}}}}}};
  return op;
}

json schemas() {
  json error_schema = {{"type", "object"},
                       {"required", {"error"}},
                       {"properties",
                        {{"error",
                          {{"type", "object"},
                           {"required", {"status", "param", "message"}},
                           {"properties",
                            {{"status", {{"type", "integer"}, {"minimum", 400}, {"maximum", 599}}},
                             {"param",
                              {{"type", "string"},
                               {"nullable", true},
                               {"description", "The parameter, header or JSON pointer at fault"}}},
                             {"message", {{"type", "string"}}}}}}}}}};
  json summary = {
      {"type", "object"},
      {"required", {"name"}},
      {"properties",
       {{"name", {{"type", "string"}}},
        {"kind", {{"type", "string"}, {"enum", {"dataset", "map_pair"}}}},
        {"width", {{"type", "integer"}, {"minimum", 1}}},
        {"height", {{"type", "integer"}, {"minimum", 1}}},
        {"periodic", {{"type", "boolean"}}},
        {"georeferenced",
         {{"type", "boolean"},
          {"description", "Whether the dataset has a CRS and geotransform (lat/lon work); any CRS, UTM included"}}},
        {"geographic",
         {{"type", "boolean"},
          {"deprecated", true},
          {"description", "Deprecated: the old name of georeferenced, removed in the next release"}}},
        {"error",
         {{"type", "string"}, {"description", "Set instead of the rest for a dataset that cannot be opened"}}}}}};
  json dataset = summary;
  dataset["properties"]["levels"] = {{"type", "integer"}, {"minimum", 1}};
  dataset["properties"]["tile_size"] = {{"type", "integer"}, {"minimum", 1}};
  dataset["properties"]["cell_size_m"] = {{"type", "number"}};
  dataset["properties"]["height_range_m"] = {
      {"type", "object"}, {"properties", {{"min", {{"type", "number"}}}, {"max", {{"type", "number"}}}}}};
  dataset["properties"]["version"] = {{"type", "string"}};
  dataset["properties"]["epsg"] = {
      {"type", "integer"}, {"nullable", true}, {"description", "EPSG code; of the horizontal part for a compound CRS"}};
  dataset["properties"]["vertical_epsg"] = {
      {"type", "integer"}, {"nullable", true}, {"description", "EPSG code of a compound CRS's vertical part"}};
  dataset["properties"]["unit"] = {
      {"type", "object"},
      {"nullable", true},
      {"description", "The unit of the source heights (elevation.source_unit, unit_factor, unit_from)"},
      {"properties",
       {{"source_unit", {{"type", "string"}}},
        {"unit_factor", {{"type", "number"}, {"description", "metres per source unit"}}},
        {"from", {{"type", "string"}, {"nullable", true}}}}}};
  dataset["properties"]["bounds"] = {{"type", "object"},
                                     {"nullable", true},
                                     {"properties",
                                      {{"west", {{"type", "number"}}},
                                       {"south", {{"type", "number"}}},
                                       {"east", {{"type", "number"}}},
                                       {"north", {{"type", "number"}}}}}};
  // The camera GET /v1/render uses without x/y/alt, and the viewer's first view.
  dataset["properties"]["suggested_camera"] = {{"type", "object"},
                                               {"properties",
                                                {{"x", {{"type", "number"}}},
                                                 {"y", {{"type", "number"}}},
                                                 {"alt", {{"type", "number"}}},
                                                 {"heading", {{"type", "number"}}},
                                                 {"pitch", {{"type", "number"}}},
                                                 {"distance", {{"type", "number"}}}}}};
  json point = {
      {"type", "object"},
      {"required", {"dataset", "x", "y", "height_m", "nodata"}},
      {"properties",
       {{"dataset", {{"type", "string"}}},
        {"x", {{"type", "number"}, {"description", "cells"}}},
        {"y", {{"type", "number"}, {"description", "cells"}}},
        {"lat", {{"type", "number"}, {"description", "degrees; georeferenced datasets only"}}},
        {"lon", {{"type", "number"}, {"description", "degrees; georeferenced datasets only"}}},
        {"height_m",
         {{"type", "number"}, {"nullable", true}, {"description", "bilinear ground height, metres; null off the map"}}},
        {"convergence_deg",
         {{"type", "number"},
          {"nullable", true},
          {"description", "grid convergence: true heading = grid heading + this; georeferenced only"}}},
        {"nodata", {{"type", "boolean"}}}}}};
  json health = {
      {"type", "object"},
      {"required", {"status", "instance"}},
      {"properties",
       {{"status", {{"type", "string"}, {"enum", {"ok", "ready", "not ready"}}}}, {"instance", {{"type", "string"}}}}}};
  json spec = {
      {"type", "object"},
      {"description",
       "A flyover spec (docs/flyover.md): keyframes or an orbit path, timing, angles, render settings. Overlays "
       "are drawn in the server's font (output.font): a render.font is refused (400, /render/font)."},
      {"properties",
       {{"keyframes", {{"type", "array"}, {"minItems", 2}, {"items", {{"type", "object"}}}}},
        {"path",
         {{"type", "object"}, {"description", "{\"type\": \"orbit\", \"center\", \"radius_m\", \"alt\", ...}"}}},
        {"fps", {{"type", "number"}, {"minimum", 0}, {"exclusiveMinimum", true}}},
        {"frame_count", {{"type", "integer"}, {"minimum", 2}}},
        {"render", {{"type", "object"}}}}}};
  return {{"Error", error_schema},
          {"DatasetSummary", summary},
          {"DatasetList",
           {{"type", "object"},
            {"required", {"datasets"}},
            {"properties", {{"datasets", {{"type", "array"}, {"items", ref("DatasetSummary")}}}}}}},
          {"Dataset", dataset},
          {"Point", point},
          {"Health", health},
          {"FlyoverSpec", spec}};
}

}  // namespace

json openapi_document(const ServerConfig& config) {
  json paths;
  paths["/v1/render"]["get"] = render_operation(config);
  paths["/v1/datasets"]["get"] = operation("listDatasets", "datasets", "List datasets",
                                           {{"200", json_response("Every dataset and map pair", "DatasetList")},
                                            {"400", error_response("An unknown parameter")}});
  json describe = operation("describeDataset", "datasets", "Describe one dataset: size, levels, bounds, height range",
                            {{"200", json_response("The dataset", "Dataset")},
                             {"400", error_response("Malformed name")},
                             {"404", error_response("Unknown dataset")}});
  describe["parameters"] = json::array({name_param()});
  paths["/v1/datasets/{name}"]["get"] = describe;
  json preview = operation(
      "datasetPreview", "datasets", "The map from straight above (shaded colours), for minimaps",
      {{"200", binary_response("PNG whose longer side is size pixels; header X-Voxel-Cells-Per-Pixel", {"image/png"})},
       {"304", {{"description", "Not modified"}}},
       {"400", error_response("Malformed name or size")},
       {"404", error_response("Unknown dataset")}});
  preview["parameters"] = json::array(
      {name_param(), query("size", {{"type", "integer"}, {"minimum", 16}, {"maximum", 1024}, {"default", 256}},
                           "Pixels on the longer side.")});
  paths["/v1/datasets/{name}/preview.png"]["get"] = preview;
  json point = operation("groundPoint", "datasets", "Ground height at a point (bilinear, metres)",
                         {{"200", json_response("The height, or null with nodata true in a hole of the data", "Point")},
                          {"400", error_response("Missing or bad x/y or lat/lon")},
                          {"404", error_response("Unknown dataset, or a point off a bounded map (the message gives "
                                                 "the dataset's bounds)")}});
  point["parameters"] =
      json::array({name_param(), query("x", {{"type", "number"}}, "Cells (east); with y, instead of lat/lon."),
                   query("y", {{"type", "number"}}, "Cells (south)."),
                   query("lat", {{"type", "number"}, {"minimum", -90}, {"maximum", 90}}, "WGS 84 degrees; with lon."),
                   query("lon", {{"type", "number"}, {"minimum", -180}, {"maximum", 180}}, "WGS 84 degrees.")});
  paths["/v1/datasets/{name}/point"]["get"] = point;
  add_tile_operations(paths);
  paths["/v1/flyover"]["post"] = flyover_operation(config);
  paths["/healthz"]["get"] =
      operation("healthz", "operations", "Liveness",
                {{"200", json_response("Alive", "Health")}, {"404", error_response("Never: the route exists")}});
  paths["/readyz"]["get"] = operation("readyz", "operations", "Readiness (503 while starting or draining)",
                                      {{"200", json_response("Ready", "Health")},
                                       {"404", error_response("Never: the route exists")},
                                       {"503", json_response("Not ready", "Health")}});
  paths["/metrics"]["get"] = operation(
      "metrics", "operations", "Prometheus metrics (text format 0.0.4)",
      {{"200", {{"description", "Metrics"}, {"content", {{"text/plain", {{"schema", {{"type", "string"}}}}}}}}},
       {"404", error_response("Never: the route exists")}});
  paths["/v1/openapi.json"]["get"] = operation(
      "openapi", "operations", "This document",
      {{"200",
        {{"description", "OpenAPI 3.0"}, {"content", {{"application/json", {{"schema", {{"type", "object"}}}}}}}}},
       {"404", error_response("Never: the route exists")}});
  paths["/docs"]["get"] = operation(
      "docs", "operations", "This document rendered for people (Redoc, served locally)",
      {{"200", {{"description", "HTML page"}, {"content", {{"text/html", {{"schema", {{"type", "string"}}}}}}}}},
       {"404", error_response("Never: the route exists")}});
  paths["/docs/redoc.standalone.js"]["get"] = operation(
      "docsScript", "operations", "The Redoc bundle /docs runs (vendored, MIT)",
      {{"200",
        {{"description", "JavaScript"}, {"content", {{"application/javascript", {{"schema", {{"type", "string"}}}}}}}}},
       {"404", error_response("Never: the route exists")}});
  paths["/"]["get"] = operation(
      "viewer", "viewer", "The web viewer",
      {{"200", {{"description", "HTML page"}, {"content", {{"text/html", {{"schema", {{"type", "string"}}}}}}}}},
       {"404", error_response("Never: the route exists")}});
  json tags = json::array({
      {{"name", "render"}, {"description", "Views of a dataset as images"}},
      {{"name", "datasets"}, {"description", "What can be rendered, previews and ground heights"}},
      {{"name", "maps"},
       {"description", "Web maps: XYZ colour tiles, Terrain-RGB and TileJSON for MapLibre and others"}},
      {{"name", "flyover"}, {"description", "Camera paths rendered as frames or videos"}},
      {{"name", "operations"}, {"description", "Health, readiness, metrics and this document"}},
      {{"name", "viewer"}, {"description", "The web page"}},
  });
  return {
      {"openapi", "3.0.3"},
      {"info",
       {{"title", "voxel render service"},
        {"version", VOXEL_VERSION},
        {"description", "Voxel Space terrain views over HTTP (docs/api.md). Public and read-only: no authentication."},
        {"license", {{"name", "MIT"}, {"url", "https://opensource.org/licenses/MIT"}}}}},
      // Relative: the server that served this document (any replica, any port).
      {"servers", json::array({{{"url", "/"}, {"description", "the voxel serve that serves this document"}}})},
      {"security", json::array()},
      {"tags", tags},
      {"paths", paths},
      {"components", {{"schemas", schemas()}}}};
}

json openapi_document() { return openapi_document(ServerConfig{}); }

void add_openapi_route(Router& router) {
  ServerContext& ctx = router.context();
  router.get("/v1/openapi.json", "/v1/openapi.json", [&ctx](const httplib::Request&, httplib::Response& res) {
    res.set_header("Cache-Control", "public, max-age=60");
    res.set_content(openapi_document(ctx.config).dump(2) + "\n", "application/json");
  });
}

}  // namespace voxel::server
