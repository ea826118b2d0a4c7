// C1W/D1 at 640x480, 1280x720 and 1920x1080 for each preset, draw distance 1000: ms per frame
// (render only: the map is loaded once, outside the timing). Run:
//   build/bench/render_bench [--benchmark_filter=fast]
#include <benchmark/benchmark.h>

#include <filesystem>
#include <iostream>

#include "voxel/render/map_pair.hpp"
#include "voxel/render/render.hpp"

using namespace voxel;

namespace {

std::shared_ptr<Terrain> c1w() {
  static std::shared_ptr<Terrain> t = [] {
    std::string dir = std::string(VOXEL_SHARED_DATA) + "/comanche/";
    if (!std::filesystem::exists(dir + "C1W.png")) {
      std::cerr << "render_bench: " << dir << " is absent\n";
      std::exit(1);
    }
    return open_map_pair(dir + "C1W.png", dir + "D1.png");
  }();
  return t;
}

void render_preset(benchmark::State& state, const std::string& quality) {
  auto terrain = c1w();
  Camera c{.x = 512,
           .y = 800,
           .z = 120,
           .pitch_deg = -10,
           .width = int(state.range(0)),
           .height = int(state.range(1)),
           .distance = 1000};
  Quality q = quality_preset(quality);
  for (auto _ : state) {
    RenderOutput out = render(*terrain, c, {}, q);
    benchmark::DoNotOptimize(out.image.rgb.data());
  }
  state.SetLabel(quality);
}

}  // namespace

#define SIZES                         \
  Args({640, 480})                    \
      ->Args({1280, 720})             \
      ->Args({1920, 1080})            \
      ->Unit(benchmark::kMillisecond) \
      ->UseRealTime()                 \
      ->MeasureProcessCPUTime()
BENCHMARK_CAPTURE(render_preset, fast, std::string("fast"))->SIZES;
BENCHMARK_CAPTURE(render_preset, balanced, std::string("balanced"))->SIZES;
BENCHMARK_CAPTURE(render_preset, high, std::string("high"))->SIZES;
BENCHMARK_CAPTURE(render_preset, reference, std::string("reference"))
    ->Args({640, 480})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(1);

BENCHMARK_MAIN();
