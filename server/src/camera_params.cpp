// The camera/scene parameter table (camera_params.hpp). Defaults are the renderer's (Camera{},
// Scene{}); pitch and fov domains are the renderer's validate() limits; the other domains are
// those the parsers check: render_request.cpp (server), app/camera_flags.cpp (voxel render),
// flyover/src/spec.cpp (specs).
#include "voxel/server/camera_params.hpp"

#include <algorithm>
#include <cstdio>

#include "voxel/render/render.hpp"

namespace voxel::server {
namespace {

std::string hex(Rgb c) {
  char text[8];
  std::snprintf(text, sizeof text, "%02X%02X%02X", c.r, c.g, c.b);
  return text;
}

}  // namespace

std::vector<CameraParam> camera_params(int max_width, int max_height, double max_distance) {
  using nlohmann::json;
  constexpr double kCells = 1099511627776.0;  // 2^40: beyond it a double no longer resolves a sub-cell step
  const Camera cam;
  const Scene scene;
  std::vector<CameraParam> p;
  auto add = [&](CameraParam c) { p.push_back(std::move(c)); };
  // One row per parameter, as the table in docs/api.md reads: kept by hand, not by clang-format.
  // clang-format off
  add({"x", "camera.x", "number", "cells", -kCells, kCells, false, false, nullptr, {}, "--x", "keyframes[].x",
       "Camera x, east; with y instead of lat/lon.", false});
  add({"y", "camera.y", "number", "cells", -kCells, kCells, false, false, nullptr, {}, "--y", "keyframes[].y",
       "Camera y, south.", false});
  add({"lat", "", "number", "degrees", -90, 90, false, false, nullptr, {}, "--lat", "keyframes[].lat",
       "Camera latitude (WGS 84), georeferenced datasets; with lon instead of x/y.", false});
  add({"lon", "", "number", "degrees", -180, 180, false, false, nullptr, {}, "--lon", "keyframes[].lon",
       "Camera longitude (WGS 84).", false});
  add({"alt", "camera.z", "number", "metres", -1e6, 1e7, false, false, nullptr, {}, "--alt", "keyframes[].alt",
       "Camera altitude, above the datum (msl) or the ground below (agl).", true});
  add({"alt_ref", "", "string", "", std::nullopt, std::nullopt, false, false, "msl", {"msl", "agl"}, "--alt-ref",
       "keyframes[].alt_ref", "What alt is measured from.", false});
  add({"heading", "camera.heading_deg", "number", "degrees", -1e6, 1e6, false, false, cam.heading_deg, {}, "--heading", "keyframes[].heading",
       "Clockwise from north: grid north with x/y, true north with lat/lon.", false});
  add({"pitch", "camera.pitch_deg", "number", "degrees", -kMaxPitchDeg, kMaxPitchDeg, true, true, cam.pitch_deg, {}, "--pitch", "keyframes[].pitch",
       "Positive looks up.", false});
  add({"look_at_x", "", "number", "cells", -kCells, kCells, false, false, nullptr, {}, "--look-at X,Y[,Z]", "target.x",
       "Look at this point instead of heading/pitch (with look_at_y).", false});
  add({"look_at_y", "", "number", "cells", -kCells, kCells, false, false, nullptr, {}, "--look-at X,Y[,Z]", "target.y",
       "The look-at point's y.", false});
  add({"look_at_lat", "", "number", "degrees", -90, 90, false, false, nullptr, {}, "--look-at-lat", "target.lat",
       "Look at this latitude (with look_at_lon).", false});
  add({"look_at_lon", "", "number", "degrees", -180, 180, false, false, nullptr, {}, "--look-at-lon", "target.lon",
       "Look at this longitude.", false});
  add({"look_at_alt", "", "number", "metres", -1e6, 1e7, false, false, nullptr, {}, "--look-at-alt", "target.alt",
       "Altitude of the look-at point above the datum; default the ground there.", false});
  add({"fov", "camera.fov_deg", "number", "degrees", kMinFovDeg, kMaxFovDeg, false, false, cam.fov_deg, {}, "--fov", "render.fov",
       "Horizontal field of view.", false});
  add({"width", "camera.width", "integer", "pixels", 1, double(max_width), false, false, cam.width, {}, "--width", "render.width",
       "Image width (limits.max_width; width * height up to limits.max_pixels).", false});
  add({"height", "camera.height", "integer", "pixels", 1, double(max_height), false, false, cam.height, {}, "--height", "render.height",
       "Image height (limits.max_height).", false});
  add({"distance", "camera.distance", "number", "cells", 0, max_distance, true, false, cam.distance, {}, "--distance", "render.distance",
       "Draw distance (limits.max_distance).", false});
  add({"quality", "quality", "string", "", std::nullopt, std::nullopt, false, false, "balanced",
       {"fast", "balanced", "high", "reference"}, "--quality", "render.quality", "Sampling quality (docs/accuracy.md).",
       false});
  add({"sky", "scene.sky_flat", "string", "", std::nullopt, std::nullopt, false, false, nullptr, {}, "--sky", "render.sky",
       "Flat sky colour RRGGBB (the spec: [r, g, b]); default the sky gradient.", false});
  add({"fog", "scene.fog_distance", "number", "cells", 0, std::nullopt, true, false, nullptr, {}, "--fog", "render.fog",
       "Fog distance; default no fog.", false});
  add({"exaggeration", "scene.vertical_exaggeration", "number", "", 0, 1000, true, false, scene.vertical_exaggeration, {}, "--exaggeration", "render.vertical_exaggeration",
       "Vertical exaggeration: z = metres * exaggeration / cell_size_m.", false});
  // Water and Earth curvature (issue 10).
  add({"sea_level", "scene.sea_level", "number", "metres", -1e6, 1e7, false, false, nullptr, {}, "--sea-level",
       "render.sea_level",
       "Water surface: terrain below it (and nodata marked as sea) renders as flat water; default none.", false});
  add({"water", "scene.water", "string", "", std::nullopt, std::nullopt, false, false, hex(scene.water), {}, "--water",
       "render.water", "Water colour RRGGBB (the spec: [r, g, b]), darker with depth.", false});
  add({"curvature", "scene.curvature", "string", "", std::nullopt, std::nullopt, false, false, nullptr, {"on", "off"},
       "--curvature", "render.curvature",
       "Earth curvature: ground at distance s drops s^2 (1 - K) / (2 R); default on for georeferenced datasets.",
       false});
  add({"refraction", "scene.refraction", "number", "", -1, 1, false, true, scene.refraction, {}, "--refraction",
       "render.refraction",
       "Refraction coefficient K of the curvature.", false});
  // clang-format on
  return p;
}

std::optional<FieldNames> names_of_field(const std::string& field) {
  if (field.empty()) return std::nullopt;
  for (const CameraParam& p : camera_params(1, 1, 1))  // the names do not depend on the limits
    if (p.field == field) return FieldNames{p.name, p.flag};
  return std::nullopt;
}

bool internal_field(const std::string& field) {
  static const char* const fields[] = {"camera.near",       "scene.earth_radius_m",   "quality.supersample",
                                       "quality.step_min",  "quality.step_increment", "quality.step_growth",
                                       "quality.span_shift"};
  return std::find(std::begin(fields), std::end(fields), field) != std::end(fields);
}

}  // namespace voxel::server
