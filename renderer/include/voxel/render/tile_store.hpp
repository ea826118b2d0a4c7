#pragma once
// The fast tile store: a dataset's tiles decoded once and kept, one file per level, where the OS
// page cache can serve them, so a freshly started process reads tiles (a pread of ~320 KB) instead
// of decoding PNGs (3-10 ms each). The PNG tiles stay the interchange format; the store is derived
// from them and never authoritative: it is versioned (the dataset it was made from: manifest hash + the manifest file's
// inode and mtime, so a re-ingested dataset is never served from an old store) and checksummed per tile; a stale or
// corrupt level file is rebuilt empty, a tile whose bytes fail their checksum decoded again and
// rewritten (slot_file.hpp has the layout and the rules).
// <store dir>/L<k>.tiles holds per slot the height codes as little-endian uint16, then RGB (5
// bytes a sample); L<k>.texels, beside it, the sweep's packed texels (texel_store.hpp).
// Where: <dataset>/.tilestore when writable, else $XDG_CACHE_HOME (or ~/.cache, or /tmp)
// /voxel-tilestore/<hash of the dataset path>; VOXEL_TILE_STORE=off disables the store.
#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "voxel/render/terrain.hpp"

namespace voxel {

class SlotFile;

// The disk the fast stores' level files may take, for the whole process (every dataset and
// level; the server's tile_store_mb): past it no slot is written (reads and renders go on, the
// tiles decoded instead). 0: unbounded (the default). `on_full` is called once, with a message
// naming the budget, when a write is first refused.
void set_store_disk_budget(std::uint64_t bytes, std::function<void(const std::string&)> on_full);
// Bytes the level files this process opened take on disk (st_blocks), as last seen.
std::uint64_t store_disk_used();

struct TileStoreStats {
  std::uint64_t hits = 0;      // tiles read from the store
  std::uint64_t fills = 0;     // tiles decoded from PNG and written into it
  std::uint64_t repairs = 0;   // tiles whose stored bytes failed their checksum (rewritten)
  std::uint64_t rebuilds = 0;  // level files (re)created: missing, stale or corrupt header
};

class TileStore {
 public:
  // `version_key`: what the store must have been made from (see above).
  TileStore(std::string dir, int level, const TerrainInfo& info, std::string version_key);
  ~TileStore();
  TileStore(const TileStore&) = delete;
  TileStore& operator=(const TileStore&) = delete;

  // False when the store could not be opened (read-only everywhere, disk full): callers decode.
  bool usable() const;
  // Fills `tile` from the store when the tile is there and intact; false otherwise.
  bool read(int tx, int ty, Tile& tile);
  // Stores a decoded tile (best effort: a failed write only costs a decode next time).
  void write(int tx, int ty, const Tile& tile);
  TileStoreStats stats() const;
  const std::string& path() const;

  // The folder for a dataset's store (see above); "" when disabled.
  static std::string folder_for(const std::string& dataset_dir);
  // The version key of a dataset's stores: `manifest_hash` (of manifest.json's bytes) with the
  // manifest file's inode and mtime.
  static std::string version_key(const std::string& dataset_dir, const std::string& manifest_hash);

 private:
  std::unique_ptr<SlotFile> file_;
};

}  // namespace voxel
