#include "voxel/ingest_cli.hpp"
#include <iostream>
namespace voxel {
void add_ingest_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("ingest", "GeoTIFF DEM (+ imagery) -> tiled dataset (not built yet)");
  cmd->allow_extras();
  cmd->callback([] { std::cerr << "voxel ingest: not implemented yet\n"; std::exit(2); });
}
}  // namespace voxel
