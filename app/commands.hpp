#pragma once
// The renderer-side subcommands of `voxel`, and what render and bench share: opening a terrain
// from --map/--dataset and building a camera from flags or a JSON camera file.
#include <CLI/CLI.hpp>
#include <memory>
#include <optional>
#include <string>

#include "voxel/render/camera.hpp"
#include "voxel/render/quality.hpp"
#include "voxel/render/render.hpp"
#include "voxel/render/terrain.hpp"

#include "voxel/ingest/georef.hpp"

namespace voxel {

void add_render_command(CLI::App& app);
void add_info_command(CLI::App& app);
// `voxel bench ARGS`: replaces this process with voxel-bench ARGS; returns only on failure.
int exec_bench(int argc, char** argv);

// Flags shared by `render` and `bench`. Unset camera values fall back to the camera file, then to
// the dataset's suggested camera (voxel/render/suggested_camera.hpp: position, altitude, and with
// no position given its heading, pitch and distance), then the renderer's defaults (Camera{}).
struct ViewFlags {
  std::string map, dataset, camera_file;
  std::optional<double> x, y, alt, heading, pitch, fov, distance, fog, exaggeration;
  // The same camera as GET /v1/render (docs/api.md): lat/lon (datasets with a georeference; heading
  // then from true north), alt_ref msl|agl, and a look-at point instead of heading and pitch.
  std::optional<double> lat, lon, look_at_lat, look_at_lon, look_at_alt;
  std::string alt_ref = "msl", look_at;  // look_at: "X,Y" or "X,Y,Z" (cells, cells, metres)
  std::optional<int> width, height;
  std::string quality;             // empty: the pose's (--camera STILL), else balanced
  std::optional<std::string> sky;  // RRGGBB; given empty is an error, not "no sky colour"
  int threads = 0;
  // Water and Earth curvature (issue 10): --sea-level METRES --water RRGGBB --curvature on|off
  // (default on for georeferenced datasets) --refraction K (default 0.13).
  std::optional<double> sea_level, refraction;
  std::optional<std::string> water;
  std::string curvature;
  // --tolerance PX: the sweep's screen-space tolerance (Quality::tolerance); unset: the preset's steps.
  std::optional<double> tolerance;
  // --budget-ms N: the render time to aim at (voxel/render/budget.hpp); not with --tolerance.
  std::optional<double> budget_ms;

  void add_to(CLI::App& cmd);
  std::shared_ptr<Terrain> open_terrain() const;  // notices go to stderr
  std::optional<GeoRef> georef() const;           // of --dataset, when its manifest has one
  Camera camera(const Terrain& terrain) const;
  Scene scene() const;
  // --quality's preset with --tolerance; Error naming --budget-ms when it is given with
  // --tolerance or --quality reference (nothing to choose).
  Quality quality_choice() const;
  // A preset named by --quality or by the --camera pose (a budget then keeps it).
  bool preset_given() const;
};

}  // namespace voxel
