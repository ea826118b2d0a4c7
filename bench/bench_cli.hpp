#pragma once
// The benchmark command's flags (voxel-bench, and `voxel bench` through app/'s adapter).
#include <CLI/CLI.hpp>

namespace voxel {
void add_bench_options(CLI::App* cmd);
}  // namespace voxel
