#pragma once
#include <CLI/CLI.hpp>
namespace voxel {
// Registers `voxel serve` on the application.
void add_serve_command(CLI::App& app);
}  // namespace voxel
