// The camera/scene parameter table (params.hpp). Defaults are the renderer's (Camera{}, Scene{});
// pitch and fov are validate()'s limits; every other domain is decided here, once.
#include "voxel/render/params.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <stdexcept>

#include "voxel/core/number_text.hpp"
#include "voxel/core/rgb_hex.hpp"
#include "voxel/render/quality.hpp"
#include "voxel/render/render.hpp"

namespace voxel {
namespace {

// Beyond 2^40 cells a double no longer resolves a sub-cell step.
constexpr double kMaxCells = 1099511627776.0;
// Altitudes and the sea level, metres: below the deepest trench, above any flight.
constexpr double kMinMetres = -1e6, kMaxMetres = 1e7;
// Headings: any angle a client may have accumulated by turning (View reduces it exactly).
constexpr double kMaxHeadingDeg = 1e6;
// Tolerances: beyond a million pixels every step skips as far as the sweep lets one skip.
constexpr double kMaxTolerancePx = 1e6;
// Time budgets: a minute, beyond every lane's deadline.
constexpr double kMaxBudgetMs = 60000;
constexpr const char* kColour = "^#?[0-9A-Fa-f]{6}$";
// Overlay texts: a label is a name, a title a line; more labels than this is a map, not a view.
constexpr int kMaxLabelChars = 64, kMaxTitleChars = 120, kMaxLabels = 32;
// A font is a file path: at most PATH_MAX.
constexpr int kMaxFontPathChars = 4096;

// The code points of UTF-8 text, or -1 when it is not UTF-8 (overlong forms and surrogates too).
long utf8_length(const std::string& s) {
  long n = 0;
  for (std::size_t i = 0; i < s.size(); ++n) {
    const unsigned char c = s[i];
    const int extra = c < 0x80 ? 0 : (c >> 5) == 6 ? 1 : (c >> 4) == 14 ? 2 : (c >> 3) == 30 ? 3 : -1;
    if (extra < 0 || (extra > 0 && i + extra >= s.size())) return -1;
    unsigned cp = extra == 0 ? c : c & (0x3F >> extra);
    for (int k = 1; k <= extra; ++k) {
      const unsigned char t = s[i + k];
      if ((t >> 6) != 2) return -1;
      cp = (cp << 6) | (t & 0x3F);
    }
    const unsigned least[] = {0, 0x80, 0x800, 0x10000};
    if (cp < least[extra] || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF)) return -1;
    i += extra + 1;
  }
  return n;
}

}  // namespace

std::vector<RenderParam> render_params(int max_width, int max_height, double max_distance) {
  using nlohmann::json;
  const Camera cam;
  const Scene scene;
  std::vector<RenderParam> p;
  auto add = [&](RenderParam c) { p.push_back(std::move(c)); };
  // One row per parameter, as the table in docs/api.md reads: kept by hand, not by clang-format.
  // Fields: name, field, type, unit, minimum, maximum, exclusive ends, default, choices, pattern,
  // flag, spec field, description, required.
  // clang-format off
  add({"x", "camera.x", "number", "cells", -kMaxCells, kMaxCells, false, false, nullptr, {}, "", "--x", "keyframes[].x",
       "Camera x, east; with y instead of lat/lon. Without x/y and lat/lon: the dataset's suggested_camera (its position, and its heading, pitch and distance unless given).", false});
  add({"y", "camera.y", "number", "cells", -kMaxCells, kMaxCells, false, false, nullptr, {}, "", "--y", "keyframes[].y",
       "Camera y, south.", false});
  add({"lat", "", "number", "degrees", -90, 90, false, false, nullptr, {}, "", "--lat", "keyframes[].lat",
       "Camera latitude (WGS 84), georeferenced datasets; with lon instead of x/y.", false});
  add({"lon", "", "number", "degrees", -180, 180, false, false, nullptr, {}, "", "--lon", "keyframes[].lon",
       "Camera longitude (WGS 84).", false});
  add({"alt", "camera.z", "number", "metres", kMinMetres, kMaxMetres, false, false, nullptr, {}, "", "--alt", "keyframes[].alt",
       "Camera altitude, above the datum (msl) or the ground below (agl). Absent: the suggested_camera's (msl).", false});
  add({"alt_ref", "", "string", "", std::nullopt, std::nullopt, false, false, "msl", {"msl", "agl"}, "", "--alt-ref",
       "keyframes[].alt_ref", "What alt is measured from.", false});
  add({"heading", "camera.heading_deg", "number", "degrees", -kMaxHeadingDeg, kMaxHeadingDeg, false, false, cam.heading_deg, {}, "", "--heading", "keyframes[].heading",
       "Clockwise from north: grid north with x/y, true north with lat/lon.", false});
  add({"pitch", "camera.pitch_deg", "number", "degrees", -kMaxPitchDeg, kMaxPitchDeg, true, true, cam.pitch_deg, {}, "", "--pitch", "keyframes[].pitch",
       "Positive looks up.", false});
  add({"look_at_x", "", "number", "cells", -kMaxCells, kMaxCells, false, false, nullptr, {}, "", "--look-at X,Y[,Z]", "target.x",
       "Look at this point instead of heading/pitch (with look_at_y).", false});
  add({"look_at_y", "", "number", "cells", -kMaxCells, kMaxCells, false, false, nullptr, {}, "", "--look-at X,Y[,Z]", "target.y",
       "The look-at point's y.", false});
  add({"look_at_lat", "", "number", "degrees", -90, 90, false, false, nullptr, {}, "", "--look-at-lat", "target.lat",
       "Look at this latitude (with look_at_lon).", false});
  add({"look_at_lon", "", "number", "degrees", -180, 180, false, false, nullptr, {}, "", "--look-at-lon", "target.lon",
       "Look at this longitude.", false});
  add({"look_at_alt", "", "number", "metres", kMinMetres, kMaxMetres, false, false, nullptr, {}, "", "--look-at-alt", "target.alt",
       "Altitude of the look-at point above the datum; default the ground there.", false});
  add({"fov", "camera.fov_deg", "number", "degrees", kMinFovDeg, kMaxFovDeg, false, false, cam.fov_deg, {}, "", "--fov", "render.fov",
       "Horizontal field of view.", false});
  add({"width", "camera.width", "integer", "pixels", 1, double(max_width), false, false, cam.width, {}, "", "--width", "render.width",
       "Image width (limits.max_width; width * height up to limits.max_pixels).", false});
  add({"height", "camera.height", "integer", "pixels", 1, double(max_height), false, false, cam.height, {}, "", "--height", "render.height",
       "Image height (limits.max_height).", false});
  add({"distance", "camera.distance", "number", "cells", 0, max_distance, true, false, cam.distance, {}, "", "--distance", "render.distance",
       "Draw distance (limits.max_distance).", false});
  add({"quality", "quality", "string", "", std::nullopt, std::nullopt, false, false, "balanced", quality_names(), "", "--quality",
       "render.quality", "Sampling quality (docs/accuracy.md).", false});
  add({"jpeg_quality", "", "integer", "", 1, 100, false, false, nullptr, {}, "", "--jpeg-quality", "",
       "JPEG/WebP quality of format=jpeg or webp; default output.jpeg_quality / webp_quality (85). Not a flyover spec field (frames are PNG).", false});
  add({"sky", "scene.sky_flat", "string", "", std::nullopt, std::nullopt, false, false, nullptr, {}, kColour, "--sky", "render.sky",
       "Flat sky colour RRGGBB (the spec: [r, g, b]); default the sky gradient.", false});
  add({"fog", "scene.fog_distance", "number", "cells", 0, std::nullopt, true, false, nullptr, {}, "", "--fog", "render.fog",
       "Fog distance; default no fog.", false});
  add({"exaggeration", "scene.vertical_exaggeration", "number", "", 0, 1000, true, false, scene.vertical_exaggeration, {}, "", "--exaggeration", "render.vertical_exaggeration",
       "Vertical exaggeration: z = metres * exaggeration / cell_size_m.", false});
  add({"tolerance", "quality.tolerance", "number", "pixels", 0, kMaxTolerancePx, true, false, nullptr, {}, "", "--tolerance", "render.tolerance",
       "Largest screen-space error from skipped terrain, pixels: the sweep skips depth steps over ground whose height range projects within it (docs/camera.md); default every step of the preset. reference ignores it.", false});
  add({"budget_ms", "", "number", "ms", 0, kMaxBudgetMs, true, false, nullptr, {}, "", "--budget-ms", "",
       "Render time to aim at: the starting tolerance (and, without quality, the preset) is chosen from a cost model of this dataset, image size and preset, fitted from its measured renders, and the sweep widens or narrows the tolerance by the clock as it goes (docs/camera.md); not with tolerance or quality=reference. Not a flyover spec field.", false});
  // Water and Earth curvature (issue 10).
  add({"sea_level", "scene.sea_level", "number", "metres", kMinMetres, kMaxMetres, false, false, nullptr, {}, "", "--sea-level",
       "render.sea_level",
       "Water surface: terrain below it (and nodata marked as sea) renders as flat water; default none.", false});
  add({"water", "scene.water", "string", "", std::nullopt, std::nullopt, false, false, rgb_hex(scene.water), {}, kColour, "--water",
       "render.water", "Water colour RRGGBB (the spec: [r, g, b]), darker with depth.", false});
  add({"curvature", "scene.curvature", "string", "", std::nullopt, std::nullopt, false, false, nullptr, {"on", "off"}, "",
       "--curvature", "render.curvature",
       "Earth curvature: ground at distance s drops s^2 (1 - K) / (2 R); default on for georeferenced datasets.",
       false});
  add({"refraction", "scene.refraction", "number", "", -1, 1, false, true, scene.refraction, {}, "", "--refraction",
       "render.refraction",
       "Refraction coefficient K of the curvature.", false});
  // Overlays drawn after the render (issue 29, overlay/): texts capped so a label stays a label.
  add({"label", "", "string", "", std::nullopt, std::nullopt, false, false, nullptr, {}, "", "--label", "render.labels",
       "A label TEXT@LAT,LON (WGS 84 degrees) at the terrain there, with a leader line; hidden where the terrain occludes the point. Repeatable; the spec: an array of such strings.", false, kMaxLabelChars, kMaxLabels});
  add({"north_arrow", "", "boolean", "", std::nullopt, std::nullopt, false, false, false, {"true", "false"}, "", "--north-arrow",
       "render.north_arrow", "Draw a north arrow pointing to true north (the grid convergence at the camera).", false});
  add({"scale_bar", "", "boolean", "", std::nullopt, std::nullopt, false, false, false, {"true", "false"}, "", "--scale-bar",
       "render.scale_bar", "Draw a scale bar true at the depth of the image's centre (1, 2 or 5 x 10^k metres).", false});
  add({"title", "", "string", "", std::nullopt, std::nullopt, false, false, nullptr, {}, "", "--title", "render.title",
       "A title at the top of the image.", false, kMaxTitleChars, 0});
  add({"font", "", "string", "", std::nullopt, std::nullopt, false, false, nullptr, {}, "", "--font", "render.font",
       "TrueType/OpenType font file of the overlay texts (FreeType opens it; a missing or unreadable file is an error naming it); default DejaVu Sans (fonts-dejavu-core). Not an HTTP parameter: the server draws in its config's output.font, and a spec posted to it names no font.", false, kMaxFontPathChars, 0, false});
  // clang-format on
  return p;
}

const std::vector<RenderParam>& render_params() {
  static const std::vector<RenderParam> rows = [] {
    const CameraLimits limits;
    return render_params(limits.max_side, limits.max_side, limits.max_distance);
  }();
  return rows;
}

const RenderParam& render_param(const std::string& name) {
  for (const RenderParam& p : render_params())
    if (p.name == name) return p;
  throw std::logic_error("no parameter row named \"" + name + "\" (renderer/src/params.cpp)");
}

std::optional<std::string> domain_error(const RenderParam& p, double v) {
  if (!std::isfinite(v)) return number_text(v) + " is not a finite number";
  if (p.type == "integer" && v != std::floor(v)) return number_text(v) + " is not a whole number";
  const bool below = p.minimum && (p.exclusive_minimum ? v <= *p.minimum : v < *p.minimum);
  const bool above = p.maximum && (p.exclusive_maximum ? v >= *p.maximum : v > *p.maximum);
  if (!below && !above) return std::nullopt;
  const std::string lo = p.minimum ? number_text(*p.minimum) : "-inf", hi = p.maximum ? number_text(*p.maximum) : "inf";
  return number_text(v) + " is outside " + (p.exclusive_minimum || !p.minimum ? "(" : "[") + lo + ", " + hi +
         (p.exclusive_maximum || !p.maximum ? ")" : "]") + (p.unit.empty() ? "" : " " + p.unit);
}

std::optional<double> number_from_text(const std::string& text, std::string& error) {
  const char* begin = text.data();
  const char* end = begin + text.size();
  // from_chars takes a '-' but no '+': one '+' is skipped, and a sign after it is refused.
  if (begin != end && *begin == '+' && (end - begin == 1 || begin[1] == '-' || begin[1] == '+'))
    begin = end;
  else if (begin != end && *begin == '+')
    ++begin;
  double v = 0;
  auto [ptr, ec] = std::from_chars(begin, end, v);
  if (text.empty() || begin == end || ec == std::errc::invalid_argument || ptr != end) {
    error = "is not a number";
    return std::nullopt;
  }
  if (ec == std::errc::result_out_of_range || !std::isfinite(v)) {
    error = "is not a finite number";
    return std::nullopt;
  }
  return v;
}

std::optional<std::string> choice_error(const RenderParam& p, const std::string& text) {
  if (std::find(p.values.begin(), p.values.end(), text) != p.values.end()) return std::nullopt;
  std::string list;
  for (std::size_t i = 0; i < p.values.size(); ++i)
    list += (i == 0 ? "" : i + 1 == p.values.size() && p.values.size() == 2 ? " or " : ", ") + p.values[i];
  return "\"" + text + "\" is not " + (p.values.size() == 2 ? "" : "one of ") + list;
}

std::optional<std::string> text_error(const RenderParam& p, const std::string& text) {
  if (text.empty()) return std::string("an empty text");
  const long n = utf8_length(text);
  if (n < 0) return std::string("the text is not UTF-8");
  for (unsigned char c : text)
    if (c < 0x20 || c == 0x7F) return std::string("the text has a control character");
  if (p.max_length > 0 && n > p.max_length)
    return "the text has " + std::to_string(n) + " characters, more than " + std::to_string(p.max_length);
  return std::nullopt;
}

std::optional<FieldNames> names_of_field(const std::string& field) {
  if (field.empty()) return std::nullopt;
  for (const RenderParam& p : render_params())
    if (p.field == field) return FieldNames{p.name, p.flag};
  return std::nullopt;
}

bool internal_field(const std::string& field) {
  static const char* const fields[] = {"camera.near",       "scene.earth_radius_m",   "quality.supersample",
                                       "quality.step_min",  "quality.step_increment", "quality.step_growth",
                                       "quality.span_shift"};
  return std::find(std::begin(fields), std::end(fields), field) != std::end(fields);
}

}  // namespace voxel
