#pragma once
// The fast tile store: a dataset's tiles decoded once and kept, one file per level, where the OS
// page cache can serve them, so a freshly started process reads tiles (a pread of ~320 KB) instead
// of decoding PNGs (3-10 ms each). The PNG tiles stay the interchange format; the store is derived
// from them and never authoritative:
//   - versioned: its header names the store format and the dataset it was made from (manifest
//     hash + the manifest file's inode and mtime, so a re-ingested dataset is never served from an
//     old store); a mismatch (stale) or a bad header (corrupt) rebuilds the file empty;
//   - per tile a record (filled flag, size, 64-bit checksum): a tile whose bytes do not match its
//     checksum is corrupt and is decoded again from its PNGs and rewritten.
// Layout of <store dir>/L<k>.tiles: a 4096-byte header, 16-byte records (tile index ty * tiles_x +
// tx), then fixed-size slots (tile_size^2 x (2 + 3) bytes rounded up to 4 KiB): height codes as
// little-endian uint16, then RGB. The file is sparse: unfilled slots take no disk.
// Where: <dataset>/.tilestore when writable, else $XDG_CACHE_HOME (or ~/.cache, or /tmp)
// /voxel-tilestore/<hash of the dataset path>; VOXEL_TILE_STORE=off disables the store.
#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>

#include "voxel/render/terrain.hpp"

namespace voxel {

struct TileStoreStats {
  std::uint64_t hits = 0;      // tiles read from the store
  std::uint64_t fills = 0;     // tiles decoded from PNG and written into it
  std::uint64_t repairs = 0;   // tiles whose stored bytes failed their checksum (rewritten)
  std::uint64_t rebuilds = 0;  // level files (re)created: missing, stale or corrupt header
};

class TileStore {
 public:
  // `version_key`: what the store must have been made from (see above), at most 63 bytes.
  TileStore(std::string dir, int level, const TerrainInfo& info, std::string version_key);
  ~TileStore();
  TileStore(const TileStore&) = delete;
  TileStore& operator=(const TileStore&) = delete;

  // False when the store could not be opened (read-only everywhere, disk full): callers decode.
  bool usable() const { return fd_ >= 0; }
  // Fills `tile` from the store when the tile is there and intact; false otherwise.
  bool read(int tx, int ty, Tile& tile);
  // Stores a decoded tile (best effort: a failed write only costs a decode next time).
  void write(int tx, int ty, const Tile& tile);
  TileStoreStats stats() const;
  const std::string& path() const { return path_; }

  // The folder for a dataset's store (see above); "" when disabled.
  static std::string folder_for(const std::string& dataset_dir);

 private:
  std::uint64_t slot_offset(std::uint64_t index) const;
  bool open_or_rebuild();
  std::string path_, version_key_;
  int level_, tiles_x_, tiles_y_, tile_size_, bits_;
  std::uint64_t slot_bytes_ = 0, data_offset_ = 0;
  int fd_ = -1;
  mutable std::atomic<std::uint64_t> hits_{0}, fills_{0}, repairs_{0}, rebuilds_{0};
};

}  // namespace voxel
