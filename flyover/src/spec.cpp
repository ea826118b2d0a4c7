// Parsing a flyover spec: every field checked for type and domain, errors named by JSON pointer.
#include "spec.hpp"

#include <cmath>
#include <initializer_list>

#include "voxel/core/error.hpp"
#include "voxel/core/number_text.hpp"
#include "voxel/render/camera.hpp"
#include "voxel/render/params.hpp"

namespace voxel::flyover {

using nlohmann::json;

std::string pointer(const std::string& base, const std::string& key) {
  std::string escaped;  // RFC 6901: '~' -> "~0", '/' -> "~1"
  for (char c : key) {
    if (c == '~')
      escaped += "~0";
    else if (c == '/')
      escaped += "~1";
    else
      escaped += c;
  }
  return base + "/" + escaped;
}

std::string pointer(const std::string& base, std::size_t index) { return base + "/" + std::to_string(index); }

namespace {

std::string type_name(const json& j) { return j.type_name(); }

// Shown as the root when the spec itself is wrong (an empty pointer reads badly in a message).
std::string subject_of(const std::string& ptr) { return ptr.empty() ? "/" : ptr; }

void require_object(const json& j, const std::string& ptr) {
  if (!j.is_object()) throw Error(subject_of(ptr), "must be a JSON object, not " + type_name(j));
}

void check_keys(const json& j, const std::string& ptr, std::initializer_list<const char*> known) {
  for (const auto& [key, value] : j.items()) {
    bool ok = false;
    for (const char* k : known) ok = ok || key == k;
    if (ok) continue;
    std::string list;
    for (const char* k : known) list += std::string(list.empty() ? "" : ", ") + k;
    throw Error(pointer(ptr, key), "unknown field (known here: " + list + ")");
  }
}

std::optional<double> opt_number(const json& obj, const std::string& ptr, const char* key) {
  if (!obj.contains(key) || obj[key].is_null()) return std::nullopt;
  const json& v = obj[key];
  if (!v.is_number()) throw Error(pointer(ptr, key), "must be a number, not " + type_name(v));
  const double d = v.get<double>();
  if (!std::isfinite(d)) throw Error(pointer(ptr, key), "must be finite");
  return d;
}

double number(const json& obj, const std::string& ptr, const char* key) {
  auto v = opt_number(obj, ptr, key);
  if (!v) throw Error(pointer(ptr, key), "is missing (a number is required)");
  return *v;
}

std::optional<std::int64_t> opt_integer(const json& obj, const std::string& ptr, const char* key) {
  auto v = opt_number(obj, ptr, key);
  if (!v) return std::nullopt;
  if (*v != std::floor(*v) || std::abs(*v) > 9e15)
    throw Error(pointer(ptr, key), number_text(*v) + " must be a whole number");
  return std::int64_t(*v);
}

std::optional<std::string> opt_string(const json& obj, const std::string& ptr, const char* key) {
  if (!obj.contains(key) || obj[key].is_null()) return std::nullopt;
  if (!obj[key].is_string()) throw Error(pointer(ptr, key), "must be a string, not " + type_name(obj[key]));
  return obj[key].get<std::string>();
}

// [r, g, b], each a whole number in [0, 255] (the spec's colours: render.sky, render.water).
std::optional<Rgb> opt_rgb(const json& obj, const std::string& ptr, const char* key) {
  if (!obj.contains(key) || obj[key].is_null()) return std::nullopt;
  const json& s = obj[key];
  const std::string sp = pointer(ptr, key);
  if (!s.is_array() || s.size() != 3) throw Error(sp, "must be [r, g, b] with each in [0, 255]");
  int c[3];
  for (int i = 0; i < 3; ++i) {
    if (!s[i].is_number_integer() || s[i].get<int>() < 0 || s[i].get<int>() > 255)
      throw Error(pointer(sp, std::size_t(i)), "must be a whole number in [0, 255]");
    c[i] = s[i].get<int>();
  }
  return Rgb{std::uint8_t(c[0]), std::uint8_t(c[1]), std::uint8_t(c[2])};
}

void check_range(double v, double lo, double hi, bool lo_open, bool hi_open, const std::string& ptr,
                 const std::string& unit) {
  const bool below = lo_open ? v <= lo : v < lo;
  const bool above = hi_open ? v >= hi : v > hi;
  if (below || above)
    throw Error(ptr, number_text(v) + " is outside " + (lo_open ? "(" : "[") + number_text(lo) + ", " +
                         number_text(hi) + (hi_open ? ")" : "]") + (unit.empty() ? "" : " " + unit));
}

// A value checked against its row of the parameter table (voxel/render/params.hpp), the domain
// the same parameter has over HTTP and in `voxel render`; the error names the JSON pointer.
double checked(const std::string& row, double v, const std::string& ptr) {
  if (auto e = domain_error(render_param(row), v)) throw Error(ptr, *e);
  return v;
}

// A string that must be one of its row's choices.
std::optional<std::string> opt_choice(const json& obj, const std::string& ptr, const char* key,
                                      const std::string& row) {
  auto v = opt_string(obj, ptr, key);
  if (v)
    if (auto e = choice_error(render_param(row), *v)) throw Error(pointer(ptr, key), *e);
  return v;
}

bool parse_alt_ref(const json& obj, const std::string& ptr) {
  return opt_choice(obj, ptr, "alt_ref", "alt_ref").value_or("msl") == "agl";
}

// x, y (cells) or lat, lon (degrees); exactly one of the two pairs, both members present. `row`
// prefixes the table's rows: "" for the camera, "look_at_" for the target. Longitudes stay in
// [-180, 180]: a path across the antimeridian needs no unwrapped ones (GeoRef wraps a longitude
// into the dataset's branch, geodesics take the short way).
Place parse_place(const json& obj, const std::string& ptr, const std::string& row = "") {
  const bool cells = obj.contains("x") || obj.contains("y");
  const bool geo = obj.contains("lat") || obj.contains("lon");
  if (cells && geo) throw Error(ptr, "give either x, y (cells) or lat, lon (degrees), not both");
  if (!cells && !geo) throw Error(pointer(ptr, "x"), "is missing (give x, y in cells or lat, lon in degrees)");
  Place p;
  p.geographic = geo;
  if (geo) {
    p.lat = checked(row + "lat", number(obj, ptr, "lat"), pointer(ptr, "lat"));
    p.lon = checked(row + "lon", number(obj, ptr, "lon"), pointer(ptr, "lon"));
  } else {
    p.x = checked(row + "x", number(obj, ptr, "x"), pointer(ptr, "x"));
    p.y = checked(row + "y", number(obj, ptr, "y"), pointer(ptr, "y"));
  }
  return p;
}

KeyframeSpec parse_keyframe(const json& k, const std::string& ptr) {
  require_object(k, ptr);
  check_keys(k, ptr, {"t", "x", "y", "lat", "lon", "alt", "alt_ref", "heading", "pitch"});
  KeyframeSpec f;
  f.place = parse_place(k, ptr);
  f.alt_m = checked("alt", number(k, ptr, "alt"), pointer(ptr, "alt"));
  f.agl = parse_alt_ref(k, ptr);
  f.t = opt_number(k, ptr, "t");
  f.heading = opt_number(k, ptr, "heading");
  f.pitch = opt_number(k, ptr, "pitch");
  if (f.heading) checked("heading", *f.heading, pointer(ptr, "heading"));
  if (f.pitch) checked("pitch", *f.pitch, pointer(ptr, "pitch"));
  return f;
}

AngleMode parse_mode(const std::string& s, const std::string& ptr) {
  if (s == "keyframes") return AngleMode::keyframes;
  if (s == "fixed") return AngleMode::fixed;
  if (s == "path") return AngleMode::path;
  if (s == "target") return AngleMode::target;
  throw Error(ptr, "\"" + s + "\" is not one of keyframes, fixed, path, target");
}

// "heading": "path" | {"mode": "fixed", "deg": 30} | {"mode": "path", "offset": -10} ...
std::optional<AngleSpec> parse_angle(const json& spec, const char* key) {
  if (!spec.contains(key) || spec[key].is_null()) return std::nullopt;
  const std::string ptr = pointer("", key);
  const json& j = spec[key];
  AngleSpec a;
  if (j.is_string()) {
    a.mode = parse_mode(j.get<std::string>(), ptr);
    if (a.mode == AngleMode::fixed) throw Error(ptr, "fixed needs a value: {\"mode\": \"fixed\", \"deg\": ...}");
    return a;
  }
  require_object(j, ptr);
  check_keys(j, ptr, {"mode", "deg", "offset"});
  auto mode = opt_string(j, ptr, "mode");
  if (!mode) throw Error(pointer(ptr, "mode"), "is missing (keyframes, fixed, path or target)");
  a.mode = parse_mode(*mode, pointer(ptr, "mode"));
  if (a.mode == AngleMode::fixed) {
    a.value = number(j, ptr, "deg");
    if (j.contains("offset")) throw Error(pointer(ptr, "offset"), "is only for path or target");
  } else {
    if (j.contains("deg")) throw Error(pointer(ptr, "deg"), "is only for mode fixed");
    a.value = opt_number(j, ptr, "offset").value_or(0);
  }
  checked("heading", a.value, ptr);  // an angle or an offset: the domain of headings
  return a;
}

Interpolation parse_interpolation(const json& spec) {
  auto s = opt_string(spec, "", "interpolation");
  if (!s || *s == "catmull-rom" || *s == "catmull_rom") return Interpolation::catmull_rom;
  if (*s == "linear") return Interpolation::linear;
  if (*s == "geodesic") return Interpolation::geodesic;
  throw Error("/interpolation", "\"" + *s + "\" is not one of linear, catmull-rom, geodesic");
}

// render.labels ["TEXT@LAT,LON", ...], render.north_arrow, render.scale_bar (booleans),
// render.title, render.font: the parameter table's rows, errors naming the pointer.
void parse_overlays(const json& j, const std::string& ptr, RenderSpec& r) {
  if (j.contains("labels") && !j["labels"].is_null()) {
    const std::string lp = pointer(ptr, "labels");
    if (!j["labels"].is_array()) throw Error(lp, "must be an array of \"TEXT@LAT,LON\" strings");
    overlay::check_label_count(j["labels"].size(), lp);
    for (std::size_t i = 0; i < j["labels"].size(); ++i) {
      const json& l = j["labels"][i];
      const std::string ip = lp + "/" + std::to_string(i);
      if (!l.is_string()) throw Error(ip, l.dump() + " is not a \"TEXT@LAT,LON\" string");
      r.labels.push_back(overlay::parse_label(l.get<std::string>(), ip));
    }
  }
  for (const char* key : {"north_arrow", "scale_bar"}) {
    if (!j.contains(key) || j[key].is_null()) continue;
    if (!j[key].is_boolean()) throw Error(pointer(ptr, key), j[key].dump() + " is not true or false");
    (std::string(key) == "north_arrow" ? r.north_arrow : r.scale_bar) = j[key].get<bool>();
  }
  if (j.contains("title") && !j["title"].is_null()) {
    const std::string tp = pointer(ptr, "title");
    if (!j["title"].is_string()) throw Error(tp, j["title"].dump() + " is not a string");
    r.title = j["title"].get<std::string>();
    if (auto e = text_error(render_param("title"), r.title)) throw Error(tp, *e);
  }
  if (j.contains("font") && !j["font"].is_null()) {  // a path; whether it is a font: plan_flyover
    const std::string fp = pointer(ptr, "font");
    if (!j["font"].is_string()) throw Error(fp, j["font"].dump() + " is not a string (a font file's path)");
    r.font = j["font"].get<std::string>();
    if (auto e = text_error(render_param("font"), *r.font)) throw Error(fp, *e);
  }
}

RenderSpec parse_render(const json& spec, const FlyoverLimits& limits) {
  RenderSpec r;
  if (!spec.contains("render")) return r;
  const std::string ptr = "/render";
  const json& j = spec["render"];
  require_object(j, ptr);
  check_keys(j, ptr,
             {"width", "height", "quality", "fov", "distance", "fog", "sky", "vertical_exaggeration", "sea_level",
              "water", "curvature", "refraction", "tolerance", "labels", "north_arrow", "scale_bar", "title", "font"});
  // The table's domains (CameraLimits{} for width, height and distance), named by spec pointers.
  auto w = opt_integer(j, ptr, "width"), h = opt_integer(j, ptr, "height");
  if (w) checked("width", double(*w), pointer(ptr, "width"));
  if (h) checked("height", double(*h), pointer(ptr, "height"));
  r.width = int(w.value_or(r.width));
  r.height = int(h.value_or(r.height));
  if (std::int64_t(r.width) * r.height > limits.max_pixels_per_frame)
    throw Error(pointer(ptr, "width"), std::to_string(r.width) + " x " + std::to_string(r.height) +
                                           " pixels is over the limit of " +
                                           std::to_string(limits.max_pixels_per_frame) + " per frame");
  r.quality = opt_choice(j, ptr, "quality", "quality").value_or(r.quality);
  r.fov = checked("fov", opt_number(j, ptr, "fov").value_or(r.fov), pointer(ptr, "fov"));
  r.distance = checked("distance", opt_number(j, ptr, "distance").value_or(r.distance), pointer(ptr, "distance"));
  r.fog = opt_number(j, ptr, "fog");
  if (r.fog) checked("fog", *r.fog, pointer(ptr, "fog"));
  r.sky = opt_rgb(j, ptr, "sky");
  r.vertical_exaggeration =
      checked("exaggeration", opt_number(j, ptr, "vertical_exaggeration").value_or(r.vertical_exaggeration),
              pointer(ptr, "vertical_exaggeration"));
  r.sea_level = opt_number(j, ptr, "sea_level");
  if (r.sea_level) checked("sea_level", *r.sea_level, pointer(ptr, "sea_level"));
  r.water = opt_rgb(j, ptr, "water");
  if (j.contains("curvature") && !j["curvature"].is_null()) {
    const json& c = j["curvature"];
    const std::string cp = pointer(ptr, "curvature");
    if (c.is_boolean())
      r.curvature = c.get<bool>();
    else if (c.is_string() && !choice_error(render_param("curvature"), c.get<std::string>()))
      r.curvature = c == "on";
    else
      throw Error(cp, c.dump() + " is not \"on\", \"off\", true or false");
  }
  r.refraction =
      checked("refraction", opt_number(j, ptr, "refraction").value_or(r.refraction), pointer(ptr, "refraction"));
  r.tolerance = opt_number(j, ptr, "tolerance");
  if (r.tolerance) checked("tolerance", *r.tolerance, pointer(ptr, "tolerance"));
  parse_overlays(j, ptr, r);
  return r;
}

ClearanceSpec parse_clearance(const json& spec, bool any_agl) {
  ClearanceSpec c;
  c.enabled = any_agl;
  if (!spec.contains("clearance") || spec["clearance"].is_null()) return c;
  const std::string ptr = "/clearance";
  const json& j = spec["clearance"];
  if (j.is_boolean()) {
    if (!j.get<bool>() && any_agl)
      throw Error(ptr, "cannot be false with agl keyframes (agl altitudes are measured from the smoothed ground)");
    c.enabled = j.get<bool>();
    return c;
  }
  require_object(j, ptr);
  check_keys(j, ptr, {"min_m", "smoothing_m"});
  c.enabled = true;
  c.min_m = opt_number(j, ptr, "min_m").value_or(c.min_m);
  check_range(c.min_m, 0, 1e6, false, false, pointer(ptr, "min_m"), "metres");
  c.smoothing_m = opt_number(j, ptr, "smoothing_m").value_or(c.smoothing_m);
  check_range(c.smoothing_m, 0, 1e7, false, false, pointer(ptr, "smoothing_m"), "metres");
  return c;
}

ContactSheetSettings parse_contact_sheet(const json& spec) {
  ContactSheetSettings c;
  if (!spec.contains("contact_sheet") || spec["contact_sheet"].is_null()) return c;
  const std::string ptr = "/contact_sheet";
  const json& j = spec["contact_sheet"];
  require_object(j, ptr);
  check_keys(j, ptr, {"count", "columns", "thumb_width"});
  c.count = int(opt_integer(j, ptr, "count").value_or(c.count));
  check_range(c.count, 0, 400, false, false, pointer(ptr, "count"), "frames");
  c.columns = int(opt_integer(j, ptr, "columns").value_or(c.columns));
  check_range(c.columns, 1, 40, false, false, pointer(ptr, "columns"), "");
  c.thumb_width = int(opt_integer(j, ptr, "thumb_width").value_or(c.thumb_width));
  check_range(c.thumb_width, 8, 2048, false, false, pointer(ptr, "thumb_width"), "pixels");
  return c;
}

std::optional<TargetSpec> parse_target(const json& spec) {
  if (!spec.contains("target") || spec["target"].is_null()) return std::nullopt;
  const std::string ptr = "/target";
  const json& j = spec["target"];
  require_object(j, ptr);
  check_keys(j, ptr, {"x", "y", "lat", "lon", "alt", "alt_ref"});
  TargetSpec t;
  t.place = parse_place(j, ptr, "look_at_");
  t.alt_m = opt_number(j, ptr, "alt");
  if (t.alt_m) checked("look_at_alt", *t.alt_m, pointer(ptr, "alt"));
  t.agl = parse_alt_ref(j, ptr);
  return t;
}

void parse_times(Spec& s) {
  if (s.speed_mps) {
    for (std::size_t i = 0; i < s.keyframes.size(); ++i)
      if (s.keyframes[i].t)
        throw Error(pointer(pointer("/keyframes", i), "t"),
                    "give either t on every keyframe or a top-level speed, not both");
    return;
  }
  for (std::size_t i = 0; i < s.keyframes.size(); ++i) {
    const std::string ptr = pointer(pointer("/keyframes", i), "t");
    const auto& t = s.keyframes[i].t;
    if (!t) throw Error(ptr, "is missing (every keyframe needs t in seconds, or give a top-level speed)");
    if (i == 0 && *t != 0) throw Error(ptr, number_text(*t) + " must be 0: frame k is at time k / fps");
    if (i > 0 && !(*t > *s.keyframes[i - 1].t))
      throw Error(ptr, number_text(*t) + " is not after the previous keyframe's t = " +
                           number_text(*s.keyframes[i - 1].t) + " (times must increase)");
  }
}

void check_angle_sources(const Spec& s) {
  for (std::size_t i = 0; i < s.keyframes.size(); ++i) {
    const std::string base = pointer("/keyframes", i);
    if (s.heading.mode == AngleMode::keyframes && !s.keyframes[i].heading)
      throw Error(pointer(base, "heading"), "is missing (heading mode keyframes)");
    if (s.pitch.mode == AngleMode::keyframes && !s.keyframes[i].pitch)
      throw Error(pointer(base, "pitch"), "is missing (pitch mode keyframes)");
  }
  if ((s.heading.mode == AngleMode::target || s.pitch.mode == AngleMode::target) && !s.target)
    throw Error("/target", "is missing (heading or pitch mode target needs a target point)");
  if (s.pitch.mode == AngleMode::target && !s.target->alt_m)
    throw Error("/target/alt", "is missing (pitch mode target needs the target's altitude)");
  if (s.pitch.mode == AngleMode::fixed) checked("pitch", s.pitch.value, "/pitch/deg");
}

// {"type": "orbit", "center": {x, y | lat, lon}, "radius_m", "alt", "alt_ref", "start_deg", "turns",
//  "duration", "look_at": {"alt", "alt_ref"}}: keyframes and a target made from it (spec.hpp).
void parse_orbit(const json& j, Spec& s) {
  const std::string ptr = "/path";
  require_object(j, ptr);
  check_keys(j, ptr, {"type", "center", "radius_m", "alt", "alt_ref", "start_deg", "turns", "duration", "look_at"});
  auto type = opt_string(j, ptr, "type");
  if (!type) throw Error(pointer(ptr, "type"), "is missing (the only path type is \"orbit\")");
  if (*type != "orbit") throw Error(pointer(ptr, "type"), "\"" + *type + "\" is not a path type (orbit)");
  if (!j.contains("center")) throw Error(pointer(ptr, "center"), "is missing ({x, y} or {lat, lon})");
  const std::string cp = pointer(ptr, "center");
  require_object(j["center"], cp);
  check_keys(j["center"], cp, {"x", "y", "lat", "lon"});
  const Place centre = parse_place(j["center"], cp);
  OrbitSpec o;
  o.radius_m = number(j, ptr, "radius_m");
  check_range(o.radius_m, 0, 1e8, true, false, pointer(ptr, "radius_m"), "metres");
  o.start_deg = opt_number(j, ptr, "start_deg").value_or(o.start_deg);
  check_range(o.start_deg, -1e6, 1e6, false, false, pointer(ptr, "start_deg"), "degrees");
  o.turns = opt_number(j, ptr, "turns").value_or(o.turns);
  check_range(o.turns, -1000, 1000, false, false, pointer(ptr, "turns"), "turns");
  if (o.turns == 0) throw Error(pointer(ptr, "turns"), "0 turns is not an orbit");
  o.duration = number(j, ptr, "duration");
  check_range(o.duration, 0, 1e6, true, false, pointer(ptr, "duration"), "seconds");
  KeyframeSpec k;
  k.place = centre;
  k.alt_m = checked("alt", number(j, ptr, "alt"), pointer(ptr, "alt"));
  k.agl = parse_alt_ref(j, ptr);
  k.t = 0;
  s.keyframes.push_back(k);
  k.t = o.duration;
  s.keyframes.push_back(k);
  // The camera looks at the centre: by default the ground there (agl 0).
  TargetSpec t;
  t.place = centre;
  t.alt_m = 0;
  t.agl = true;
  if (j.contains("look_at")) {
    const std::string lp = pointer(ptr, "look_at");
    require_object(j["look_at"], lp);
    check_keys(j["look_at"], lp, {"alt", "alt_ref"});
    t.alt_m = checked("look_at_alt", opt_number(j["look_at"], lp, "alt").value_or(0), pointer(lp, "alt"));
    t.agl = !j["look_at"].contains("alt_ref") || parse_alt_ref(j["look_at"], lp);
  }
  s.target = t;
  s.orbit = o;
}

}  // namespace

Spec parse_spec(const json& j, const FlyoverLimits& limits) {
  require_object(j, "");
  check_keys(j, "",
             {"description", "name", "fps", "frame_count", "speed", "interpolation", "heading", "pitch", "target",
              "clearance", "render", "contact_sheet", "png_level", "keyframes", "path"});
  Spec s;
  if (j.contains("path")) {
    for (const char* k : {"keyframes", "speed", "target", "interpolation"})
      if (j.contains(k)) throw Error(pointer("", k), "cannot be given with a path (the orbit defines it)");
    parse_orbit(j["path"], s);
  } else if (!j.contains("keyframes"))
    throw Error("/keyframes", "is missing (an array of at least two keyframes)");
  const json& keys = s.orbit ? json::array({json::object(), json::object()}) : j["keyframes"];
  if (!keys.is_array()) throw Error("/keyframes", "must be an array, not " + type_name(keys));
  if (keys.size() < 2) throw Error("/keyframes", "needs at least two keyframes, has " + std::to_string(keys.size()));
  if (keys.size() > 100000) throw Error("/keyframes", "has more than 100000 keyframes");
  for (std::size_t i = 0; i < keys.size(); ++i) {
    if (!s.orbit) s.keyframes.push_back(parse_keyframe(keys[i], pointer("/keyframes", i)));
    if (s.keyframes[i].place.geographic != s.keyframes[0].place.geographic)
      throw Error(pointer("/keyframes", i), std::string("is ") +
                                                (s.keyframes[i].place.geographic ? "geographic" : "in cells") +
                                                " but keyframe 0 is not: use one kind for all keyframes");
  }
  s.geographic = s.keyframes[0].place.geographic;

  s.fps = opt_number(j, "", "fps");
  auto count = opt_integer(j, "", "frame_count");
  if (s.fps && count) throw Error("/frame_count", "give either fps or frame_count, not both");
  if (!s.fps && !count) throw Error("/fps", "is missing (give fps or frame_count)");
  if (s.fps) check_range(*s.fps, 0, 10000, true, false, "/fps", "frames per second");
  if (count) {
    if (*count < 2) throw Error("/frame_count", std::to_string(*count) + " must be at least 2");
    if (*count > limits.max_frames)
      throw Error("/frame_count",
                  std::to_string(*count) + " frames is over the limit of " + std::to_string(limits.max_frames));
    s.frame_count = int(*count);
  }
  s.speed_mps = opt_number(j, "", "speed");
  if (s.speed_mps) check_range(*s.speed_mps, 0, 1e8, true, false, "/speed", "metres per second");
  parse_times(s);

  s.interpolation = parse_interpolation(j);
  if (s.interpolation == Interpolation::geodesic && !s.geographic)
    throw Error("/interpolation", "geodesic needs geographic keyframes (lat, lon)");

  const auto& k0 = s.keyframes[0];
  s.heading = parse_angle(j, "heading").value_or(AngleSpec{k0.heading ? AngleMode::keyframes : AngleMode::path, 0});
  s.pitch = parse_angle(j, "pitch").value_or(AngleSpec{k0.pitch ? AngleMode::keyframes : AngleMode::fixed, 0});
  if (s.orbit) {  // looks at the centre unless told otherwise
    s.heading = parse_angle(j, "heading").value_or(AngleSpec{AngleMode::target, 0});
    s.pitch = parse_angle(j, "pitch").value_or(AngleSpec{AngleMode::target, 0});
  } else {
    s.target = parse_target(j);
  }
  check_angle_sources(s);

  bool any_agl = false;
  for (const auto& k : s.keyframes) any_agl = any_agl || k.agl;
  s.clearance = parse_clearance(j, any_agl);
  s.render = parse_render(j, limits);
  s.contact_sheet = parse_contact_sheet(j);
  s.png_level = int(opt_integer(j, "", "png_level").value_or(s.png_level));
  check_range(s.png_level, 0, 9, false, false, "/png_level", "(zlib level)");
  return s;
}

}  // namespace voxel::flyover
