// "TEXT@LAT,LON" and GeoJSON labels (label_text.hpp).
#include "voxel/overlay/label_text.hpp"

#include <cmath>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "voxel/core/error.hpp"
#include "voxel/render/params.hpp"

namespace voxel::overlay {
namespace {

double coordinate(const std::string& text, const std::string& row, const std::string& param, const std::string& whole) {
  std::size_t used = 0;
  double v = std::nan("");
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != text.size())
    throw Error(param, "'" + whole + "': " + row + " '" + text + "' is not a number (TEXT@LAT,LON)");
  if (auto e = domain_error(render_param(row), v)) throw Error(param, "'" + whole + "': " + row + " " + *e);
  return v;
}

void check_text(const std::string& text, const std::string& param) {
  if (auto e = text_error(render_param("label"), text)) throw Error(param, "label text: " + *e);
}

}  // namespace

void check_label_count(std::size_t count, const std::string& param) {
  const int cap = render_param("label").max_count;
  if (count > std::size_t(cap)) throw Error(param, std::to_string(count) + " labels, more than " + std::to_string(cap));
}

GeoLabel parse_label(const std::string& text, const std::string& param) {
  const std::size_t at = text.rfind('@');
  if (at == std::string::npos) throw Error(param, "'" + text + "' is not TEXT@LAT,LON");
  const std::string where = text.substr(at + 1);
  const std::size_t comma = where.find(',');
  if (comma == std::string::npos) throw Error(param, "'" + text + "' is not TEXT@LAT,LON (no comma)");
  GeoLabel l;
  l.text = text.substr(0, at);
  check_text(l.text, param);
  l.lat = coordinate(where.substr(0, comma), "lat", param, text);
  l.lon = coordinate(where.substr(comma + 1), "lon", param, text);
  return l;
}

std::vector<GeoLabel> read_geojson_labels(const std::string& path, const std::string& param) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw Error(param, "cannot open '" + path + "'");
  // A label file is a handful of points: anything much larger is not one.
  constexpr std::streamoff kMaxBytes = 1 << 20;
  f.seekg(0, std::ios::end);
  if (f.tellg() > kMaxBytes) throw Error(param, "'" + path + "' is larger than 1 MiB");
  f.seekg(0);
  std::stringstream s;
  s << f.rdbuf();
  const auto j = nlohmann::json::parse(s.str(), nullptr, false);
  const std::string where = param + " (" + path + ")";
  if (j.is_discarded() || !j.is_object()) throw Error(where, "not a GeoJSON object");
  nlohmann::json features;
  if (j.value("type", "") == "FeatureCollection" && j.contains("features") && j["features"].is_array())
    features = j["features"];
  else if (j.value("type", "") == "Feature")
    features = nlohmann::json::array({j});
  else
    throw Error(where, "not a GeoJSON FeatureCollection or Feature");
  check_label_count(features.size(), where);
  std::vector<GeoLabel> out;
  for (std::size_t i = 0; i < features.size(); ++i) {
    const auto& ft = features[i];
    const std::string at = where + " feature " + std::to_string(i);
    const auto* g = ft.is_object() && ft.contains("geometry") ? &ft["geometry"] : nullptr;
    if (!g || !g->is_object() || g->value("type", "") != "Point" || !g->contains("coordinates") ||
        !(*g)["coordinates"].is_array() || (*g)["coordinates"].size() < 2 || !(*g)["coordinates"][0].is_number() ||
        !(*g)["coordinates"][1].is_number())
      throw Error(at, "geometry is not a Point [lon, lat]");
    const auto& props = ft.contains("properties") && ft["properties"].is_object() ? ft["properties"] : nlohmann::json();
    if (!props.is_object() || !props.contains("name") || !props["name"].is_string())
      throw Error(at, "has no string property \"name\"");
    GeoLabel l;
    l.text = props["name"].get<std::string>();
    check_text(l.text, at);
    l.lon = (*g)["coordinates"][0].get<double>();
    l.lat = (*g)["coordinates"][1].get<double>();
    if (auto e = domain_error(render_param("lat"), l.lat)) throw Error(at, "latitude " + *e);
    if (auto e = domain_error(render_param("lon"), l.lon)) throw Error(at, "longitude " + *e);
    out.push_back(std::move(l));
  }
  return out;
}

}  // namespace voxel::overlay
