// GET /v1/datasets and /v1/datasets/{name}: what can be rendered, and where it is on Earth.
#include <algorithm>
#include <cmath>

#include "dataset_bounds.hpp"
#include "http_error.hpp"
#include "router.hpp"
#include "voxel/core/error.hpp"
#include "voxel/render/suggested_camera.hpp"

namespace voxel::server {
namespace {

using nlohmann::json;

json summary(const DatasetEntry& d) {
  const TerrainInfo& info = d.terrain->info();
  return {{"name", d.name},
          {"kind", d.kind},
          {"width", info.width},
          {"height", info.height},
          {"periodic", info.periodic},
          {"georeferenced", d.georef.has_value()},
          // Deprecated (issue 29): the old name of georeferenced, said "geographic" of a UTM grid.
          // Kept for one release; docs/api.md and the OpenAPI document mark it so.
          {"geographic", d.georef.has_value()}};
}

json details(const DatasetEntry& d) {
  const TerrainInfo& info = d.terrain->info();
  json j = summary(d);
  j["levels"] = info.levels;
  j["tile_size"] = info.tile_size;
  j["cell_size_m"] = info.cell_size_m;
  j["height_range_m"] = {{"min", info.min_m}, {"max", info.max_m}};
  j["version"] = info.version;
  j["bounds"] = lonlat_bounds(d);
  // A compound CRS (issue 26) answers its horizontal code as `epsg` and its vertical one beside it.
  j["epsg"] = nullptr;
  j["vertical_epsg"] = nullptr;
  if (d.manifest && d.manifest->extra.contains("crs") && d.manifest->extra["crs"].is_object()) {
    const json& crs = d.manifest->extra["crs"];
    auto code = [&](const char* key) { return crs.contains(key) && crs[key].is_number_integer() ? crs[key] : json(); };
    j["epsg"] = code("epsg");
    if (!code("vertical_epsg").is_null()) {
      j["epsg"] = code("horizontal_epsg");
      j["vertical_epsg"] = code("vertical_epsg");
    }
  }
  // The unit the source heights were in and its factor to metres; null when not recorded (map
  // pairs, datasets made before the unit was recorded).
  j["unit"] = nullptr;
  if (d.manifest && d.manifest->extra.contains("elevation")) {
    const json& e = d.manifest->extra["elevation"];
    if (e.is_object() && e.contains("source_unit") && e["source_unit"].is_string() && e.contains("unit_factor") &&
        e["unit_factor"].is_number())
      j["unit"] = {{"source_unit", e["source_unit"]},
                   {"unit_factor", e["unit_factor"]},
                   {"from", e.contains("unit_from") ? e["unit_from"] : json()}};
  }
  // Nodata (issue 10): null when the dataset has none (map pairs, fully filled DEMs).
  if (d.manifest && d.manifest->nodata_code)
    j["nodata"] = {{"code", *d.manifest->nodata_code},
                   {"samples", d.manifest->nodata_samples},
                   {"as", d.manifest->nodata_as},
                   {"voids_filled", d.manifest->voids_filled}};
  else
    j["nodata"] = nullptr;
  // The one default camera: GET /v1/render without x/y/alt and `voxel render` without a position
  // use it too (voxel/render/suggested_camera.hpp).
  const SuggestedCamera sc = suggested_camera(info);
  j["suggested_camera"] = {{"x", sc.x},
                           {"y", sc.y},
                           {"alt", sc.alt_m},
                           {"heading", sc.heading_deg},
                           {"pitch", sc.pitch_deg},
                           {"distance", sc.distance}};
  return j;
}

}  // namespace

void add_dataset_routes(Router& router) {
  ServerContext& ctx = router.context();
  router.get("/v1/datasets", "/v1/datasets", [&ctx](const httplib::Request& req, httplib::Response& res) {
    QueryReader(req.params, req.target).refuse_unknown();
    // An empty list would say "no datasets here"; the truth is "cannot tell".
    if (auto problem = ctx.catalog->folder_problem(); !problem.empty()) throw HttpError(503, "", problem);
    json list = json::array();
    for (const auto& name : ctx.catalog->names()) {
      try {
        list.push_back(summary(*ctx.catalog->get(name)));
      } catch (const HttpError& e) {
        // A broken dataset is reported, not hidden, and does not break the list.
        list.push_back({{"name", name}, {"error", e.what()}});
      }
    }
    res.set_header("Cache-Control", "no-cache");
    res.set_content(json{{"datasets", list}}.dump() + "\n", "application/json");
  });
  // (.+) rather than ([^/]+): a name with '/' must be refused with 400, not fall through to 404.
  router.get("/v1/datasets/{name}", R"(/v1/datasets/(.+))",
             [&ctx](const httplib::Request& req, httplib::Response& res) {
               QueryReader(req.params, req.target).refuse_unknown();
               auto d = ctx.catalog->get(req.matches[1].str(), "name");
               res.set_header("Cache-Control", "no-cache");
               res.set_content(details(*d).dump() + "\n", "application/json");
             });
}

}  // namespace voxel::server
