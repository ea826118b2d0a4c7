// Request -> camera (see camera_resolve.hpp).
#include "camera_resolve.hpp"

#include <algorithm>
#include <cmath>

#include "http_error.hpp"
#include "voxel/core/error.hpp"
#include "voxel/core/look_at.hpp"
#include "voxel/render/suggested_camera.hpp"

namespace voxel::server {

namespace {

// The camera of a request whose values are all given (resolve_view fills in the suggested ones).
ResolvedView resolve_given(const RenderRequest& r, const DatasetEntry& dataset) {
  ResolvedView v;
  const TerrainInfo& info = dataset.terrain->info();
  Camera& c = v.camera;
  c.heading_deg = r.heading;
  if (r.geographic) {
    if (!dataset.georef)
      throw HttpError(400, "lat", "dataset \"" + dataset.name + "\" has no georeference; give x and y in cells");
    crs_of(dataset);
    std::lock_guard lock(dataset.georef_mutex);
    try {
      auto cells = dataset.georef->lonlat_to_cells(r.lon, r.lat);
      c.x = cells[0];
      c.y = cells[1];
      v.convergence_deg = dataset.georef->convergence_deg(r.lon, r.lat);
    } catch (const Error& e) {
      throw HttpError(400, e.subject() == "lon" ? "lon" : "lat", e.what());
    }
    c.heading_deg = r.heading - v.convergence_deg;
  } else {
    c.x = r.x;
    c.y = r.y;
  }
  const double ex = r.exaggeration;
  // Differences of metres_to_cells keep this right whatever offset the conversion applies.
  double alt_cells = metres_to_cells(info, r.alt_m, ex);
  if (r.alt_agl) {
    v.ground_cells = terrain_height_cells(*dataset.terrain, c.x, c.y, ex);
    if (!std::isfinite(v.ground_cells))
      throw HttpError(400, r.geographic ? "lat" : "x", "the camera is outside the map: no ground for alt_ref=agl");
    alt_cells = v.ground_cells + alt_cells - metres_to_cells(info, 0, ex);
  }
  c.z = alt_cells;
  c.pitch_deg = r.pitch;
  if (r.look_at) {
    const auto& a = *r.look_at;
    double tx = a.x, ty = a.y;
    if (a.geographic) {
      if (!dataset.georef)
        throw HttpError(400, "look_at_lat",
                        "dataset \"" + dataset.name + "\" has no georeference; give look_at_x and look_at_y");
      crs_of(dataset);
      std::lock_guard lock(dataset.georef_mutex);
      try {
        const auto cells = dataset.georef->lonlat_to_cells(a.lon, a.lat);
        tx = cells[0];
        ty = cells[1];
      } catch (const Error& e) {
        throw HttpError(400, e.subject() == "lon" ? "look_at_lon" : "look_at_lat", e.what());
      }
    }
    const double tz =
        a.alt_m ? metres_to_cells(info, *a.alt_m, ex) : terrain_height_cells(*dataset.terrain, tx, ty, ex);
    if (!std::isfinite(tz))
      throw HttpError(400, a.geographic ? "look_at_lat" : "look_at_x",
                      "the look-at point is outside the map: no ground there (give look_at_alt)");
    const LookAngles angles = look_at_angles(tx - c.x, ty - c.y, tz - c.z);
    c.heading_deg = angles.heading_deg;  // a grid heading: computed in cells
    c.pitch_deg = angles.pitch_deg;
  }
  c.fov_deg = r.fov;
  c.width = r.width;
  c.height = r.height;
  c.distance = r.distance;
  if (r.sky) v.scene.sky_flat = *r.sky;
  if (r.fog) v.scene.fog_distance = *r.fog;
  v.scene.vertical_exaggeration = ex;
  v.scene.sea_level = r.sea_level;
  v.scene.water = r.water;
  v.scene.curvature = r.curvature;
  v.scene.refraction = r.refraction;
  if (dataset.georef) {
    if (!dataset.georef->earth_radius_known()) crs_of(dataset);  // a dataset ingested before the key
    std::lock_guard lock(dataset.georef_mutex);
    v.scene.earth_radius_m = dataset.georef->earth_radius_m();
  }
  return v;
}

}  // namespace

ResolvedView resolve_view(const RenderRequest& r, const DatasetEntry& dataset, double max_distance) {
  if (!r.suggested_position && !r.suggested_alt) return resolve_given(r, dataset);
  const SuggestedCamera suggested = suggested_camera(dataset.terrain->info());
  RenderRequest given = r;
  if (r.suggested_position) {
    given.geographic = false;
    given.x = suggested.x;
    given.y = suggested.y;
    if (!r.has_heading && !r.look_at) given.heading = suggested.heading_deg;
    if (!r.has_pitch && !r.look_at) given.pitch = suggested.pitch_deg;
    if (!r.has_distance) given.distance = std::min(suggested.distance, max_distance);
  }
  if (r.suggested_alt) given.alt_m = suggested.alt_m;
  return resolve_given(given, dataset);
}

}  // namespace voxel::server
