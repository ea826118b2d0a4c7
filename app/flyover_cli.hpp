#pragma once
#include <CLI/CLI.hpp>
namespace voxel {
// Registers `voxel flyover` on the application.
void add_flyover_command(CLI::App& app);
}  // namespace voxel
