// Parsing and checking GET /v1/render parameters (see render_request.hpp).
#include "render_request.hpp"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <cstdlib>

#include "http_error.hpp"
#include "voxel/render/quality.hpp"

namespace voxel::server {
namespace {

// Exact, locale-free: 17 significant digits round-trip every double.
std::string exact(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

void check_limit(const std::string& param, double value, double limit, const std::string& limit_name) {
  if (value > limit)
    throw HttpError(413, param, exact(value) + " exceeds the server limit " + limit_name + " = " + exact(limit));
}

int read_side(QueryReader& q, const std::string& name, int fallback, int limit, const std::string& limit_name) {
  auto v = q.integer(name);
  if (!v) return fallback;
  if (*v < 1) throw HttpError(400, name, std::to_string(*v) + " must be at least 1 pixel");
  check_limit(name, double(*v), limit, limit_name);
  return int(*v);
}

void read_position(QueryReader& q, RenderRequest& r) {
  bool cells = q.has("x") || q.has("y");
  bool geo = q.has("lat") || q.has("lon");
  if (cells && geo) throw HttpError(400, q.has("lat") ? "lat" : "lon", "give either x and y or lat and lon, not both");
  r.geographic = geo;
  if (geo) {
    r.lat = q.required_number("lat");
    r.lon = q.required_number("lon");
    check_closed_range("lat", r.lat, -90, 90, "degrees");
    check_closed_range("lon", r.lon, -180, 180, "degrees");
  } else {
    r.x = q.required_number("x");
    r.y = q.required_number("y");
    // Beyond 2^40 cells a double no longer resolves a sub-cell step.
    check_closed_range("x", r.x, -1099511627776.0, 1099511627776.0, "cells");
    check_closed_range("y", r.y, -1099511627776.0, 1099511627776.0, "cells");
  }
  r.alt_m = q.required_number("alt");
  check_closed_range("alt", r.alt_m, -1e6, 1e7, "metres");
  auto ref = q.text("alt_ref").value_or("msl");
  if (ref != "msl" && ref != "agl") throw HttpError(400, "alt_ref", "\"" + ref + "\" is not msl or agl");
  r.alt_agl = ref == "agl";
}

// look_at_x/look_at_y or look_at_lat/look_at_lon [+ look_at_alt]: instead of heading and pitch.
void read_look_at(QueryReader& q, RenderRequest& r) {
  const bool cells = q.has("look_at_x") || q.has("look_at_y");
  const bool geo = q.has("look_at_lat") || q.has("look_at_lon");
  if (!cells && !geo) {
    if (q.has("look_at_alt")) throw HttpError(400, "look_at_alt", "needs look_at_x and look_at_y (or look_at_lat and look_at_lon)");
    return;
  }
  if (cells && geo) throw HttpError(400, "look_at_lat", "give either look_at_x and look_at_y or look_at_lat and look_at_lon, not both");
  for (const char* p : {"heading", "pitch"})
    if (q.has(p)) throw HttpError(400, p, "a look-at point computes heading and pitch: give one or the other");
  RenderRequest::LookAt a;
  a.geographic = geo;
  if (geo) {
    a.lat = q.required_number("look_at_lat");
    a.lon = q.required_number("look_at_lon");
    check_closed_range("look_at_lat", a.lat, -90, 90, "degrees");
    check_closed_range("look_at_lon", a.lon, -180, 180, "degrees");
  } else {
    a.x = q.required_number("look_at_x");
    a.y = q.required_number("look_at_y");
    check_closed_range("look_at_x", a.x, -1099511627776.0, 1099511627776.0, "cells");
    check_closed_range("look_at_y", a.y, -1099511627776.0, 1099511627776.0, "cells");
  }
  a.alt_m = q.number("look_at_alt");
  if (a.alt_m) check_closed_range("look_at_alt", *a.alt_m, -1e6, 1e7, "metres");
  r.look_at = a;
}

}  // namespace

Rgb parse_rgb_hex(const std::string& text, const std::string& param) {
  std::string hex = !text.empty() && text[0] == '#' ? text.substr(1) : text;
  auto digit = [](char c) { return std::isxdigit(static_cast<unsigned char>(c)) != 0; };
  if (hex.size() != 6 || !std::all_of(hex.begin(), hex.end(), digit))
    throw HttpError(400, param, "\"" + text + "\" is not a colour RRGGBB (six hex digits)");
  auto byte = [&](int i) { return std::uint8_t(std::stoi(hex.substr(i, 2), nullptr, 16)); };
  return Rgb{byte(0), byte(2), byte(4)};
}

RenderRequest parse_render_request(QueryReader& q, const ServerLimits& limits, const RenderDefaults& d) {
  RenderRequest r;
  r.dataset = q.required_text("dataset");
  read_position(q, r);
  r.heading = q.number("heading").value_or(d.heading);
  check_closed_range("heading", r.heading, -1e6, 1e6, "degrees");
  r.pitch = q.number("pitch").value_or(d.pitch);
  check_open_range("pitch", r.pitch, -90, 90, "degrees");
  r.fov = q.number("fov").value_or(d.fov);
  check_open_range("fov", r.fov, 0, 180, "degrees");
  r.width = read_side(q, "width", d.width, limits.max_width, "max_width");
  r.height = read_side(q, "height", d.height, limits.max_height, "max_height");
  check_limit(q.has("width") ? "width" : "height", double(r.width) * r.height, double(limits.max_pixels),
              "max_pixels (width * height)");
  r.distance = q.number("distance").value_or(d.distance);
  if (!(r.distance > 0)) throw HttpError(400, "distance", exact(r.distance) + " must be > 0 cells");
  check_limit("distance", r.distance, limits.max_distance, "max_distance");
  // `quality` is the preset (fast, ...) and, given a second time as a number, the JPEG/WebP quality:
  // quality=fast&quality=85; a number alone keeps the default preset.
  r.quality = d.quality;
  bool preset_given = false;
  for (const std::string& v : q.texts("quality", 2)) {
    char* end = nullptr;
    long n = !v.empty() && std::isdigit(static_cast<unsigned char>(v[0])) ? std::strtol(v.c_str(), &end, 10) : -1;
    if (end && *end == 0) {
      if (r.image_quality) throw HttpError(400, "quality", "two image qualities given; give one number 1..100");
      if (n < 1 || n > 100) throw HttpError(400, "quality", v + " is outside the image quality range 1..100");
      r.image_quality = int(n);
      continue;
    }
    if (preset_given) throw HttpError(400, "quality", "two presets given; give one");
    preset_given = true;
    r.quality = v;
  }
  try {
    quality_preset(r.quality);
  } catch (const std::exception&) {
    std::string names;
    for (auto& n : quality_names()) names += (names.empty() ? "" : ", ") + n;
    throw HttpError(400, "quality", "\"" + r.quality + "\" is not one of " + names + " (or an image quality 1..100)");
  }
  if (auto sky = q.text("sky")) r.sky = parse_rgb_hex(*sky, "sky");
  if (auto fog = q.number("fog")) {
    if (!(*fog > 0)) throw HttpError(400, "fog", exact(*fog) + " must be > 0 cells");
    r.fog = *fog;
  }
  r.exaggeration = q.number("exaggeration").value_or(1.0);
  if (!(r.exaggeration > 0 && r.exaggeration <= 1000))
    throw HttpError(400, "exaggeration", exact(r.exaggeration) + " is outside (0, 1000]");
  if (auto sea = q.number("sea_level")) {
    check_closed_range("sea_level", *sea, -1e6, 1e7, "metres");
    r.sea_level = *sea;
  }
  if (auto water = q.text("water")) r.water = parse_rgb_hex(*water, "water");
  if (auto curvature = q.text("curvature")) {
    if (*curvature != "on" && *curvature != "off")
      throw HttpError(400, "curvature", "\"" + *curvature + "\" is not on or off");
    r.curvature = *curvature == "on";
  }
  r.refraction = q.number("refraction").value_or(0.13);
  if (!(r.refraction >= -1 && r.refraction < 1))
    throw HttpError(400, "refraction", exact(r.refraction) + " is outside [-1, 1)");
  read_look_at(q, r);
  r.format = q.text("format").value_or("");
  if (r.format == "jpg") r.format = "jpeg";
  if (!r.format.empty() && r.format != "png" && r.format != "jpeg" && r.format != "webp" && r.format != "depth")
    throw HttpError(400, "format", "\"" + r.format + "\" is not png, jpeg, webp or depth");
  r.depth = r.format == "depth";
  q.refuse_unknown();
  return r;
}

std::string RenderRequest::canonical() const {
  std::string s = "render/1|dataset=" + dataset;
  if (geographic)
    s += "|lat=" + exact(lat) + "|lon=" + exact(lon);
  else
    s += "|x=" + exact(x) + "|y=" + exact(y);
  s += "|alt=" + exact(alt_m) + (alt_agl ? "|agl" : "|msl");
  s += "|heading=" + exact(heading) + "|pitch=" + exact(pitch) + "|fov=" + exact(fov);
  s += "|size=" + std::to_string(width) + "x" + std::to_string(height);
  s += "|distance=" + exact(distance) + "|quality=" + quality;
  if (sky) s += "|sky=" + std::to_string(sky->r) + "," + std::to_string(sky->g) + "," + std::to_string(sky->b);
  if (fog) s += "|fog=" + exact(*fog);
  s += "|" + (depth ? std::string("depth") : format);
  if (image_quality && (format == "jpeg" || format == "webp")) s += "|q=" + std::to_string(*image_quality);
  // Appended only when given, so the ETags of requests without them are unchanged.
  if (exaggeration != 1) s += "|exaggeration=" + exact(exaggeration);
  if (look_at) {
    s += look_at->geographic ? "|look_at_lat=" + exact(look_at->lat) + "|look_at_lon=" + exact(look_at->lon)
                             : "|look_at_x=" + exact(look_at->x) + "|look_at_y=" + exact(look_at->y);
    if (look_at->alt_m) s += "|look_at_alt=" + exact(*look_at->alt_m);
  }
  if (sea_level) s += "|sea_level=" + exact(*sea_level);
  if (water != Rgb{0x1E, 0x50, 0x82})
    s += "|water=" + std::to_string(water.r) + "," + std::to_string(water.g) + "," + std::to_string(water.b);
  if (curvature) s += *curvature ? "|curvature=on" : "|curvature=off";
  if (refraction != 0.13) s += "|refraction=" + exact(refraction);
  return s;
}

}  // namespace voxel::server
