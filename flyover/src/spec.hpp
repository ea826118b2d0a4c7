#pragma once
// The flyover spec as typed values, parsed from JSON with every error naming its JSON pointer.
// Parsing knows nothing of the terrain; plan.cpp checks the spec against it.
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "voxel/flyover/flyover.hpp"
#include "voxel/overlay/label_text.hpp"
#include "voxel/render/camera.hpp"
#include "voxel/render/render.hpp"

namespace voxel::flyover {

enum class Interpolation { linear, catmull_rom, geodesic };
enum class AngleMode { keyframes, fixed, path, target };

struct Place {  // a point given in cells or geographically
  bool geographic = false;
  double x = 0, y = 0;      // cells
  double lat = 0, lon = 0;  // degrees
};

struct KeyframeSpec {
  Place place;
  double alt_m = 0;
  bool agl = false;
  std::optional<double> t, heading, pitch;
};

struct AngleSpec {
  AngleMode mode = AngleMode::keyframes;
  double value = 0;  // fixed: the angle; path/target: an offset added to it
};

struct TargetSpec {
  Place place;
  std::optional<double> alt_m;  // needed for pitch "target"
  bool agl = false;
};

struct ClearanceSpec {
  bool enabled = false;
  double min_m = 10;         // camera stays at least this far above the ground
  double smoothing_m = 250;  // half-width of the smoothing window along the path, horizontal metres
};

struct RenderSpec {
  // Unset: the renderer's defaults; domains: the parameter table (voxel/render/params.hpp).
  int width = Camera{}.width, height = Camera{}.height;
  std::string quality = "balanced";
  double fov = Camera{}.fov_deg, distance = Camera{}.distance;  // degrees, cells
  std::optional<double> fog;                                    // cells
  std::optional<Rgb> sky;
  double vertical_exaggeration = Scene{}.vertical_exaggeration;
  // Water and Earth curvature (issue 10), as HTTP sea_level, water, curvature, refraction.
  std::optional<double> sea_level;         // metres
  std::optional<Rgb> water;                // default Scene's
  std::optional<bool> curvature;           // unset: on for georeferenced datasets
  double refraction = Scene{}.refraction;  // K
  std::optional<double> tolerance;         // pixels (Quality::tolerance); unset: the preset's steps
  // Overlays (issue 29), as HTTP label, north_arrow, scale_bar, title: drawn on every frame.
  std::vector<overlay::GeoLabel> labels;
  bool north_arrow = false, scale_bar = false;
  std::string title;
  std::optional<std::string> font;  // render.font, a font file; unset: the front end's (FlyoverLimits)
};

// "path": {"type": "orbit", ...}: a circle around a centre at constant angular speed. The spec's
// keyframes are then two made from it (the centre, at t = 0 and t = duration), so times, agl and
// clearance work as for keyframes; the position comes from the circle.
struct OrbitSpec {
  double radius_m = 0;     // horizontal metres (cells x cell_size_m), > 0
  double start_deg = 180;  // bearing of the camera from the centre at t = 0, clockwise from (grid) north
  double turns = 1;        // revolutions over the duration; > 0 clockwise seen from above, < 0 anticlockwise
  double duration = 0;     // seconds, > 0
};

struct Spec {
  std::optional<OrbitSpec> orbit;
  std::vector<KeyframeSpec> keyframes;
  bool geographic = false;  // all keyframes geographic (mixing is an error)
  Interpolation interpolation = Interpolation::catmull_rom;
  std::optional<double> fps;
  std::optional<int> frame_count;
  std::optional<double> speed_mps;
  AngleSpec heading, pitch;
  std::optional<TargetSpec> target;
  ClearanceSpec clearance;
  RenderSpec render;
  ContactSheetSettings contact_sheet;
  int png_level = 1;  // zlib level of the frames, 0..9
};

// Structural checks only (types, domains, counts, increasing times, known names).
Spec parse_spec(const nlohmann::json& j, const FlyoverLimits& limits);

std::string pointer(const std::string& base, const std::string& key);
std::string pointer(const std::string& base, std::size_t index);

}  // namespace voxel::flyover
