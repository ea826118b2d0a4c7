// voxel: the one executable users meet. Each subcommand is registered by its component.
#include <CLI/CLI.hpp>
#include <iostream>
#include <string_view>

#include "commands.hpp"
#include "version.hpp"
#include "voxel/core/error.hpp"
#include "flyover_cli.hpp"
#include "ingest_cli.hpp"
#include "serve_cli.hpp"

int main(int argc, char** argv) {
  if (argc >= 2 && std::string_view(argv[1]) == "bench") return voxel::exec_bench(argc, argv);
  CLI::App app{"voxel: Voxel Space terrain rendering (render, ingest, serve, flyover, info, bench)"};
  app.set_version_flag("--version", voxel::version_text());
  app.require_subcommand(1);
  voxel::add_render_command(app);
  voxel::add_info_command(app);
  app.add_subcommand("bench", "time renders or run the speed/accuracy suite (runs voxel-bench)")->prefix_command();
  voxel::add_ingest_command(app);
  voxel::add_serve_command(app);
  voxel::add_flyover_command(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const voxel::Error& e) {
    std::cerr << "voxel: error: " << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "voxel: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
