// voxel: the one executable users meet. Each subcommand is registered by its component.
#include <CLI/CLI.hpp>
#include <iostream>
#include <string_view>

#include "commands.hpp"
#include "error_names.hpp"
#include "flyover_cli.hpp"
#include "ingest_cli.hpp"
#include "progress.hpp"
#include "serve_cli.hpp"
#include "suggest.hpp"
#include "version.hpp"
#include "voxel/core/error.hpp"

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
  for (CLI::App* cmd : app.get_subcommands([](CLI::App* c) { return c->get_name() != "bench"; }))
    voxel::cli::add_verbosity_flags(*cmd);
  // Exit codes, the same for every subcommand (README): 0 ok, 1 failure at run time, 2 bad usage
  // or input. A voxel::Error reaching here was found in the input (the commands map run-time
  // failures to 1 themselves).
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::RuntimeError& e) {
    return e.get_exit_code();
  } catch (const CLI::ParseError& e) {
    app.exit(e);  // prints the usage error
    if (auto hint = voxel::cli::usage_suggestion(app, argc, argv)) std::cerr << "voxel: " << *hint << "\n";
    return voxel::cli::kExitBadInput;
  } catch (const voxel::Error& e) {
    std::cerr << "voxel: error: " << voxel::cli::error_text(e) << "\n";
    return voxel::cli::kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "voxel: error: " << e.what() << "\n";
    return voxel::cli::kExitFailure;
  }
  return voxel::cli::kExitOk;
}
