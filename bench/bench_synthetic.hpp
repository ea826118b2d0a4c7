#pragma once
// A synthetic non-periodic dataset of any size for the cost-against-work figures: smooth hills
// made of separable sine products (so a tile costs a few multiply-adds per sample), written tile by
// tile with DatasetWriter. Level-0 sample (i, j) is the same in every size, so the same camera sees
// the same image over a 2048^2 and a 16384^2 dataset.
#include <string>

namespace voxel::bench {

struct SyntheticInfo {
  std::string dir;
  int side = 0, levels = 0, tiles = 0;  // tiles: every level, height and colour counted once
  double seconds = 0;                   // time to write it (0 when reused)
  bool reused = false;
};

// Writes <dir> (side x side samples, tile 256, 16-bit, 1 m cells) unless a dataset of that side is
// already there. Uses every core. With `texel_store` the dataset's texel store is written with its
// tiles, as ingest writes it (DatasetWriter::write_texel_store), so that its first views read no
// PNG; a dataset reused keeps the store it has.
SyntheticInfo make_synthetic_dataset(const std::string& dir, int side, bool texel_store = false);

}  // namespace voxel::bench
