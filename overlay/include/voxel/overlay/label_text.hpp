#pragma once
// The text forms of overlay requests, shared by `voxel render`, GET /v1/render and flyover specs:
// "TEXT@LAT,LON" labels and GeoJSON files of named points. Texts are checked by the parameter
// table's rows (voxel/render/params.hpp: text_error), errors name the caller's parameter.
#include <string>
#include <vector>

namespace voxel::overlay {

struct GeoLabel {
  std::string text;
  double lat = 0, lon = 0;  // WGS 84 degrees
};

// "Longs Peak@40.2549,-105.6160" (the last '@' splits; lat in [-90, 90], lon in [-180, 180]).
// Throws Error(param, ...) naming what is wrong.
GeoLabel parse_label(const std::string& text, const std::string& param);

// A GeoJSON FeatureCollection (or one Feature) of Points with a string "name" property; throws
// Error(path or param, ...). At most the label row's count cap.
std::vector<GeoLabel> read_geojson_labels(const std::string& path, const std::string& param);

// Refuses more labels than the label row's count cap (Error(param)).
void check_label_count(std::size_t count, const std::string& param);

}  // namespace voxel::overlay
