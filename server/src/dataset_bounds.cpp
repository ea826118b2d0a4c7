// The lon/lat box of a dataset (see dataset_bounds.hpp).
#include "dataset_bounds.hpp"

#include <algorithm>

namespace voxel::server {

using nlohmann::json;

// Lon/lat box of the map's outline, sampled along its four edges (a projected grid's edges are
// curves in lon/lat, so the corners alone are not enough).
json lonlat_bounds(const DatasetEntry& d) {
  if (!d.georef) return nullptr;
  const TerrainInfo& info = d.terrain->info();
  double west = 1e9, east = -1e9, south = 1e9, north = -1e9;
  constexpr int kSteps = 16;
  crs_of(d);
  std::lock_guard lock(d.georef_mutex);
  try {
    for (int i = 0; i <= kSteps; ++i) {
      double t = double(i) / kSteps;
      const double points[4][2] = {{t * info.width, 0},
                                   {t * info.width, double(info.height)},
                                   {0, t * info.height},
                                   {double(info.width), t * info.height}};
      for (auto& p : points) {
        auto ll = d.georef->cells_to_lonlat(p[0], p[1]);
        west = std::min(west, ll[0]);
        east = std::max(east, ll[0]);
        south = std::min(south, ll[1]);
        north = std::max(north, ll[1]);
      }
    }
  } catch (const std::exception&) {
    return nullptr;
  }
  return {{"west", west}, {"south", south}, {"east", east}, {"north", north}};
}

}  // namespace voxel::server
