#pragma once
// The texel store (docs/api.md, "The tile store") written beside a dataset as its tiles are
// written, so that a dataset just ingested answers its first views as a warm one: the sweep reads
// every tile's packed texels with one pread instead of decoding two PNGs and packing them. The
// files are those a reader fills itself (<dataset>/.tilestore/L<k>.texels), under the default map;
// their version key, which names the finished manifest file, is stamped by finish().
// Disabled (usable() false) by VOXEL_TILE_STORE=off, as the store is for readers.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "voxel/render/terrain.hpp"
#include "voxel/render/texel.hpp"

namespace voxel {

class TexelStore;

class TexelStoreWriter {
 public:
  // dataset_dir: the folder being written (not yet holding manifest.json); info: the dataset's
  // grid and final height codes (scale, offset, nodata), from which the default map is made.
  TexelStoreWriter(const std::string& dataset_dir, const TerrainInfo& info);
  ~TexelStoreWriter();
  TexelStoreWriter(const TexelStoreWriter&) = delete;
  TexelStoreWriter& operator=(const TexelStoreWriter&) = delete;

  bool usable() const { return !stores_.empty(); }
  // Tile (tx, ty) of `level`: w x h codes and RGB bytes (3 a sample), row-major. Thread-safe for
  // distinct tiles; best effort (a tile not stored is decoded by its first reader).
  void write(int level, int tx, int ty, const std::uint16_t* code, const std::uint8_t* rgb, int w, int h);
  // Once dataset_dir/manifest.json is final: stamps every level file with the key a reader of that
  // manifest looks for (until then a reader would find the files stale and rebuild them).
  void finish();

 private:
  std::string dir_;
  TexelMap map_;
  std::vector<std::unique_ptr<TexelStore>> stores_;  // one per level
};

}  // namespace voxel
