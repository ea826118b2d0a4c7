#pragma once
// voxel bench --suite: the fixed speed/accuracy suite of docs/accuracy.md.
#include <string>

namespace voxel {

struct SuiteOptions {
  bool run = false;
  std::string out_dir = "out/bench";
  bool update_docs = false;
};

void run_bench_suite(const SuiteOptions& options);

}  // namespace voxel
