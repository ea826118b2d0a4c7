#pragma once
// One level's file of a fast store (tile_store.hpp, texel_store.hpp): derived per-tile data in
// fixed-size slots, versioned and checksummed, never authoritative.
// Layout: a 4096-byte header (magic, level, tile grid, tile size, bits, version key, its check),
// 16-byte records (tile index ty * tiles_x + tx: filled flag, size, 64-bit checksum of the
// slot's bytes), then one slot per tile of tile_size^2 x bytes_per_sample rounded up to 4 KiB.
// The file is sparse: unfilled slots take no disk. A header that does not match (another dataset
// version: stale; bad bytes: corrupt) makes a fresh empty file, renamed into place so that other
// processes reading (or mapping) the old one keep their inode.
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <initializer_list>
#include <string>

#include "voxel/render/terrain.hpp"
#include "voxel/render/tile_store.hpp"

namespace voxel {

// Cheap: four independent multiply chains over 8-byte words (one chain is bound by its
// multiply's latency); measured with the same loop, 29 MB already in memory in 3.4-4.1 ms
// (~8 GB/s), so verifying a 512 KB slot costs ~65 us beside its read.
// Over the concatenation of the parts add() is given, exactly as over one buffer holding them.
class SlotChecksum {
 public:
  explicit SlotChecksum(std::uint64_t total_bytes) : sum_(total_bytes) {}
  void add(const void* data, std::size_t n);
  std::uint64_t value() const;

 private:
  static constexpr std::uint64_t kPrime = 0x100000001B3ULL;
  static constexpr std::size_t kBlock = 32;  // four words, one per chain
  void mix(const std::uint8_t* block);
  std::uint64_t lane_[4] = {0x9E3779B97F4A7C15ULL, 0xC2B2AE3D27D4EB4FULL, 0x165667B19E3779F9ULL, 0x27D4EB2F165667C5ULL};
  std::uint64_t sum_;
  std::uint8_t tail_[kBlock] = {};
  std::size_t fill_ = 0;
};

struct SlotHeader;  // the file's first bytes (slot_file.cpp)

struct SlotRecord {
  std::uint32_t state;
  std::uint16_t w, h;
  std::uint64_t checksum;
};
static_assert(sizeof(SlotRecord) == 16);

struct SlotPart {
  const void* data;
  std::size_t bytes;
};

class SlotFile {
 public:
  // `name`: the file's name in `dir` ("L0.tiles"); `magic`: 8 bytes naming the store format;
  // `version_key`: what the file must have been made from, hashed when over 63 bytes.
  SlotFile(const std::string& dir, const std::string& name, const char (&magic)[9], int level, const TerrainInfo& info,
           std::string version_key, std::size_t bytes_per_sample);
  ~SlotFile();
  SlotFile(const SlotFile&) = delete;
  SlotFile& operator=(const SlotFile&) = delete;

  bool usable() const { return fd_ >= 0; }
  // Stamps the header with another version key (a writer that made the file before the key was
  // known: ingest, texel_store_writer.hpp); false when the header could not be written.
  bool rekey(const char (&magic)[9], std::string version_key);
  int fd() const { return fd_; }
  const std::string& path() const { return path_; }
  int tiles_x() const { return tiles_x_; }
  std::uint64_t index(int tx, int ty) const { return std::uint64_t(ty) * tiles_x_ + tx; }
  std::uint64_t file_bytes() const { return slot_offset(std::uint64_t(tiles_x_) * tiles_y_); }
  std::uint64_t slot_offset(std::uint64_t index) const { return data_offset_ + index * slot_bytes_; }
  static std::uint64_t record_offset(std::uint64_t index) { return 4096 + index * sizeof(SlotRecord); }

  // A filled record of a size that fits the slot; false otherwise (not stored yet, or garbage).
  bool valid(const SlotRecord& r) const;
  bool read_record(std::uint64_t index, SlotRecord& r) const;
  // Data first, then the record: a crash in between leaves a record that fails its checksum.
  // Best effort: false when a write failed (the next read decodes again).
  bool write(std::uint64_t index, int w, int h, std::initializer_list<SlotPart> parts);
  // n bytes of slot `index` from `offset` within it.
  bool read(std::uint64_t index, std::uint64_t offset, void* out, std::size_t n) const;

  TileStoreStats stats() const { return {hits.load(), fills.load(), repairs.load(), rebuilds.load()}; }
  mutable std::atomic<std::uint64_t> hits{0}, fills{0}, repairs{0}, rebuilds{0};

 private:
  bool open_or_rebuild(const char (&magic)[9], const std::string& version_key);
  SlotHeader header(const char (&magic)[9], const std::string& version_key) const;
  void no_readahead() const;
  std::string path_;
  int level_, tiles_x_, tiles_y_, tile_size_, bits_;
  std::uint64_t slot_bytes_ = 0, data_offset_ = 0;
  int fd_ = -1;
  std::int64_t disk_bytes_ = 0;  // what the file takes on disk, as counted in the budget
  // Recounts disk_bytes_ from fstat (the budget follows).
  void recount_disk();
  bool write_slot(std::uint64_t index, int w, int h, std::initializer_list<SlotPart> parts, std::uint64_t total);
};

}  // namespace voxel
