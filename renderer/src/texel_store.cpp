// The packed texels' store (see texel_store.hpp).
#include "texel_store.hpp"

#include <cstdio>

#include "slot_file.hpp"
#include "voxel/core/block_pool.hpp"

namespace voxel {

namespace {

// The map's fields that packing reads, as text: part of the store's version key.
std::string map_key(const TexelMap& m) {
  char buf[160];
  std::snprintf(buf, sizeof buf, "texels|%d|%d|%d|%.9g|%.17g|%d,%d,%d", m.nodata, int(m.nodata_sea), int(m.has_sea),
                double(m.sea_code), m.metres_per_code, m.water.r, m.water.g, m.water.b);
  return buf;
}

constexpr char kMagic[9] = "VOXTX001";

}  // namespace

TexelStore::TexelStore(const std::string& dir, int level, const TerrainInfo& info, const TexelMap& map,
                       const std::string& version_key)
    : file_(std::make_unique<SlotFile>(dir, "L" + std::to_string(level) + ".texels", kMagic, level, info,
                                       version_key + "|" + map_key(map), sizeof(Texel))),
      map_key_(map_key(map)) {}

bool TexelStore::rekey(const std::string& version_key) { return file_->rekey(kMagic, version_key + "|" + map_key_); }

TexelStore::~TexelStore() = default;

bool TexelStore::usable() const { return file_->usable(); }
TileStoreStats TexelStore::stats() const { return file_->stats(); }

std::shared_ptr<const PackedTile> TexelStore::read(int tx, int ty) {
  const std::uint64_t index = file_->index(tx, ty);
  SlotRecord rec{};
  if (!file_->read_record(index, rec)) return nullptr;
  const std::size_t n = std::size_t(rec.w) * rec.h;
  std::shared_ptr<Texel[]> texels = make_block_array<Texel>(n);
  if (!file_->read(index, 0, texels.get(), n * sizeof(Texel))) return nullptr;
  SlotChecksum sum(n * sizeof(Texel));
  sum.add(texels.get(), n * sizeof(Texel));
  if (sum.value() != rec.checksum) {
    ++file_->repairs;
    return nullptr;
  }
  ++file_->hits;
  auto tile = std::make_shared<PackedTile>();
  tile->w = rec.w;
  tile->h = rec.h;
  tile->texel = std::move(texels);
  fill_code_blocks(*tile);
  return tile;
}

void TexelStore::write(int tx, int ty, const PackedTile& tile) {
  file_->write(file_->index(tx, ty), tile.w, tile.h,
               {{tile.texel.get(), std::size_t(tile.w) * tile.h * sizeof(Texel)}});
}

}  // namespace voxel
