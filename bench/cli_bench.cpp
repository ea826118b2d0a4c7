// voxel-bench (also `voxel bench`): N timed renders of one view after a warm-up; the last line is a JSON summary.
#include <time.h>

#include <algorithm>
#include <iostream>

#include <nlohmann/json.hpp>

#include "bench_cli.hpp"
#include "bench_common.hpp"
#include "bench_suite.hpp"
#include "commands.hpp"
#include "voxel/core/error.hpp"
#include "voxel/render/sweep_culling.hpp"
#include "voxel/render/sweep_simd.hpp"

namespace voxel {

namespace {

// CPU time of the whole process (every render thread), ms: on a shared machine it leaves out the
// time other processes held the cores, which the wall time (RenderStats.ms) includes.
double process_cpu_ms() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return t.tv_sec * 1e3 + t.tv_nsec * 1e-6;
}

}  // namespace

void add_bench_options(CLI::App* cmd) {
  auto flags = std::make_shared<ViewFlags>();
  auto frames = std::make_shared<int>(20);
  auto suite = std::make_shared<SuiteOptions>();
  auto scalar = std::make_shared<bool>(false);
  auto no_culling = std::make_shared<bool>(false);
  flags->add_to(*cmd);
  cmd->add_flag("--scalar", *scalar, "the sweep's portable loop only, without its AVX2 loop (what that loop buys)");
  cmd->add_flag("--no-culling", *no_culling,
                "sweep every depth step, also those that cannot draw (what skipping them buys)");
  cmd->add_option("--frames", *frames, "timed frames (after one warm-up)");
  cmd->add_flag("--suite", suite->run, "run the fixed speed/accuracy suite (docs/accuracy.md)");
  cmd->add_option("--out", suite->out_dir, "suite: output folder for results.json and trade.png");
  cmd->add_flag("--update-docs", suite->update_docs, "suite: regenerate the table in docs/accuracy.md");
  add_suite_flags(*cmd, *suite);
  cmd->callback([flags, frames, suite, scalar, no_culling] {
    if (suite->run) {
      run_bench_suite(*suite);
      return;
    }
    if (*frames < 1 || *frames > 100000) throw Error("--frames", "must be in [1, 100000]");
    Quality quality = flags->quality_choice();
    if (flags->budget_ms)  // a bench times one fixed sweep; bench/scripts/budget_hits.py times budgets
      throw Error("--budget-ms", "voxel bench times a fixed --tolerance; a budget is for voxel render and budget_ms");
    auto terrain = flags->open_terrain();
    Camera camera = flags->camera(*terrain);
    Scene scene = flags->scene();
    RenderOptions options;
    options.threads = flags->threads;
    set_sweep_simd(!*scalar);
    set_sweep_culling(!*no_culling);
    render(*terrain, camera, scene, quality, options);  // warm-up: tiles loaded, pool started
    std::vector<double> ms, cpu_ms;
    RenderStats stats;
    for (int i = 0; i < *frames; ++i) {
      const double cpu0 = process_cpu_ms();
      auto r = render(*terrain, camera, scene, quality, options);
      cpu_ms.push_back(process_cpu_ms() - cpu0);
      ms.push_back(r.stats.ms);
      stats = r.stats;
    }
    const double cpu_median = bench::median(cpu_ms);
    // A column step: one column at one depth (read, project, maybe a span), every thread's summed.
    const double ns_per_column_step = stats.column_steps ? cpu_median * 1e6 / double(stats.column_steps) : 0;
    nlohmann::json j = {{"quality", quality.name},
                        {"width", camera.width},
                        {"height", camera.height},
                        {"frames", *frames},
                        {"threads", options.threads},
                        {"scalar", *scalar},
                        {"culling", !*no_culling},
                        {"ms_median", bench::median(ms)},
                        {"ms_min", *std::min_element(ms.begin(), ms.end())},
                        {"ms_max", *std::max_element(ms.begin(), ms.end())},
                        {"cpu_ms_median", cpu_median},
                        {"depth_steps", stats.depth_steps},
                        {"column_steps", stats.column_steps},
                        {"culled_steps", stats.culled_steps},
                        {"ns_per_column_step", ns_per_column_step},
                        {"terrain", terrain->info().name}};
    j["tolerance"] = quality.tolerance ? nlohmann::json(*quality.tolerance) : nlohmann::json();
    std::cout << j.dump() << "\n";
  });
}

}  // namespace voxel
