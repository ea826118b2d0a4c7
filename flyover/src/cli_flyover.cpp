#include "voxel/flyover_cli.hpp"
#include <iostream>
namespace voxel {
void add_flyover_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("flyover", "render a camera path as frames (not built yet)");
  cmd->allow_extras();
  cmd->callback([] { std::cerr << "voxel flyover: not implemented yet\n"; std::exit(2); });
}
}  // namespace voxel
