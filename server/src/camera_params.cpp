// The camera/scene parameter table (camera_params.hpp). Domains are those the parsers check:
// render_request.cpp (server), app/camera_flags.cpp (voxel render), flyover/src/spec.cpp (specs).
#include "camera_params.hpp"

namespace voxel::server {

std::vector<CameraParam> camera_params(int max_width, int max_height, double max_distance) {
  using nlohmann::json;
  constexpr double kCells = 1099511627776.0;  // 2^40: beyond it a double no longer resolves a sub-cell step
  std::vector<CameraParam> p;
  auto add = [&](CameraParam c) { p.push_back(std::move(c)); };
  add({"x", "number", "cells", -kCells, kCells, false, false, nullptr, {}, "--x", "keyframes[].x",
       "Camera x, east; with y instead of lat/lon.", false});
  add({"y", "number", "cells", -kCells, kCells, false, false, nullptr, {}, "--y", "keyframes[].y",
       "Camera y, south.", false});
  add({"lat", "number", "degrees", -90, 90, false, false, nullptr, {}, "--lat", "keyframes[].lat",
       "Camera latitude (WGS 84), georeferenced datasets; with lon instead of x/y.", false});
  add({"lon", "number", "degrees", -180, 180, false, false, nullptr, {}, "--lon", "keyframes[].lon",
       "Camera longitude (WGS 84).", false});
  add({"alt", "number", "metres", -1e6, 1e7, false, false, nullptr, {}, "--alt", "keyframes[].alt",
       "Camera altitude, above the datum (msl) or the ground below (agl).", true});
  add({"alt_ref", "string", "", std::nullopt, std::nullopt, false, false, "msl", {"msl", "agl"}, "--alt-ref",
       "keyframes[].alt_ref", "What alt is measured from.", false});
  add({"heading", "number", "degrees", -1e6, 1e6, false, false, 0, {}, "--heading", "keyframes[].heading",
       "Clockwise from north: grid north with x/y, true north with lat/lon.", false});
  add({"pitch", "number", "degrees", -90, 90, true, true, 0, {}, "--pitch", "keyframes[].pitch",
       "Positive looks up.", false});
  add({"look_at_x", "number", "cells", -kCells, kCells, false, false, nullptr, {}, "--look-at X,Y[,Z]", "target.x",
       "Look at this point instead of heading/pitch (with look_at_y).", false});
  add({"look_at_y", "number", "cells", -kCells, kCells, false, false, nullptr, {}, "--look-at X,Y[,Z]", "target.y",
       "The look-at point's y.", false});
  add({"look_at_lat", "number", "degrees", -90, 90, false, false, nullptr, {}, "--look-at-lat", "target.lat",
       "Look at this latitude (with look_at_lon).", false});
  add({"look_at_lon", "number", "degrees", -180, 180, false, false, nullptr, {}, "--look-at-lon", "target.lon",
       "Look at this longitude.", false});
  add({"look_at_alt", "number", "metres", -1e6, 1e7, false, false, nullptr, {}, "--look-at-alt", "target.alt",
       "Altitude of the look-at point above the datum; default the ground there.", false});
  add({"fov", "number", "degrees", 0, 180, true, true, 90, {}, "--fov", "render.fov",
       "Horizontal field of view.", false});
  add({"width", "integer", "pixels", 1, double(max_width), false, false, 640, {}, "--width", "render.width",
       "Image width (limits.max_width; width * height up to limits.max_pixels).", false});
  add({"height", "integer", "pixels", 1, double(max_height), false, false, 480, {}, "--height", "render.height",
       "Image height (limits.max_height).", false});
  add({"distance", "number", "cells", 0, max_distance, true, false, 1000, {}, "--distance", "render.distance",
       "Draw distance (limits.max_distance).", false});
  add({"quality", "string", "", std::nullopt, std::nullopt, false, false, "balanced",
       {"fast", "balanced", "high", "reference"}, "--quality", "render.quality", "Sampling quality (docs/accuracy.md).",
       false});
  add({"sky", "string", "", std::nullopt, std::nullopt, false, false, nullptr, {}, "--sky", "render.sky",
       "Flat sky colour RRGGBB (the spec: [r, g, b]); default the sky gradient.", false});
  add({"fog", "number", "cells", 0, std::nullopt, true, false, nullptr, {}, "--fog", "render.fog",
       "Fog distance; default no fog.", false});
  add({"exaggeration", "number", "", 0, 1000, true, false, 1, {}, "--exaggeration", "render.vertical_exaggeration",
       "Vertical exaggeration: z = metres * exaggeration / cell_size_m.", false});
  // Water and Earth curvature (issue 10).
  add({"sea_level", "number", "metres", -1e6, 1e7, false, false, nullptr, {}, "--sea-level", "render.sea_level",
       "Water surface: terrain below it (and nodata marked as sea) renders as flat water; default none.", false});
  add({"water", "string", "", std::nullopt, std::nullopt, false, false, "1E5082", {}, "--water", "render.water",
       "Water colour RRGGBB (the spec: [r, g, b]), darker with depth.", false});
  add({"curvature", "string", "", std::nullopt, std::nullopt, false, false, nullptr, {"on", "off"}, "--curvature",
       "render.curvature",
       "Earth curvature: ground at distance s drops s^2 (1 - K) / (2 R); default on for georeferenced datasets.",
       false});
  add({"refraction", "number", "", -1, 1, false, true, 0.13, {}, "--refraction", "render.refraction",
       "Refraction coefficient K of the curvature.", false});
  return p;
}

}  // namespace voxel::server
