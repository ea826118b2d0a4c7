#pragma once
#include <CLI/CLI.hpp>
namespace voxel {
// Registers `voxel ingest` on the application.
void add_ingest_command(CLI::App& app);
}  // namespace voxel
