// Request -> camera (see camera_resolve.hpp).
#include "camera_resolve.hpp"

#include <cmath>

#include "http_error.hpp"
#include "voxel/core/error.hpp"

namespace voxel::server {

ResolvedView resolve_view(const RenderRequest& r, const DatasetEntry& dataset) {
  ResolvedView v;
  const TerrainInfo& info = dataset.terrain->info();
  Camera& c = v.camera;
  c.heading_deg = r.heading;
  if (r.geographic) {
    if (!dataset.georef)
      throw HttpError(400, "lat", "dataset \"" + dataset.name + "\" has no georeference; give x and y in cells");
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
  // Differences of metres_to_cells keep this right whatever offset the conversion applies.
  double alt_cells = metres_to_cells(info, r.alt_m);
  if (r.alt_agl) {
    v.ground_cells = terrain_height_cells(*dataset.terrain, c.x, c.y);
    if (!std::isfinite(v.ground_cells))
      throw HttpError(400, r.geographic ? "lat" : "x", "the camera is outside the map: no ground for alt_ref=agl");
    alt_cells = v.ground_cells + alt_cells - metres_to_cells(info, 0);
  }
  c.z = alt_cells;
  c.pitch_deg = r.pitch;
  c.fov_deg = r.fov;
  c.width = r.width;
  c.height = r.height;
  c.distance = r.distance;
  if (r.sky) v.scene.sky_flat = *r.sky;
  if (r.fog) v.scene.fog_distance = *r.fog;
  return v;
}

}  // namespace voxel::server
