#pragma once
// The suite's real scenes: two Comanche map pairs (from the shared data) and the Longyearbyen DEM
// (data/longyearbyen_DEM_1995.tif, ingested by the suite), each seen in a low and a high flight.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "bench_common.hpp"

namespace voxel::bench {

struct SceneView {
  std::string id;     // "C1W-low", used in file names
  std::string title;  // "C1W/D1, low flight"
  std::shared_ptr<Terrain> terrain;
  Camera camera;  // width/height set by the caller
  Scene scene;
};

struct SceneSet {
  std::vector<SceneView> views;
  std::vector<std::string> skipped;  // why a scene is missing
  std::string longyearbyen_dem;      // source GeoTIFF (empty when absent)
  std::string longyearbyen_dataset;  // the 16-bit dataset the suite ingested
};

// Ingests Longyearbyen into <out>/datasets/ (reused when already there) and opens every scene.
SceneSet load_scenes(const Paths& paths);

// `n` views from a seed over the terrains of `fixed` (in turn): the camera anywhere over the
// middle 80 % of the map, any heading, pitch -40..0 deg, 15..600 m above the ground (log-uniform),
// the draw distance of that terrain's first fixed view. The same seed gives the same views.
std::vector<SceneView> random_views(const std::vector<SceneView>& fixed, std::uint32_t seed, int n);

// The Longyearbyen cameras over any dataset of that DEM (used by the ingest trade too).
std::vector<SceneView> longyearbyen_views(const std::shared_ptr<Terrain>& terrain);

}  // namespace voxel::bench
