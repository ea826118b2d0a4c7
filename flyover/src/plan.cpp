// plan_flyover: spec -> validated plan with one camera per frame (frame k at time k / fps).
#include <cmath>

#include "camera_path.hpp"
#include "hash.hpp"
#include "spec.hpp"
#include "voxel/core/error.hpp"
#include "voxel/flyover/flyover.hpp"
#include "voxel/ingest/georef.hpp"
#include "voxel/render/quality_json.hpp"

namespace voxel {

using nlohmann::json;

namespace {

json scene_json(const Scene& s) {
  auto rgb = [](const Rgb& c) { return json::array({c.r, c.g, c.b}); };
  json j = {{"sky_flat", s.sky_flat ? rgb(*s.sky_flat) : json()},
            {"sky_horizon", rgb(s.sky_horizon)},
            {"sky_zenith", rgb(s.sky_zenith)},
            {"fog", s.fog_distance ? json(*s.fog_distance) : json()},
            {"vertical_exaggeration", s.vertical_exaggeration}};
  // Issue 10's settings only when not the defaults, so frames of older plans keep their hashes.
  const Scene d;
  if (s.sea_level) j["sea_level"] = *s.sea_level;
  if (s.water != d.water) j["water"] = rgb(s.water);
  if (s.curvature) j["curvature"] = *s.curvature;
  if (s.refraction != d.refraction) j["refraction"] = s.refraction;
  if (s.earth_radius_m != d.earth_radius_m) j["earth_radius_m"] = s.earth_radius_m;
  return j;
}

json camera_json(const Camera& c) {
  return {
      {"x", c.x},         {"y", c.y},         {"z", c.z},           {"heading", c.heading_deg}, {"pitch", c.pitch_deg},
      {"fov", c.fov_deg}, {"width", c.width}, {"height", c.height}, {"distance", c.distance},   {"near", c.near}};
}

struct Timing {
  double fps;
  int count;
};

Timing frame_timing(const flyover::Spec& spec, double duration, const FlyoverLimits& limits) {
  if (spec.frame_count) return {double(*spec.frame_count - 1) / duration, *spec.frame_count};
  const double frames = std::floor(duration * *spec.fps + 1e-9) + 1;
  if (frames > limits.max_frames) {
    std::string why = std::to_string((long long)frames) + " frames (" + std::to_string(duration) + " s at " +
                      std::to_string(*spec.fps) + " fps) is over the limit of " + std::to_string(limits.max_frames);
    throw Error("/fps", why);
  }
  return {*spec.fps, int(frames)};
}

struct Prepared {
  flyover::Spec spec;
  Quality quality;
  Scene scene;
};

Prepared prepare(const json& j, const FlyoverLimits& limits) {
  Prepared p;
  p.spec = flyover::parse_spec(j, limits);
  try {
    p.quality = quality_preset(p.spec.render.quality);
    p.quality.tolerance = p.spec.render.tolerance;
  } catch (const Error& e) {
    throw Error("/render/quality", e.what());
  }
  p.scene.sky_flat = p.spec.render.sky;
  p.scene.fog_distance = p.spec.render.fog;
  p.scene.vertical_exaggeration = p.spec.render.vertical_exaggeration;
  p.scene.sea_level = p.spec.render.sea_level;
  if (p.spec.render.water) p.scene.water = *p.spec.render.water;
  p.scene.curvature = p.spec.render.curvature;
  p.scene.refraction = p.spec.render.refraction;
  return p;
}

// The spec's labels in cells through the dataset's georeference (Error naming the label's pointer);
// the font the spec's render.font where the front end takes one, else the front end's.
overlay::Spec overlays_of(const flyover::RenderSpec& r, const GeoRef* georef, const FlyoverLimits& limits) {
  overlay::Spec s;
  s.north_arrow = r.north_arrow;
  s.scale_bar = r.scale_bar;
  s.title = r.title;
  s.font = limits.default_font;
  if (r.font) {
    if (!limits.spec_font)
      throw Error("/render/font",
                  "a spec sent to the server names no font file: the server draws in its own (output.font)");
    s.font = *r.font;
  }
  for (std::size_t i = 0; i < r.labels.size(); ++i) {
    const std::string ptr = "/render/labels/" + std::to_string(i);
    if (!georef) throw Error(ptr, "labels at latitude/longitude need a georeferenced dataset");
    try {
      const auto cells = georef->lonlat_to_cells(r.labels[i].lon, r.labels[i].lat);
      s.labels.push_back({r.labels[i].text, cells[0], cells[1]});
    } catch (const Error& e) {
      throw Error(ptr, e.what());
    }
  }
  if (s.any()) {  // before any frame renders
    try {
      overlay::check_font(s.font);
    } catch (const Error& e) {  // "/render/font: /x.ttf: font file not found"
      if (r.font) throw Error("/render/font", e.what());
      throw;
    }
  }
  return s;
}

double convergence_at(const GeoRef& georef, const Camera& c) {
  try {
    const auto ll = georef.cells_to_lonlat(c.x, c.y);
    return georef.convergence_deg(ll[0], ll[1]);
  } catch (const Error&) {
    return 0;  // a camera beyond the CRS's domain: grid north
  }
}

}  // namespace

json parse_flyover_json(const std::string& text, const std::string& subject) {
  try {
    return json::parse(text);
  } catch (const json::parse_error& e) {
    throw Error(subject, std::string("is not JSON (a flyover spec must be a JSON object): ") + e.what());
  }
}

FlyoverPlan plan_flyover(const json& spec, const Terrain& terrain, const GeoRef* georef, const FlyoverLimits& limits) {
  Prepared p = prepare(spec, limits);
  // The Earth's radius at the dataset's centre, from its CRS's ellipsoid, as voxel render and the
  // server take it (map pairs: the mean radius).
  if (georef) p.scene.earth_radius_m = georef->earth_radius_m();
  flyover::CameraPath path(p.spec, terrain, georef);
  const Timing timing = frame_timing(p.spec, path.duration(), limits);

  FlyoverPlan plan;
  plan.spec = spec;
  plan.quality = p.quality;
  plan.scene = p.scene;
  plan.fps = timing.fps;
  plan.duration = path.duration();
  plan.keyframe_times = path.keyframe_times();
  plan.contact_sheet = p.spec.contact_sheet;
  plan.png.level = p.spec.png_level;
  const TerrainInfo& info = terrain.info();
  plan.dataset_name = info.name;
  plan.dataset_version = info.version;

  json common = {{"scene", scene_json(plan.scene)},
                 {"quality", quality_json(plan.quality)},
                 {"dataset", info.name},
                 {"dataset_version", info.version},
                 {"renderer", VOXEL_VERSION}};
  plan.overlays = overlays_of(p.spec.render, georef, limits);
  if (plan.overlays.any()) {  // a frame's image includes them, in this font
    common["overlays"] = spec["render"];
    common["font"] = plan.overlays.font;
  }
  plan.frames.reserve(timing.count);
  for (int k = 0; k < timing.count; ++k) {
    FlyoverFrame f = path.camera_at(k / timing.fps);
    f.index = k;
    try {
      validate(f.camera);
    } catch (const Error& e) {
      throw Error("/render", "frame " + std::to_string(k) + ": " + e.what());
    }
    if (plan.overlays.north_arrow && georef) f.convergence_deg = convergence_at(*georef, f.camera);
    json id = common;
    id["camera"] = camera_json(f.camera);
    f.hash = flyover::content_hash(id.dump());
    plan.frames.push_back(std::move(f));
  }
  json whole = common;
  whole["spec"] = spec;
  plan.settings_hash = flyover::content_hash(whole.dump());
  return plan;
}

std::vector<FlyoverFrame> sample_flyover_path(const json& spec, const Terrain& terrain, const GeoRef* georef,
                                              const std::vector<double>& times, const FlyoverLimits& limits) {
  Prepared p = prepare(spec, limits);
  flyover::CameraPath path(p.spec, terrain, georef);
  std::vector<FlyoverFrame> out;
  out.reserve(times.size());
  for (std::size_t i = 0; i < times.size(); ++i) {
    out.push_back(path.camera_at(times[i]));
    out.back().index = int(i);
  }
  return out;
}

}  // namespace voxel
