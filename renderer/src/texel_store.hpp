#pragma once
// The sweep's packed texels (voxel/render/texel.hpp) of a dataset's tiles, one file per level
// beside the tile store's (<store dir>/L<k>.texels: slot_file.hpp's layout, 8 bytes a sample). A
// tile read from it is one pread from the page cache into a pooled block (voxel/core/block_pool.hpp)
// and a checksum, not a PNG decode, a copy into a decoded tile and a packing. Measured on the
// development VM, 58 tiles of 512 KB: 6-10 ms read and checked into warm buffers, against 20-42 ms
// mapped from the same file and checked (there a first touch of a mapped 4 KiB page costs ~4 us).
// The texels are packed under one map, the dataset's default (what a view without a sea level
// draws); the map is part of the version key. Views under another map pack from decoded tiles
// (voxel/render/texel.hpp's packed_tile()).
#include <memory>
#include <string>

#include "voxel/render/texel.hpp"
#include "voxel/render/tile_store.hpp"

namespace voxel {

class SlotFile;

class TexelStore {
 public:
  TexelStore(const std::string& dir, int level, const TerrainInfo& info, const TexelMap& map,
             const std::string& version_key);
  ~TexelStore();
  TexelStore(const TexelStore&) = delete;
  TexelStore& operator=(const TexelStore&) = delete;

  bool usable() const;
  // Tile (tx, ty)'s texels; null when not stored yet or corrupt (a repair: the caller packs the
  // decoded tile and writes it again).
  std::shared_ptr<const PackedTile> read(int tx, int ty);
  // Stores a packed tile (best effort, as the tile store). Thread-safe for distinct tiles.
  void write(int tx, int ty, const PackedTile& tile);
  // The file made for `version_key` from now on (texel_store_writer.hpp); false when not stamped.
  bool rekey(const std::string& version_key);
  TileStoreStats stats() const;

 private:
  std::unique_ptr<SlotFile> file_;
  std::string map_key_;
};

}  // namespace voxel
