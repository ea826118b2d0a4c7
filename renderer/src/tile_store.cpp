// The decoded tiles' store (see tile_store.hpp), on the level files of slot_file.hpp.
#include "voxel/render/tile_store.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>

#include "slot_file.hpp"
#include "voxel/core/hash.hpp"
#include "voxel/core/prefault.hpp"

namespace fs = std::filesystem;

namespace voxel {

namespace {

bool writable_dir(const fs::path& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  return !ec && ::access(dir.c_str(), W_OK) == 0;
}

}  // namespace

std::string TileStore::folder_for(const std::string& dataset_dir) {
  const char* env = std::getenv("VOXEL_TILE_STORE");
  if (env && std::string(env) == "off") return "";
  fs::path local = fs::path(dataset_dir) / ".tilestore";
  if (::access(dataset_dir.c_str(), W_OK) == 0 && writable_dir(local)) return local.string();
  std::error_code ec;
  std::string abs = fs::weakly_canonical(fs::absolute(dataset_dir), ec).string();
  const char* xdg = std::getenv("XDG_CACHE_HOME");
  const char* home = std::getenv("HOME");
  fs::path base = xdg && *xdg ? fs::path(xdg) : home && *home ? fs::path(home) / ".cache" : fs::path("/tmp");
  fs::path shared = base / "voxel-tilestore" / hex16(fnv1a(abs));
  if (writable_dir(shared)) return shared.string();
  shared = fs::path("/tmp") / "voxel-tilestore" / hex16(fnv1a(abs));
  return writable_dir(shared) ? shared.string() : "";
}

std::string TileStore::version_key(const std::string& dataset_dir, const std::string& manifest_hash) {
  struct stat st {};
  std::string manifest_id = "0";
  if (::stat((fs::path(dataset_dir) / "manifest.json").c_str(), &st) == 0)
    manifest_id =
        std::to_string(st.st_ino) + "." + std::to_string(st.st_mtim.tv_sec) + "." + std::to_string(st.st_mtim.tv_nsec);
  return manifest_hash + "|" + manifest_id;
}

TileStore::TileStore(std::string dir, int level, const TerrainInfo& info, std::string version_key)
    : file_(std::make_unique<SlotFile>(dir, "L" + std::to_string(level) + ".tiles", "VOXTS002", level, info,
                                       std::move(version_key), 5)) {}

TileStore::~TileStore() = default;

bool TileStore::usable() const { return file_->usable(); }
const std::string& TileStore::path() const { return file_->path(); }
TileStoreStats TileStore::stats() const { return file_->stats(); }

bool TileStore::read(int tx, int ty, Tile& tile) {
  const std::uint64_t index = file_->index(tx, ty);
  SlotRecord rec{};
  if (!file_->read_record(index, rec)) return false;
  const std::size_t n = std::size_t(rec.w) * rec.h;
  // Straight into the tile's arrays (codes, then colours, as stored): no buffer of 5 bytes a
  // sample to fault in, fill and copy out of on a cold start.
  resize_prefaulted(tile.code, n);
  resize_prefaulted(tile.color, n);
  if (!file_->read(index, 0, tile.code.data(), n * 2) || !file_->read(index, n * 2, tile.color.data(), n * 3))
    return false;
  SlotChecksum sum(n * 5);
  sum.add(tile.code.data(), n * 2);
  sum.add(tile.color.data(), n * 3);
  if (sum.value() != rec.checksum) {
    ++file_->repairs;  // the caller decodes the PNGs and write() replaces the bad bytes
    return false;
  }
  tile.w = rec.w;
  tile.h = rec.h;
  ++file_->hits;
  return true;
}

void TileStore::write(int tx, int ty, const Tile& tile) {
  const std::size_t n = std::size_t(tile.w) * tile.h;
  if (tile.code.size() != n || tile.color.size() != n) return;
  file_->write(file_->index(tx, ty), tile.w, tile.h, {{tile.code.data(), n * 2}, {tile.color.data(), n * 3}});
}

}  // namespace voxel
