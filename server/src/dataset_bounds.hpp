#pragma once
// Where a dataset is on Earth: the lon/lat box of its map's outline (GET /v1/datasets/{name}'s
// `bounds`, and the message of a point outside the data).
#include <nlohmann/json.hpp>

#include "catalog.hpp"

namespace voxel::server {

// {"west", "south", "east", "north"} in degrees, or null for a dataset without a georeference.
// Takes the dataset's georef_mutex.
nlohmann::json lonlat_bounds(const DatasetEntry& d);

}  // namespace voxel::server
