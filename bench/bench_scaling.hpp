#pragma once
// Cost against work: time per frame against output pixels and draw distance (expected near linear
// in columns x depth steps), and the same view over a small (2048^2) and a large (16384^2)
// synthetic dataset: tiles read, cache bytes and resident memory (expected flat in dataset size,
// bounded by the cache budget).
#include <nlohmann/json.hpp>

#include "bench_common.hpp"

namespace voxel::bench {

nlohmann::json run_scaling(const Paths& paths);

}  // namespace voxel::bench
