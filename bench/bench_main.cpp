// voxel-bench: the team's benchmark suite, a program of its own so that the shipped `voxel` holds
// none of it. `voxel bench ARGS` runs this program with ARGS (app/cli_bench_adapter.cpp).
#include <CLI/CLI.hpp>
#include <iostream>

#include "bench_cli.hpp"
#include "voxel/core/error.hpp"

int main(int argc, char** argv) {
  CLI::App app{"voxel-bench: time renders of one view, or run the speed/accuracy suite (--suite)"};
  voxel::add_bench_options(&app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const std::exception& e) {
    std::cerr << "voxel-bench: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
