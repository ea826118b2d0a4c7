// voxel-bench (also `voxel bench`): N timed renders of one view after a warm-up; the last line is a JSON summary.
#include <algorithm>
#include <iostream>

#include <nlohmann/json.hpp>

#include "bench_suite.hpp"
#include "bench_cli.hpp"
#include "commands.hpp"
#include "voxel/core/error.hpp"

namespace voxel {

void add_bench_options(CLI::App* cmd) {
  auto flags = std::make_shared<ViewFlags>();
  auto frames = std::make_shared<int>(20);
  auto suite = std::make_shared<SuiteOptions>();
  flags->add_to(*cmd);
  cmd->add_option("--frames", *frames, "timed frames (after one warm-up)");
  cmd->add_flag("--suite", suite->run, "run the fixed speed/accuracy suite (docs/accuracy.md)");
  cmd->add_option("--out", suite->out_dir, "suite: output folder for results.json and trade.png");
  cmd->add_flag("--update-docs", suite->update_docs, "suite: regenerate the table in docs/accuracy.md");
  add_suite_flags(*cmd, *suite);
  cmd->callback([flags, frames, suite] {
    if (suite->run) {
      run_bench_suite(*suite);
      return;
    }
    if (*frames < 1 || *frames > 100000) throw Error("--frames", "must be in [1, 100000]");
    Quality quality = quality_preset(flags->quality);
    auto terrain = flags->open_terrain();
    Camera camera = flags->camera(*terrain);
    Scene scene = flags->scene();
    RenderOptions options;
    options.threads = flags->threads;
    render(*terrain, camera, scene, quality, options);  // warm-up: tiles loaded, pool started
    std::vector<double> ms;
    std::uint64_t steps = 0;
    for (int i = 0; i < *frames; ++i) {
      auto r = render(*terrain, camera, scene, quality, options);
      ms.push_back(r.stats.ms);
      steps = r.stats.depth_steps;
    }
    std::sort(ms.begin(), ms.end());
    nlohmann::json j = {{"quality", quality.name},  {"width", camera.width},  {"height", camera.height},
                        {"frames", *frames},        {"ms_median", ms[ms.size() / 2]}, {"ms_min", ms.front()},
                        {"ms_max", ms.back()},      {"depth_steps", steps},   {"terrain", terrain->info().name}};
    std::cout << j.dump() << "\n";
  });
}

}  // namespace voxel
