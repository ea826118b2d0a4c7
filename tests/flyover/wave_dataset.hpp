#pragma once
// The wave map (flyover_test_util.hpp) as a small non-periodic dataset: w x w cells, heights
// 10..110 m in 16-bit codes of 1 m, written to dir/ds (the map pair's PNGs stay in dir).
#include <array>
#include <cstdint>
#include <filesystem>
#include <vector>

#include "flyover_test_util.hpp"
#include "voxel/ingest/dataset_writer.hpp"
#include "voxel/render/dataset.hpp"

namespace flyover_test {

inline std::filesystem::path write_wave_dataset(const std::filesystem::path& dir, int w = 128,
                                                std::array<double, 2> cell_size_m = {1, 1}) {
  const WaveMap wave = write_wave_map_pair(dir, w);
  voxel::Manifest m;
  m.width = m.height = m.tile_size = w;
  m.levels = 1;
  m.bits = 16;
  m.scale = 1;
  m.min_m = 10;
  m.max_m = 110;
  m.cell_size_m = cell_size_m;
  m.periodic = false;
  voxel::GreyImage codes{w, w, 16, std::vector<std::uint16_t>(wave.height.value.begin(), wave.height.value.end())};
  voxel::DatasetWriter writer((dir / "ds").string(), m, true);
  writer.write_tile(0, 0, 0, codes, wave.color);
  writer.commit(m);
  return dir / "ds";
}

}  // namespace flyover_test
