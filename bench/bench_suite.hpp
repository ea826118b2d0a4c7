#pragma once
// voxel bench --suite: the fixed speed/accuracy suite of docs/accuracy.md.
//   trade:   every preset and sweeps of each knob, time per frame against error to `reference`,
//            on two Comanche maps and the ingested Longyearbyen DEM, low and high flight
//   ingest:  8 vs 16-bit heights, warp resampling, hillshade algorithm: time against error
//   scaling: time against pixels and draw distance; tiles and memory, small vs 16384^2 dataset
// Writes <out>/results.json and <out>/trade.png; with update_docs also the generated block of
// docs/accuracy.md and docs/trade.png.
#include <cstdint>
#include <string>

namespace CLI {
class App;
}

namespace voxel {

struct SuiteOptions {
  bool run = false;
  std::string out_dir = "out/bench";
  bool update_docs = false;
  // --data and --parts (add_suite_flags); the environment variables VOXEL_SHARED_DATA and
  // VOXEL_BENCH_PARTS set them too.
  std::string data_dir;                        // shared data folder; empty: located
  std::string parts = "trade,ingest,scaling";  // comma-separated subset
  // The trade's random views (issue 28): --seed and --random-views (0: none).
  std::uint32_t seed = 28;
  int random_views = 20;
};

void run_bench_suite(const SuiteOptions& options);

// --data DIR and --parts LIST for `voxel bench` (for app/cli_bench.cpp to call).
void add_suite_flags(CLI::App& cmd, SuiteOptions& options);

}  // namespace voxel
