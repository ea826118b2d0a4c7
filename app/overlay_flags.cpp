#include "overlay_flags.hpp"

#include <algorithm>

#include "voxel/core/error.hpp"
#include "voxel/overlay/label_text.hpp"
#include "voxel/render/params.hpp"

namespace voxel {

void OverlayFlags::add_to(CLI::App& cmd) {
  cmd.add_option("--label", labels,
                 "label TEXT@LAT,LON (WGS 84) with a leader line; repeatable (at most " +
                     std::to_string(render_param("label").max_count) + ")");
  cmd.add_option("--labels", labels_file, "labels from a GeoJSON file of Points with a \"name\" property");
  north_arrow_option = cmd.add_flag("--north-arrow", north_arrow, "draw a north arrow (true north)");
  scale_bar_option =
      cmd.add_flag("--scale-bar", scale_bar, "draw a scale bar, true at the depth of the image's centre");
  cmd.add_option("--title", title, "a title at the top of the image");
  cmd.add_option(
      "--font", font,
      std::string("TrueType/OpenType font file of the overlay texts (default ") + overlay::kDefaultFont + ")");
}

overlay::Spec OverlayFlags::spec(const std::optional<GeoRef>& geo, const Camera& camera) const {
  for (const auto& [option, row] : {std::pair{north_arrow_option, "north_arrow"}, {scale_bar_option, "scale_bar"}})
    if (option)
      for (const std::string& given : option->results())
        if (auto e = choice_error(render_param(row), given)) throw Error(render_param(row).flag, *e);
  overlay::Spec s;
  s.north_arrow = north_arrow;
  s.scale_bar = scale_bar;
  if (auto e = text_error(render_param("font"), font)) throw Error("--font", *e);
  s.font = font;
  if (title) {
    if (auto e = text_error(render_param("title"), *title)) throw Error("--title", *e);
    s.title = *title;
  }
  std::vector<overlay::GeoLabel> geo_labels;
  for (const std::string& l : labels) geo_labels.push_back(overlay::parse_label(l, "--label"));
  if (!labels_file.empty())
    for (auto& l : overlay::read_geojson_labels(labels_file, "--labels")) geo_labels.push_back(std::move(l));
  overlay::check_label_count(geo_labels.size(), labels_file.empty() ? "--label" : "--labels");
  if (!geo_labels.empty() && !geo)
    throw Error(labels.empty() ? "--labels" : "--label",
                "labels at latitude/longitude need a dataset with a georeference (manifest crs and geotransform)");
  for (const auto& l : geo_labels) {
    try {
      const auto cells = geo->lonlat_to_cells(l.lon, l.lat);
      s.labels.push_back({l.text, cells[0], cells[1]});
    } catch (const Error& e) {
      throw Error(labels.empty() ? "--labels" : "--label", "'" + l.text + "': " + e.what());
    }
  }
  if (north_arrow && geo) {
    try {
      const auto ll = geo->cells_to_lonlat(camera.x, camera.y);
      s.convergence_deg = geo->convergence_deg(ll[0], ll[1]);
    } catch (const Error&) {
      s.convergence_deg = 0;  // a camera beyond the CRS's domain: grid north
    }
  }
  if (s.any()) {
    try {
      overlay::check_font(font);
    } catch (const Error& e) {  // "--font: /x.ttf: font file not found"
      throw Error("--font", e.what());
    }
  }
  return s;
}

}  // namespace voxel
