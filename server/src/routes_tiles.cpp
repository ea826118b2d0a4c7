// Web maps: GET /v1/datasets/{name}/tiles/{z}/{x}/{y}.png (the colour as XYZ tiles),
// GET /v1/datasets/{name}/terrain-rgb/{z}/{x}/{y}.png (Mapbox Terrain-RGB heights) and
// GET /v1/datasets/{name}/tilejson.json (TileJSON 3.0.0 of either: ?layer=tiles|terrain-rgb).
// Tiles are pure functions of the dataset's version: strong ETags, If-None-Match -> 304, the
// views' Cache-Control; the warp runs under the interactive lane and the server-wide render gate.
// Registered before /v1/datasets/{name}, whose pattern would take them.
#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>

#include "dataset_bounds.hpp"
#include "etag.hpp"
#include "http_error.hpp"
#include "router.hpp"
#include "tile_warp.hpp"
#include "voxel/codec/png.hpp"
#include "voxel/core/error.hpp"
#include "voxel/render/quality.hpp"

namespace voxel::server {
namespace {

using nlohmann::json;

// The dataset's lon/lat box clamped to Web Mercator's latitudes; 404 for a dataset without one.
LonLatBox web_bounds(const DatasetEntry& d) {
  const json box = d.georef ? lonlat_bounds(d) : json(nullptr);
  if (box.is_null())
    throw HttpError(
        404, "name",
        "dataset \"" + d.name + "\" has no georeference (manifest crs and geotransform), so it has no web-map tiles");
  return {box["west"].get<double>(), std::max(box["south"].get<double>(), -kMaxLatitude), box["east"].get<double>(),
          std::min(box["north"].get<double>(), kMaxLatitude)};
}

// minzoom: the dataset fits in about one tile; maxzoom: a tile pixel is no larger than a cell.
std::pair<int, int> zoom_range(const DatasetEntry& d, const LonLatBox& b) {
  const TerrainInfo& info = d.terrain->info();
  const double lat = std::clamp((b.south + b.north) / 2, -kMaxLatitude, kMaxLatitude);
  const int maxzoom = zoom_for_cell_size(info.cell_size_m, lat);
  const int minzoom = std::min(maxzoom, zoom_for_extent(std::max(info.width, info.height) * info.cell_size_m, lat));
  return {minzoom, maxzoom};
}

// A path segment as a decimal integer in [lo, hi]: 400 naming `param` otherwise.
int path_integer(const std::string& text, const char* param, int lo, int hi) {
  const bool digits = !text.empty() && text.size() <= 9 &&
                      std::all_of(text.begin(), text.end(), [](char c) { return c >= '0' && c <= '9'; });
  const long v = digits ? std::stol(text) : -1;
  if (!digits || v < lo || v > hi)
    throw HttpError(400, param,
                    "\"" + printable(text.substr(0, 32)) + "\" is not an integer in [" + std::to_string(lo) + ", " +
                        std::to_string(hi) + "]");
  return int(v);
}

[[noreturn]] void refuse_busy(ServerContext& ctx, httplib::Response& res, const std::string& what) {
  ctx.metrics.count_rejected();
  res.set_header("Retry-After", "1");
  throw HttpError(503, "", "server busy: " + what + "; retry after 1 s");
}

bool answered_by_etag(ServerContext& ctx, const httplib::Request& req, httplib::Response& res,
                      const std::string& canonical, const TerrainInfo& info) {
  const std::string etag = strong_etag(canonical, info.version, ctx.render_settings());
  res.set_header("ETag", etag);
  res.set_header("Cache-Control", "public, max-age=" + std::to_string(ctx.config.cache_max_age_s));
  if (req.has_header("If-None-Match") && if_none_match_matches(req.get_header_value("If-None-Match"), etag)) {
    res.status = 304;
    return true;
  }
  return false;
}

void tile(ServerContext& ctx, const httplib::Request& req, httplib::Response& res, TileLayer layer) {
  const auto arrival = std::chrono::steady_clock::now();
  QueryReader q(req.params, req.target);
  q.refuse_unknown();
  auto d = ctx.catalog->get(req.matches[1].str(), "name");
  const LonLatBox bounds = web_bounds(*d);
  const auto [minzoom, maxzoom] = zoom_range(*d, bounds);
  const int z = path_integer(req.matches[2].str(), "z", 0, maxzoom);
  const int last = (1 << z) - 1;
  const int x = path_integer(req.matches[3].str(), "x", 0, last);
  const int y = path_integer(req.matches[4].str(), "y", 0, last);
  const std::string where = std::to_string(z) + "/" + std::to_string(x) + "/" + std::to_string(y);
  const char* kind = layer == TileLayer::color ? "tiles" : "terrain-rgb";
  // Outside the TileJSON bounds there is no tile (TileJSON clients do not ask for one there).
  if (!tiles_covering(bounds, z).contains(x, y))
    throw HttpError(404, "", std::string(kind) + " " + where + " is outside dataset \"" + d->name + "\"");
  // "tiles/1": the warp (bilinear, exact transformer, level choice) and RGBA libpng encoding.
  if (answered_by_etag(ctx, req, res, std::string(kind) + "/1|" + where, d->terrain->info())) return;

  const LaneConfig& lane = ctx.config.lanes.interactive;
  const auto deadline = arrival + std::chrono::milliseconds(lane.deadline_ms);
  auto lane_permit =
      ctx.interactive.try_enter(ServerContext::render_cost(quality_preset("fast"), kTilePixels, kTilePixels), deadline);
  if (!lane_permit) refuse_busy(ctx, res, "the interactive lane is full and its wait queue too");
  auto permit = ctx.gate.try_enter(1, deadline);
  if (!permit)
    refuse_busy(
        ctx, res,
        std::to_string(ctx.config.limits.max_concurrent_renders) + " renders running and the wait queue is full");
  std::optional<TilePixels> pixels;
  try {
    pixels = warp_tile(*d, bounds, layer, z, x, y);
  } catch (const Error& e) {
    if (ctx.catalog->is_data_file(e.subject())) throw;  // a broken tile file: the wrapper's answer
    throw HttpError(500, "", std::string("cannot make ") + kind + " " + where + ": " + e.what());
  }
  permit.reset();
  lane_permit.reset();
  if (!pixels) throw HttpError(404, "", std::string(kind) + " " + where + " holds no data of \"" + d->name + "\"");
  const std::vector<std::uint8_t> rgba = layer == TileLayer::color ? pixels->rgba : terrain_rgb(pixels->height_m);
  const auto png = codec::encode_png_rgba(kTilePixels, kTilePixels, rgba.data(), std::min(ctx.png.level, 9));
  res.set_header("X-Voxel-Level", std::to_string(pixels->level));
  res.set_content(reinterpret_cast<const char*>(png.data()), png.size(), "image/png");
}

// The base URL of the request as the client addressed it (Host), or "" (relative) without one.
std::string base_url(const httplib::Request& req) {
  if (!req.has_header("Host")) return "";
  const std::string host = req.get_header_value("Host");
  const bool ok = !host.empty() && host.size() <= 255 && std::all_of(host.begin(), host.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '-' || c == ':' || c == '[' || c == ']' ||
           c == '_';
  });
  if (!ok) throw HttpError(400, "Host", "\"" + printable(host.substr(0, 64)) + "\" is not a host[:port]");
  const bool https = req.has_header("X-Forwarded-Proto") && req.get_header_value("X-Forwarded-Proto") == "https";
  return (https ? "https://" : "http://") + host;
}

void tilejson(ServerContext& ctx, const httplib::Request& req, httplib::Response& res) {
  QueryReader q(req.params, req.target);
  const std::string layer = q.text("layer").value_or("tiles");
  q.refuse_unknown();
  if (layer != "tiles" && layer != "terrain-rgb")
    throw HttpError(400, "layer", "\"" + printable(layer.substr(0, 32)) + "\" is not one of tiles, terrain-rgb");
  auto d = ctx.catalog->get(req.matches[1].str(), "name");
  const LonLatBox b = web_bounds(*d);
  const auto [minzoom, maxzoom] = zoom_range(*d, b);
  const std::string base = base_url(req);
  if (answered_by_etag(ctx, req, res, "tilejson/1|" + layer + "|" + base, d->terrain->info())) return;
  const int centre_zoom = std::min(maxzoom, minzoom + 1);
  json j = {{"tilejson", "3.0.0"},
            {"name", d->name + (layer == "tiles" ? "" : " (terrain-rgb)")},
            {"scheme", "xyz"},
            {"tiles", {base + "/v1/datasets/" + d->name + "/" + layer + "/{z}/{x}/{y}.png"}},
            {"bounds", {b.west, b.south, b.east, b.north}},
            {"center", {(b.west + b.east) / 2, (b.south + b.north) / 2, centre_zoom}},
            {"minzoom", minzoom},
            {"maxzoom", maxzoom}};
  if (layer == "terrain-rgb") j["encoding"] = "mapbox";
  res.set_content(j.dump() + "\n", "application/json");
}

}  // namespace

void add_tile_routes(Router& router) {
  ServerContext& ctx = router.context();
  router.get("/v1/datasets/{name}/tiles/{z}/{x}/{y}.png", R"(/v1/datasets/([^/]+)/tiles/([^/]+)/([^/]+)/([^/]+)\.png)",
             [&ctx](const httplib::Request& req, httplib::Response& res) { tile(ctx, req, res, TileLayer::color); });
  router.get("/v1/datasets/{name}/terrain-rgb/{z}/{x}/{y}.png",
             R"(/v1/datasets/([^/]+)/terrain-rgb/([^/]+)/([^/]+)/([^/]+)\.png)",
             [&ctx](const httplib::Request& req, httplib::Response& res) { tile(ctx, req, res, TileLayer::height); });
  router.get("/v1/datasets/{name}/tilejson.json", R"(/v1/datasets/([^/]+)/tilejson\.json)",
             [&ctx](const httplib::Request& req, httplib::Response& res) { tilejson(ctx, req, res); });
}

}  // namespace voxel::server
