// voxel_bench_dataset DIR SIDE [--fill-store | --texel-store]: writes (or reuses) the synthetic
// SIDE^2 dataset of bench_synthetic.hpp at DIR for bench/scripts/bench_server.sh, and with
// --fill-store decodes every tile into its fast tile store, printing the time each step took; with
// --texel-store writes the texel store with the tiles, as ingest does (bench_big_server.sh).
#include <chrono>
#include <cstdio>
#include <cstring>
#include <exception>
#include <string>

#include "bench_synthetic.hpp"
#include "voxel/render/dataset.hpp"

int main(int argc, char** argv) {
  const bool fill = argc == 4 && std::strcmp(argv[3], "--fill-store") == 0;
  const bool texels = argc == 4 && std::strcmp(argv[3], "--texel-store") == 0;
  if (argc < 3 || (argc == 4 && !fill && !texels) || argc > 4) {
    std::fprintf(stderr, "usage: voxel_bench_dataset DIR SIDE [--fill-store | --texel-store]\n");
    return 2;
  }
  try {
    auto info = voxel::bench::make_synthetic_dataset(argv[1], std::stoi(argv[2]), texels);
    std::printf("dataset %s: %d^2, %d levels, %d tiles, %s\n", info.dir.c_str(), info.side, info.levels, info.tiles,
                info.reused ? "reused" : ("written in " + std::to_string(info.seconds) + " s").c_str());
    if (fill) {
      auto t0 = std::chrono::steady_clock::now();
      auto s = voxel::fill_tile_store(argv[1]);
      double sec = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      std::printf("tile store: %llu read, %llu decoded and written, %llu repaired, in %.1f s\n",
                  (unsigned long long)s.hits, (unsigned long long)s.fills, (unsigned long long)s.repairs, sec);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "voxel_bench_dataset: %s\n", e.what());
    return 1;
  }
  return 0;
}
