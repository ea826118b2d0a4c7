// The texel store made as a dataset is written (see texel_store_writer.hpp).
#include "voxel/render/texel_store_writer.hpp"

#include <cstdlib>
#include <filesystem>

#include "dataset_file.hpp"
#include "texel_store.hpp"
#include "voxel/core/hash.hpp"
#include "voxel/render/dataset.hpp"
#include "voxel/render/render.hpp"

namespace fs = std::filesystem;

namespace voxel {

namespace {

// Until finish(): a key no manifest hashes to, so that a reader of an unfinished folder rebuilds.
constexpr const char* kUnfinished = "unfinished";

}  // namespace

TexelStoreWriter::TexelStoreWriter(const std::string& dataset_dir, const TerrainInfo& info)
    : dir_(dataset_dir), map_(texel_map(info, std::nullopt, Scene{}.water)) {
  const char* env = std::getenv("VOXEL_TILE_STORE");
  if (env && std::string(env) == "off") return;
  // The folder a reader uses for a writable dataset (TileStore::folder_for): inside it.
  const fs::path dir = fs::path(dataset_dir) / ".tilestore";
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) return;
  for (int k = 0; k < info.levels; ++k) {
    auto store = std::make_unique<TexelStore>(dir.string(), k, info, map_, kUnfinished);
    if (!store->usable()) {
      stores_.clear();
      return;
    }
    stores_.push_back(std::move(store));
  }
}

TexelStoreWriter::~TexelStoreWriter() = default;

void TexelStoreWriter::write(int level, int tx, int ty, const std::uint16_t* code, const std::uint8_t* rgb, int w,
                             int h) {
  if (level < 0 || level >= int(stores_.size())) return;
  stores_[std::size_t(level)]->write(tx, ty, pack_tile(code, rgb, w, h, map_));
}

void TexelStoreWriter::finish() {
  if (stores_.empty()) return;
  const std::string manifest_hash = hex16(fnv1a(read_dataset_text(dir_, "manifest.json")));
  const std::string key = TileStore::version_key(dir_, manifest_hash);
  for (auto& s : stores_) s->rekey(key);
}

}  // namespace voxel
