#include "voxel/serve_cli.hpp"
#include <iostream>
namespace voxel {
void add_serve_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("serve", "HTTP render service (not built yet)");
  cmd->allow_extras();
  cmd->callback([] { std::cerr << "voxel serve: not implemented yet\n"; std::exit(2); });
}
}  // namespace voxel
