// Parsing and checking GET /v1/render parameters (see render_request.hpp).
#include "render_request.hpp"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <cstdlib>

#include "http_error.hpp"
#include "voxel/core/error.hpp"
#include "voxel/core/number_text.hpp"
#include "voxel/core/rgb_hex.hpp"
#include "voxel/render/params.hpp"
#include "voxel/render/quality.hpp"

namespace voxel::server {
namespace {

void check_limit(const std::string& param, double value, double limit, const std::string& limit_name) {
  if (value > limit)
    throw HttpError(413, param,
                    number_text(value) + " exceeds the server limit " + limit_name + " = " + number_text(limit));
}

int read_side(QueryReader& q, const std::string& name, int fallback, int limit, const std::string& limit_name) {
  auto v = q.integer(name);
  if (!v) return fallback;
  if (*v < 1) throw HttpError(400, name, std::to_string(*v) + " must be at least 1 pixel");
  check_limit(name, double(*v), limit, limit_name);
  return int(*v);
}

// A point: <prefix>x/<prefix>y (cells) or <prefix>lat/<prefix>lon (degrees), and <prefix>alt
// (metres); the camera (prefix "") and the look-at point (prefix "look_at_") alike.
struct Point {
  bool given = false, geographic = false;
  double x = 0, y = 0, lat = 0, lon = 0;
  std::optional<double> alt_m;
};

Point read_point(QueryReader& q, const std::string& prefix) {
  const std::string x = prefix + "x", y = prefix + "y", lat = prefix + "lat", lon = prefix + "lon";
  const bool cells = q.has(x) || q.has(y), geo = q.has(lat) || q.has(lon);
  if (cells && geo)
    throw HttpError(400, q.has(lat) ? lat : lon,
                    "give either " + x + " and " + y + " or " + lat + " and " + lon + ", not both");
  Point p;
  p.given = cells || geo;
  p.geographic = geo;
  if (geo) {
    p.lat = required_table_number(q, lat);
    p.lon = required_table_number(q, lon);
  } else if (cells) {  // no position: the camera's is the suggested one, the look-at point is optional
    p.x = required_table_number(q, x);
    p.y = required_table_number(q, y);
  }
  p.alt_m = table_number(q, prefix + "alt");
  return p;
}

void read_position(QueryReader& q, RenderRequest& r) {
  const Point p = read_point(q, "");
  r.geographic = p.geographic;
  r.x = p.x;
  r.y = p.y;
  r.lat = p.lat;
  r.lon = p.lon;
  r.suggested_position = !p.given;
  r.suggested_alt = !p.alt_m;
  r.alt_m = p.alt_m.value_or(0);
  r.alt_agl = table_choice(q, "alt_ref", "msl") == "agl";
  if (r.suggested_alt && r.alt_agl) throw HttpError(400, "alt_ref", "agl needs alt (metres above the ground)");
}

// look_at_x/look_at_y or look_at_lat/look_at_lon [+ look_at_alt]: instead of heading and pitch.
void read_look_at(QueryReader& q, RenderRequest& r) {
  const Point p = read_point(q, "look_at_");
  if (!p.given) {
    if (p.alt_m) throw HttpError(400, "look_at_alt", "needs look_at_x and look_at_y (or look_at_lat and look_at_lon)");
    return;
  }
  for (const char* name : {"heading", "pitch"})
    if (q.has(name)) throw HttpError(400, name, "a look-at point computes heading and pitch: give one or the other");
  r.look_at = RenderRequest::LookAt{p.geographic, p.x, p.y, p.lat, p.lon, p.alt_m};
}

Rgb colour(const std::string& text, const std::string& param) {
  if (auto c = parse_rgb_hex(text)) return *c;
  throw HttpError(400, param, "\"" + text + "\" is not a colour RRGGBB (six hex digits)");
}

// The renderer's own checks (validate, validate_scene: the table's domains of pitch, fov,
// distance, fog, exaggeration, sea_level, refraction) on every value known before a dataset is
// opened, so that each is checked once; the error names the query parameter (names_of_field).
void check_with_renderer(const RenderRequest& r, const ServerLimits& limits) {
  Camera c;  // position and altitude need the dataset: they keep valid placeholders here
  c.heading_deg = r.heading;
  c.pitch_deg = r.pitch;
  c.fov_deg = r.fov;
  c.width = r.width;
  c.height = r.height;
  c.distance = r.distance;
  Scene s;
  s.fog_distance = r.fog;
  s.vertical_exaggeration = r.exaggeration;
  s.sea_level = r.sea_level;
  s.refraction = r.refraction;
  try {
    validate(c, camera_limits(limits));
    validate_scene(s);
  } catch (const Error& e) {
    const auto names = names_of_field(e.subject());
    throw HttpError(400, names ? names->param : e.subject(), e.message());
  }
}

}  // namespace

CameraLimits camera_limits(const ServerLimits& limits) {
  CameraLimits c;
  c.max_pixels = limits.max_pixels;
  c.max_side = std::max(limits.max_width, limits.max_height);
  c.max_distance = limits.max_distance;
  return c;
}

RenderRequest parse_render_request(QueryReader& q, const ServerLimits& limits) {
  RenderRequest r;  // what is not given keeps the renderer's defaults (Camera{}, Scene{})
  r.dataset = q.required_text("dataset");
  read_position(q, r);
  r.has_heading = q.has("heading");
  r.has_pitch = q.has("pitch");
  r.has_distance = q.has("distance");
  r.heading = table_number(q, "heading").value_or(r.heading);
  r.pitch = q.number("pitch").value_or(r.pitch);
  r.fov = q.number("fov").value_or(r.fov);
  r.width = read_side(q, "width", r.width, limits.max_width, "max_width");
  r.height = read_side(q, "height", r.height, limits.max_height, "max_height");
  check_limit(q.has("width") ? "width" : "height", double(r.width) * r.height, double(limits.max_pixels),
              "max_pixels (width * height)");
  r.distance = q.number("distance").value_or(r.distance);
  check_limit("distance", r.distance, limits.max_distance, "max_distance");
  // `quality` is only the preset (fast, ...); the JPEG/WebP quality is jpeg_quality (issue 29:
  // one name had meant both, and a generated client could not set the second).
  if (auto v = q.text("quality")) {
    if (auto e = choice_error(render_param("quality"), *v)) {
      const bool number = !v->empty() && std::isdigit(static_cast<unsigned char>((*v)[0]));
      throw HttpError(400, "quality", *e + (number ? " (the JPEG/WebP quality 1..100 is jpeg_quality)" : ""));
    }
    r.quality = quality_preset(*v);
    r.has_quality = true;
  }
  if (auto n = table_number(q, "jpeg_quality")) r.image_quality = int(*n);
  if (auto tolerance = table_number(q, "tolerance")) r.quality.tolerance = *tolerance;  // after the preset
  r.budget_ms = table_number(q, "budget_ms");
  if (r.budget_ms && r.quality.tolerance)
    throw HttpError(400, "budget_ms", "give budget_ms or tolerance, not both: the budget chooses the tolerance");
  if (r.budget_ms && r.quality.reference)
    throw HttpError(400, "budget_ms", "quality=reference is exact: it has no tolerance to choose");
  if (auto sky = q.text("sky")) r.sky = colour(*sky, "sky");
  r.fog = q.number("fog");
  r.exaggeration = q.number("exaggeration").value_or(r.exaggeration);
  r.sea_level = q.number("sea_level");
  if (auto water = q.text("water")) r.water = colour(*water, "water");
  if (q.has("curvature")) r.curvature = table_choice(q, "curvature", "") == "on";
  r.refraction = q.number("refraction").value_or(r.refraction);
  read_look_at(q, r);
  if (auto format = q.text("format")) {
    r.depth = *format == "depth";
    r.format = codec::format_from_name(*format);  // png, jpeg (or jpg), webp
    if (!r.depth && !r.format) throw HttpError(400, "format", "\"" + *format + "\" is not png, jpeg, webp or depth");
  }
  r.overlays = read_overlay_request(q);
  check_with_renderer(r, limits);
  q.refuse_unknown();
  return r;
}

std::string RenderRequest::canonical() const {
  std::string s = "render/1|dataset=" + dataset;
  if (geographic)
    s += "|lat=" + number_text(lat) + "|lon=" + number_text(lon);
  else
    s += "|x=" + number_text(x) + "|y=" + number_text(y);
  s += suggested_alt ? std::string("|alt=suggested") : "|alt=" + number_text(alt_m) + (alt_agl ? "|agl" : "|msl");
  // The suggested camera is a function of the dataset's version (in the ETag); which of its values
  // the query replaced is part of the request.
  if (suggested_position)
    s += std::string("|camera=suggested") + (has_heading ? "+heading" : "") + (has_pitch ? "+pitch" : "") +
         (has_distance ? "+distance" : "");
  s += "|heading=" + number_text(heading) + "|pitch=" + number_text(pitch) + "|fov=" + number_text(fov);
  s += "|size=" + std::to_string(width) + "x" + std::to_string(height);
  s += "|distance=" + number_text(distance) + "|quality=" + quality.name;
  if (sky) s += "|sky=" + std::to_string(sky->r) + "," + std::to_string(sky->g) + "," + std::to_string(sky->b);
  if (fog) s += "|fog=" + number_text(*fog);
  s += "|" + std::string(depth ? "depth" : format ? codec::format_name(*format) : "");
  if (image_quality && format && *format != codec::ImageFormat::png) s += "|q=" + std::to_string(*image_quality);
  // Appended only when given, so the ETags of requests without them are unchanged.
  if (exaggeration != 1) s += "|exaggeration=" + number_text(exaggeration);
  if (look_at) {
    s += look_at->geographic ? "|look_at_lat=" + number_text(look_at->lat) + "|look_at_lon=" + number_text(look_at->lon)
                             : "|look_at_x=" + number_text(look_at->x) + "|look_at_y=" + number_text(look_at->y);
    if (look_at->alt_m) s += "|look_at_alt=" + number_text(*look_at->alt_m);
  }
  if (sea_level) s += "|sea_level=" + number_text(*sea_level);
  if (water != Scene{}.water)
    s += "|water=" + std::to_string(water.r) + "," + std::to_string(water.g) + "," + std::to_string(water.b);
  if (curvature) s += *curvature ? "|curvature=on" : "|curvature=off";
  if (refraction != Scene{}.refraction) s += "|refraction=" + number_text(refraction);
  if (quality.tolerance) s += "|tolerance=" + number_text(*quality.tolerance);
  s += overlays.canonical();
  return s;
}

}  // namespace voxel::server
