#pragma once
// The ingest trade, on the Longyearbyen DEM: 8 against 16-bit heights (error in metres and its
// effect on the rendered image), warp resampling (nearest, bilinear, cubic: a round trip through
// WGS 84 with gdalwarp's engine, since `voxel ingest` warps only bilinearly and has no option),
// and the hillshade algorithm (against gdaldem on the real DEM and against the analytic shade of
// a smooth synthetic hill): time against error.
#include <nlohmann/json.hpp>

#include "bench_scenes.hpp"

namespace voxel::bench {

nlohmann::json run_ingest_trade(const Paths& paths, const SceneSet& scenes);

}  // namespace voxel::bench
