#pragma once
// Rendering a view: the Voxel Space sweep (renderer/src/sweep.cpp) for every preset but
// `reference`, and the exact image of the contract (renderer/src/reference.cpp) for that one.
#include <chrono>
#include <cstdint>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "voxel/core/image.hpp"
#include "voxel/render/camera.hpp"
#include "voxel/render/quality.hpp"
#include "voxel/render/terrain.hpp"

namespace voxel {

// What belongs to the scene rather than to the camera.
struct Scene {
  std::optional<Rgb> sky_flat;  // one flat sky colour; unset: the default gradient
  Rgb sky_horizon{178, 204, 230}, sky_zenith{84, 130, 198};
  std::optional<double> fog_distance;  // cells; fog amount = 1 - exp(-(d / fog)^2); unset: none
  double vertical_exaggeration = 1.0;  // > 0
  // Water (issue 10): terrain below the sea level (metres, finite) is a flat water surface at it
  // in `water`, darker with depth; unset: no sea (nodata marked as sea then lies at min_m).
  std::optional<double> sea_level;
  Rgb water{30, 80, 130};
  // Earth curvature and refraction (issue 10): ground at horizontal distance s (metres) drops by
  // s^2 (1 - K) / (2 R). Unset: on for georeferenced datasets (TerrainInfo::georeferenced), off
  // for others. R is the Earth's radius of curvature at the dataset's centre, in metres, given by
  // whoever opens the dataset (GeoRef::earth_radius_m); default the mean Earth radius.
  std::optional<bool> curvature;
  double refraction = 0.13;           // K, the refraction coefficient, [-1, 1)
  double earth_radius_m = 6371008.8;  // R, > 0
};

struct RenderStats {
  std::uint64_t tiles_used = 0;    // tiles the view pinned
  std::uint64_t depth_steps = 0;   // depth steps summed over the column strips (threads' work units)
  std::uint64_t column_steps = 0;  // sample columns x depth steps, summed over strips
  // Depth steps (of depth_steps) skipped because their ground line could not rise above what the
  // strip had drawn (the tiles' block maxima): their columns read nothing.
  std::uint64_t culled_steps = 0;
  double ms = 0;  // wall time of the render (no loading outside it)
  // What the view shows (issue 26), from the render's own sweep or march: the sample columns
  // (width x n) in which terrain (or water) was drawn, and whether the camera is below the surface
  // at its own position as the render reads it there. view_warnings() turns them into words.
  std::uint64_t terrain_columns = 0;
  bool camera_below_terrain = false;
  // A paced render (RenderOptions::pace_ms): the widest tolerance a strip used and the mean of
  // the tolerance (geometric, over the schedule's steps), px; 0 for any other render.
  double tolerance_widest = 0, tolerance_mean = 0;
};

// The warnings of a render that shows nothing (docs/api.md, the Warning header): the CLI prints
// each as a line on stderr, the server as `Warning: 199 voxel "TEXT"`, a flyover lists them per
// frame. Empty for a view that shows terrain from above it.
inline constexpr const char* kWarnBelowTerrain = "camera below the terrain";
inline constexpr const char* kWarnNoTerrain = "no terrain in view";
std::vector<std::string> view_warnings(const RenderStats& stats);

struct RenderOutput {
  Image image;
  // Filled when want_depth. With n x n samples per pixel, a pixel's depth is its nearest sample's
  // (sky only where every sample is sky); compare depths at one sample per pixel.
  DepthImage depth;
  RenderStats stats;
};

struct RenderOptions {
  bool want_depth = false;
  int threads = 0;  // 0: every core
  CameraLimits limits;
  // Cancellation, checked before each strip of columns (and before each sample column of
  // `reference`): when `cancelled` returns true or `deadline` has passed, render() stops and throws
  // RenderCancelled. `cancelled` is called from the render's threads at once, so it must be
  // thread-safe and cheap (a few microseconds).
  std::function<bool()> cancelled;
  std::optional<std::chrono::steady_clock::time_point> deadline;
  // Render on the low-priority workers (kBackgroundNice; the calling thread waits): for slow renders that
  // must not take the CPUs from interactive ones (the server's heavy lane).
  bool background = false;
  // A time budget inside the frame (issue 28): the sweep aims at pace_ms from the render's start,
  // widening or narrowing the tolerance (quality.tolerance the first, 1 px unset) as the clock
  // says (renderer/src/frame_pace.hpp). The image then depends on the machine's speed. Ignored by
  // `reference` and unless > 0.
  std::optional<double> pace_ms;
};

// Thrown by render() when RenderOptions::cancelled or deadline stopped it; no image is produced.
struct RenderCancelled : std::runtime_error {
  bool deadline_passed;  // true: the deadline; false: the cancelled() callback
  explicit RenderCancelled(bool by_deadline)
      : std::runtime_error(by_deadline ? "render deadline passed" : "render cancelled"), deadline_passed(by_deadline) {}
};

// The one check of a scene: throws voxel::Error naming the first bad field, "scene.<field>"
// ("scene.fog_distance", "scene.sea_level", ...). render() calls it; front ends call it to refuse
// bad input before any work, and map the field to their parameter name.
void validate_scene(const Scene& scene);

// Every subject validate(), validate_scene() and render() can name in an Error ("camera.fov_deg",
// "scene.fog_distance", "quality", ...): the server and the CLI keep a parameter for each
// (the parameter table, voxel/render/params.hpp; tests check that none is missing).
const std::vector<std::string>& render_error_fields();

// Validates camera and scene (Error naming the field), then renders.
RenderOutput render(const Terrain& terrain, const Camera& camera, const Scene& scene, const Quality& quality,
                    const RenderOptions& options = {});

// Height of the exact (bilinear, level 0) surface in cells at a world point, or NaN outside a
// non-periodic map. Used for agl altitudes and tests.
// kappa of Scene's curvature in cells: ground at horizontal distance s cells drops kappa s^2 cells of
// z, kappa = cell_size_m * exaggeration * (1 - K) / (2 R); 0 when curvature is off.
double curvature_per_cell2(const Scene& scene, const TerrainInfo& info);

double terrain_height_cells(const Terrain& terrain, double x, double y, double exaggeration = 1.0);

// Metres <-> cells on a terrain (contract: z_cells = metres * exaggeration / cell_size_m).
double metres_to_cells(const TerrainInfo& info, double metres, double exaggeration = 1.0);

}  // namespace voxel
