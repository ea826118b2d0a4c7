#include "bench_suite.hpp"

#include "voxel/error.hpp"

namespace voxel {

void run_bench_suite(const SuiteOptions&) { throw Error("--suite", "the benchmark suite is not built yet"); }

}  // namespace voxel
