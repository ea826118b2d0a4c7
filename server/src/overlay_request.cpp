#include "overlay_request.hpp"

#include <mutex>

#include <nlohmann/json.hpp>

#include "http_error.hpp"
#include "voxel/core/error.hpp"
#include "voxel/core/number_text.hpp"
#include "voxel/render/params.hpp"

namespace voxel::server {

OverlayRequest read_overlay_request(QueryReader& q) {
  OverlayRequest r;
  for (const std::string& text : q.texts("label", std::size_t(render_param("label").max_count))) {
    try {
      r.labels.push_back(overlay::parse_label(text, "label"));
    } catch (const Error& e) {
      throw HttpError(400, "label", e.message());
    }
  }
  r.north_arrow = table_choice(q, "north_arrow", "false") == "true";
  r.scale_bar = table_choice(q, "scale_bar", "false") == "true";
  if (auto t = q.text("title")) {
    if (auto e = text_error(render_param("title"), *t)) throw HttpError(400, "title", *e);
    r.title = *t;
  }
  return r;
}

std::string OverlayRequest::canonical() const {
  std::string s;
  // Texts JSON-quoted: a '|' or '@' in a label cannot make two requests' strings equal.
  for (const auto& l : labels)
    s += "|label=" + nlohmann::json(l.text).dump() + "@" + number_text(l.lat) + "," + number_text(l.lon);
  if (north_arrow) s += "|north_arrow";
  if (scale_bar) s += "|scale_bar";
  if (!title.empty()) s += "|title=" + nlohmann::json(title).dump();
  return s;
}

overlay::Spec overlay_spec(const OverlayRequest& r, const DatasetEntry& dataset, const Camera& camera,
                           const std::string& font) {
  overlay::Spec s;
  s.north_arrow = r.north_arrow;
  s.scale_bar = r.scale_bar;
  s.title = r.title;
  s.font = font;
  if (!r.labels.empty() && !dataset.georef)
    throw HttpError(400, "label",
                    "labels at latitude/longitude need a georeferenced dataset; '" + dataset.name +
                        "' has no crs and geotransform");
  if (!dataset.georef) return s;
  if (!r.labels.empty() || r.north_arrow) crs_of(dataset);
  std::lock_guard lock(dataset.georef_mutex);  // GDAL's transformations are not thread-safe
  for (const auto& l : r.labels) {
    try {
      const auto cells = dataset.georef->lonlat_to_cells(l.lon, l.lat);
      s.labels.push_back({l.text, cells[0], cells[1]});
    } catch (const Error& e) {
      throw HttpError(400, "label", "'" + l.text + "': " + e.what());
    }
  }
  if (r.north_arrow) {
    try {
      const auto ll = dataset.georef->cells_to_lonlat(camera.x, camera.y);
      s.convergence_deg = dataset.georef->convergence_deg(ll[0], ll[1]);
    } catch (const Error&) {
      s.convergence_deg = 0;  // a camera beyond the CRS's domain: grid north
    }
  }
  return s;
}

}  // namespace voxel::server
