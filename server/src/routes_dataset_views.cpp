// GET /v1/datasets/{name}/preview.png?size=N: the map seen from straight above (its shaded
// colours, area-averaged), for minimaps. GET /v1/datasets/{name}/point?x=&y= or ?lat=&lon=:
// the ground height there. Registered before /v1/datasets/{name}, whose pattern would take them.
#include <algorithm>
#include <cmath>

#include "dataset_bounds.hpp"
#include "etag.hpp"
#include "http_error.hpp"
#include "router.hpp"
#include "voxel/codec/png.hpp"
#include "voxel/core/error.hpp"
#include "voxel/core/number_text.hpp"
#include "voxel/render/render.hpp"

namespace voxel::server {
namespace {

using nlohmann::json;

constexpr int kMinPreview = 16, kMaxPreview = 1024, kDefaultPreview = 256;

// The coarsest level still at least `size` samples on its longer side (level 0 if none is).
int preview_level(const TerrainInfo& info, int size) {
  int k = 0;
  while (k + 1 < info.levels && std::max(info.level_width(k + 1), info.level_height(k + 1)) >= size) ++k;
  return k;
}

// Output w x h over the level's samples: each pixel the mean of the samples in its footprint
// [x0, x1) x [y0, y1), at least one sample (so an output larger than the level repeats samples).
// One source row is read at a time: memory is a row, whatever the level's size.
Image top_down(const Terrain& terrain, int size) {
  const TerrainInfo& info = terrain.info();
  const int k = preview_level(info, size);
  const int lw = info.level_width(k), lh = info.level_height(k);
  const double scale = double(size) / std::max(lw, lh);
  const int w = std::max(1, int(std::lround(lw * scale))), h = std::max(1, int(std::lround(lh * scale)));
  auto span = [](int i, int n, int src) {
    const int a = std::min(src - 1, int(std::int64_t(i) * src / n));
    return std::pair{a, std::max(a + 1, int(std::int64_t(i + 1) * src / n))};
  };
  Image out(w, h);
  std::vector<Rgb> row(static_cast<std::size_t>(lw));
  std::vector<std::uint64_t> sum(static_cast<std::size_t>(w) * 3);
  for (int r = 0; r < h; ++r) {
    const auto [y0, y1] = span(r, h, lh);
    std::fill(sum.begin(), sum.end(), 0);
    for (int y = y0; y < y1; ++y) {
      const int ty = y / info.tile_size;
      for (int tx = 0; tx < info.tiles_x(k); ++tx) {
        const auto tile = terrain.tile(k, tx, ty);
        const std::size_t offset = std::size_t(y - ty * info.tile_size) * std::size_t(tile->w);
        std::copy_n(tile->color.begin() + std::ptrdiff_t(offset), tile->w,
                    row.begin() + std::ptrdiff_t(tx) * info.tile_size);
      }
      for (int c = 0; c < w; ++c) {
        const auto [x0, x1] = span(c, w, lw);
        for (int x = x0; x < x1; ++x) {
          sum[std::size_t(c) * 3] += row[std::size_t(x)].r;
          sum[std::size_t(c) * 3 + 1] += row[std::size_t(x)].g;
          sum[std::size_t(c) * 3 + 2] += row[std::size_t(x)].b;
        }
      }
    }
    for (int c = 0; c < w; ++c) {
      const auto [x0, x1] = span(c, w, lw);
      const std::uint64_t n = std::uint64_t(x1 - x0) * std::uint64_t(y1 - y0);
      for (int ch = 0; ch < 3; ++ch)
        out.pixel(c, r)[ch] = std::uint8_t((sum[std::size_t(c) * 3 + std::size_t(ch)] + n / 2) / n);
    }
  }
  return out;
}

void preview(ServerContext& ctx, const httplib::Request& req, httplib::Response& res) {
  QueryReader q(req.params, req.target);
  const auto size = q.integer("size").value_or(kDefaultPreview);
  q.refuse_unknown();
  if (size < kMinPreview || size > kMaxPreview)
    throw HttpError(400, "size",
                    std::to_string(size) + " is outside [" + std::to_string(kMinPreview) + ", " +
                        std::to_string(kMaxPreview) + "] pixels");
  auto d = ctx.catalog->get(req.matches[1].str(), "name");
  const TerrainInfo& info = d->terrain->info();
  // A strong ETag promises the bytes: "preview/2" since the preview is encoded as png.encoder says
  // (preview/1 was libpng without filters, the same pixels in other bytes).
  const std::string etag = strong_etag("preview/2|size=" + std::to_string(size), info.version, ctx.render_settings());
  res.set_header("ETag", etag);
  res.set_header("Cache-Control", "public, max-age=" + std::to_string(ctx.config.cache_max_age_s));
  if (req.has_header("If-None-Match") && if_none_match_matches(req.get_header_value("If-None-Match"), etag)) {
    res.status = 304;
    return;
  }
  const Image image = top_down(*d->terrain, int(size));
  // The image covers the whole map: cells per pixel, for clients that place a camera on it.
  res.set_header("X-Voxel-Cells-Per-Pixel",
                 std::to_string(double(std::max(info.width, info.height)) / std::max(image.width, image.height)));
  const auto png = codec::encode_png(image, ctx.png);
  res.set_content(std::string(png.begin(), png.end()), "image/png");
}

json number_or_null(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

void point(ServerContext& ctx, const httplib::Request& req, httplib::Response& res) {
  QueryReader q(req.params, req.target);
  const bool cells = q.has("x") || q.has("y"), geo = q.has("lat") || q.has("lon");
  if (cells && geo) throw HttpError(400, "lat", "give either x and y or lat and lon, not both");
  if (!cells && !geo) throw HttpError(400, "x", "is missing (give x and y in cells, or lat and lon in degrees)");
  double x = 0, y = 0, lat = 0, lon = 0;
  if (geo) {
    lat = required_table_number(q, "lat");  // the domains of GET /v1/render's camera
    lon = required_table_number(q, "lon");
  } else {
    x = required_table_number(q, "x");
    y = required_table_number(q, "y");
  }
  q.refuse_unknown();
  auto d = ctx.catalog->get(req.matches[1].str(), "name");
  if (geo) {
    if (!d->georef)
      throw HttpError(400, "lat", "dataset \"" + d->name + "\" has no georeference; give x and y in cells");
    crs_of(*d, "name");
    std::lock_guard lock(d->georef_mutex);
    try {
      const auto c = d->georef->lonlat_to_cells(lon, lat);
      x = c[0];
      y = c[1];
    } catch (const Error& e) {
      throw HttpError(400, e.subject() == "lon" ? "lon" : "lat", e.what());
    }
  } else if (d->georef) {
    crs_of(*d, "name");
    std::lock_guard lock(d->georef_mutex);
    try {
      const auto ll = d->georef->cells_to_lonlat(x, y);
      lon = ll[0];
      lat = ll[1];
    } catch (const Error& e) {
      throw HttpError(400, "x", e.what());
    }
  }
  double convergence = 0;
  if (d->georef) {
    std::lock_guard lock(d->georef_mutex);
    try {
      convergence = d->georef->convergence_deg(lon, lat);
    } catch (const Error&) {
      convergence = std::nan("");
    }
  }
  const TerrainInfo& info = d->terrain->info();
  // Outside a bounded map there is no data: 404 with where the data is (as TiTiler answers).
  if (!info.periodic && !(x >= 0 && x <= info.width && y >= 0 && y <= info.height)) {
    std::string where = "cells x [0, " + std::to_string(info.width) + "], y [0, " + std::to_string(info.height) + "]";
    const json box = lonlat_bounds(*d);
    if (!box.is_null())
      where += "; lon [" + number_text(box["west"].get<double>()) + ", " + number_text(box["east"].get<double>()) +
               "], lat [" + number_text(box["south"].get<double>()) + ", " + number_text(box["north"].get<double>()) +
               "]";
    const std::string asked = geo ? "lat " + number_text(lat) + ", lon " + number_text(lon) + " (cell " +
                                        number_text(x) + ", " + number_text(y) + ")"
                                  : "x " + number_text(x) + ", y " + number_text(y);
    throw HttpError(404, geo ? "lat" : "x",
                    asked + " is outside dataset \"" + d->name + "\", whose data covers " + where);
  }
  // Metres from cells by differences of metres_to_cells (whatever offset the conversion has).
  const double zero = metres_to_cells(info, 0), per_metre = metres_to_cells(info, 1) - zero;
  const double height_m = (terrain_height_cells(*d->terrain, x, y) - zero) / per_metre;
  json j = {{"dataset", d->name},
            {"x", x},
            {"y", y},
            {"height_m", number_or_null(height_m)},
            {"nodata", !std::isfinite(height_m)}};
  if (d->georef) {
    j["lat"] = lat;
    j["lon"] = lon;
    // Grid convergence there: true heading = grid heading + convergence_deg.
    j["convergence_deg"] = number_or_null(convergence);
  }
  res.set_header("Cache-Control", "no-cache");
  res.set_content(j.dump() + "\n", "application/json");
}

}  // namespace

void add_dataset_view_routes(Router& router) {
  ServerContext& ctx = router.context();
  router.get("/v1/datasets/{name}/preview.png", R"(/v1/datasets/([^/]+)/preview\.png)",
             [&ctx](const httplib::Request& req, httplib::Response& res) { preview(ctx, req, res); });
  router.get("/v1/datasets/{name}/point", R"(/v1/datasets/([^/]+)/point)",
             [&ctx](const httplib::Request& req, httplib::Response& res) { point(ctx, req, res); });
}

}  // namespace voxel::server
