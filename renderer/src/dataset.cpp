#include "voxel/render/dataset.hpp"

#include <unistd.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <mutex>

#include "dataset_file.hpp"
#include "texel_store.hpp"
#include "tile_failures.hpp"
#include "voxel/core/error.hpp"
#include "voxel/core/hash.hpp"
#include "voxel/core/thread_pool.hpp"
#include "voxel/render/png.hpp"
#include "voxel/render/render.hpp"
#include "voxel/render/tile_store.hpp"

namespace fs = std::filesystem;

namespace voxel {

namespace {

constexpr int kMaxDatasetSide = 1 << 24;  // 16.7 M samples a side: tile indices stay in int range

// tile_source_counts()'s, for the whole process.
std::atomic<std::uint64_t> g_png_decodes{0}, g_tile_store_reads{0}, g_texel_store_reads{0};

const nlohmann::json& need(const nlohmann::json& j, const char* key, const std::string& where,
                           const std::string& source) {
  if (!j.is_object() || !j.contains(key)) throw Error(source, "manifest key '" + where + key + "' is missing");
  return j.at(key);
}

double need_number(const nlohmann::json& j, const char* key, const std::string& where, const std::string& source) {
  const auto& v = need(j, key, where, source);
  if (!v.is_number()) throw Error(source, "manifest key '" + where + key + "' must be a number");
  double d = v.get<double>();
  if (!std::isfinite(d)) throw Error(source, "manifest key '" + where + key + "' is not finite");
  return d;
}

int need_int(const nlohmann::json& j, const char* key, const std::string& where, const std::string& source,
             std::int64_t lo, std::int64_t hi) {
  const auto& v = need(j, key, where, source);
  if (!v.is_number_integer()) throw Error(source, "manifest key '" + where + key + "' must be an integer");
  auto n = v.get<std::int64_t>();
  if (n < lo || n > hi)
    throw Error(source, "manifest key '" + where + key + "' = " + std::to_string(n) + " is outside [" +
                            std::to_string(lo) + ", " + std::to_string(hi) + "]");
  return int(n);
}

// Levels a map of w x h can have: down to 1 x 1.
int max_levels(int w, int h) {
  int n = 1;
  while ((std::max(w, h) - 1) >> (n - 1) >= 1) ++n;
  return n;
}

}  // namespace

nlohmann::json Manifest::to_json() const {
  nlohmann::json j = extra.is_object() ? extra : nlohmann::json::object();
  j["format"] = "voxel-dataset";
  j["version"] = 1;
  j["width"] = width;
  j["height"] = height;
  j["tile_size"] = tile_size;
  j["levels"] = levels;
  nlohmann::json e = j.contains("elevation") && j["elevation"].is_object() ? j["elevation"] : nlohmann::json::object();
  e["bits"] = bits;
  e["scale"] = scale;
  e["offset"] = offset;
  e["min_m"] = min_m;
  e["max_m"] = max_m;
  e["voids_filled"] = voids_filled;
  e["nodata_samples"] = nodata_samples;
  e["nodata_as"] = nodata_as;
  if (nodata_code)
    e["nodata_code"] = *nodata_code;
  else
    e.erase("nodata_code");
  j["elevation"] = e;
  j["cell_size_m"] = {cell_size_m[0], cell_size_m[1]};
  j["periodic"] = periodic;
  if (!j.contains("generator")) j["generator"] = std::string("voxel ") + VOXEL_VERSION;
  return j;
}

Manifest Manifest::from_json(const nlohmann::json& j, const std::string& source) {
  if (!j.is_object()) throw Error(source, "manifest is not a JSON object");
  Manifest m;
  const auto& format = need(j, "format", "", source);
  if (format != "voxel-dataset") throw Error(source, "manifest 'format' must be \"voxel-dataset\"");
  need_int(j, "version", "", source, 1, 1);
  m.width = need_int(j, "width", "", source, 1, kMaxDatasetSide);
  m.height = need_int(j, "height", "", source, 1, kMaxDatasetSide);
  m.tile_size = need_int(j, "tile_size", "", source, 1, 1 << 14);
  m.levels = need_int(j, "levels", "", source, 1, max_levels(m.width, m.height));
  const auto& e = need(j, "elevation", "", source);
  m.bits = need_int(e, "bits", "elevation.", source, 8, 16);
  if (m.bits != 8 && m.bits != 16) throw Error(source, "manifest key 'elevation.bits' must be 8 or 16");
  m.scale = need_number(e, "scale", "elevation.", source);
  if (!(m.scale > 0)) throw Error(source, "manifest key 'elevation.scale' must be > 0");
  m.offset = need_number(e, "offset", "elevation.", source);
  m.min_m = e.contains("min_m") ? need_number(e, "min_m", "elevation.", source) : m.offset;
  m.max_m =
      e.contains("max_m") ? need_number(e, "max_m", "elevation.", source) : m.offset + m.scale * ((1 << m.bits) - 1);
  if (e.contains("voids_filled") && e["voids_filled"].is_number_integer()) m.voids_filled = e["voids_filled"];
  if (e.contains("nodata_code")) m.nodata_code = need_int(e, "nodata_code", "elevation.", source, 0, (1 << m.bits) - 1);
  if (e.contains("nodata_samples") && e["nodata_samples"].is_number_integer()) m.nodata_samples = e["nodata_samples"];
  if (e.contains("nodata_as")) {
    const auto& a = e["nodata_as"];
    if (!a.is_string() || (a != "void" && a != "sea"))
      throw Error(source, "manifest key 'elevation.nodata_as' must be \"void\" or \"sea\"");
    m.nodata_as = a.get<std::string>();
  }
  const auto& cs = need(j, "cell_size_m", "", source);
  if (cs.is_number()) {
    m.cell_size_m = {cs.get<double>(), cs.get<double>()};
  } else if (cs.is_array() && cs.size() == 2 && cs[0].is_number() && cs[1].is_number()) {
    m.cell_size_m = {cs[0].get<double>(), cs[1].get<double>()};
  } else {
    throw Error(source, "manifest key 'cell_size_m' must be [dx, dy] in metres");
  }
  for (double c : m.cell_size_m)
    if (!(std::isfinite(c) && c > 0)) throw Error(source, "manifest key 'cell_size_m' must be positive metres");
  const auto& p = need(j, "periodic", "", source);
  if (!p.is_boolean()) throw Error(source, "manifest key 'periodic' must be true or false");
  m.periodic = p.get<bool>();
  // Optional keys other code reads as a given type: a wrong type is named here, not met later
  // as a bare "[json.exception.type_error.302] type must be string".
  if (j.contains("generator") && !j["generator"].is_string())
    throw Error(source, std::string("manifest key 'generator' must be a string, got ") + j["generator"].type_name());
  m.extra = j;
  return m;
}

TerrainInfo Manifest::info(const std::string& name) const {
  TerrainInfo t;
  t.name = name;
  t.width = width;
  t.height = height;
  t.tile_size = tile_size;
  t.levels = levels;
  t.periodic = periodic;
  t.bits = bits;
  t.scale = scale;
  t.offset = offset;
  t.cell_size_m = cell_size_m[0];
  t.min_m = min_m;
  t.max_m = max_m;
  t.nodata_code = nodata_code ? *nodata_code : -1;
  t.nodata_is_sea = nodata_code && nodata_as == "sea";
  t.georeferenced = extra.contains("crs") && extra["crs"].is_object() && extra["crs"].contains("wkt") &&
                    extra.contains("geotransform");
  return t;
}

Manifest read_manifest(const std::string& dataset_dir) {
  std::string path = (fs::path(dataset_dir) / "manifest.json").string();
  if (!fs::is_directory(dataset_dir)) throw Error(dataset_dir, "not a dataset folder (no such directory)");
  std::string text = read_dataset_text(dataset_dir, "manifest.json");
  nlohmann::json j = nlohmann::json::parse(text, nullptr, false);
  if (j.is_discarded()) throw Error(path, "manifest is not valid JSON");
  return Manifest::from_json(j, path);
}

std::string tile_path(const std::string& dataset_dir, int level, int tx, int ty, bool color) {
  return (fs::path(dataset_dir) / ("L" + std::to_string(level)) / (color ? "color" : "height") /
          (std::to_string(tx) + "_" + std::to_string(ty) + ".png"))
      .string();
}

namespace {

class DatasetTerrain final : public Terrain {
  // The fast stores' level files, each opened on first use.
  template <class Store>
  struct PerLevel {
    std::once_flag once;
    std::unique_ptr<Store> store;
  };
  template <class Store>
  static TileStoreStats summed(const std::vector<PerLevel<Store>>& stores) {
    TileStoreStats all;
    for (const auto& s : stores)
      if (s.store) {
        auto st = s.store->stats();
        all.hits += st.hits, all.fills += st.fills, all.repairs += st.repairs, all.rebuilds += st.rebuilds;
      }
    return all;
  }

 public:
  DatasetTerrain(std::string dir, std::shared_ptr<TileCache> cache) : dir_(std::move(dir)), cache_(std::move(cache)) {
    manifest_ = read_manifest(dir_);
    std::string name = fs::path(dir_).filename().string();
    if (name.empty()) name = fs::path(dir_).parent_path().filename().string();
    info_ = manifest_.info(name);
    info_.version = hex16(fnv1a(read_dataset_text(dir_, "manifest.json")));
    if (!cache_) cache_ = std::make_shared<TileCache>();
    // The fast store is made from exactly this manifest file: a re-ingested dataset (a new
    // manifest inode or mtime) never reads an old store.
    store_key_ = TileStore::version_key(dir_, info_.version);
    store_dir_ = TileStore::folder_for(dir_);
    stores_ = std::vector<PerLevel<TileStore>>(std::size_t(info_.levels));
    texel_stores_ = std::vector<PerLevel<TexelStore>>(std::size_t(info_.levels));
    store_map_ = texel_map(info_, std::nullopt, Scene{}.water);
  }
  const TerrainInfo& info() const override { return info_; }
  std::uint64_t tiles_loaded() const override { return loaded_.load(); }
  TileStoreStats store_stats() const { return summed(stores_); }
  TileStoreStats texel_store_stats() const { return summed(texel_stores_); }
  // Every tile of every level through both stores (decoding those not stored yet), tiles not cached.
  void fill_store(int threads) const {
    for (int k = 0; k < info_.levels; ++k) {
      const int tx = info_.tiles_x(k), n = tx * info_.tiles_y(k);
      TexelStore* texels = texel_store(k);
      parallel_for(n, threads, [&](int i) {
        auto t = load(k, i % tx, i / tx);
        if (texels && !texels->read(i % tx, i / tx)) texels->write(i % tx, i / tx, pack_tile(*t, store_map_));
      });
    }
  }

  std::shared_ptr<const Tile> tile(int level, int tx, int ty) const override {
    check_index(level, tx, ty);
    std::string key =
        dir_ + "|" + info_.version + "|" + std::to_string(level) + "/" + std::to_string(tx) + "/" + std::to_string(ty);
    return cache_->get(key, [&] { return load(level, tx, ty); });
  }

  // Under the store's map, from the texel store through the cache (packed and written there on a
  // miss); under any other map, packed from the decoded tile.
  std::shared_ptr<const PackedTile> texels(int level, int tx, int ty, const TexelMap& map) const override {
    check_index(level, tx, ty);
    TexelStore* store = map == store_map_ ? texel_store(level) : nullptr;
    if (!store) return packed_tile(tile(level, tx, ty), map);
    std::string key = dir_ + "|" + info_.version + "|texels|" + std::to_string(level) + "/" + std::to_string(tx) + "/" +
                      std::to_string(ty);
    return cache_->get_texels(key, [&]() -> std::shared_ptr<const PackedTile> {
      const int ts = info_.tile_size;
      auto p = store->read(tx, ty);
      if (p && p->w == std::min(ts, info_.level_width(level) - tx * ts) &&
          p->h == std::min(ts, info_.level_height(level) - ty * ts)) {
        ++loaded_;
        ++g_texel_store_reads;
        return p;
      }
      auto packed = std::make_shared<const PackedTile>(pack_tile(*tile(level, tx, ty), map));
      store->write(tx, ty, *packed);
      return packed;
    });
  }

 private:
  void check_index(int level, int tx, int ty) const {
    if (level < 0 || level >= info_.levels || tx < 0 || ty < 0 || tx >= info_.tiles_x(level) ||
        ty >= info_.tiles_y(level))
      throw Error(dir_, "no tile L" + std::to_string(level) + " " + std::to_string(tx) + "_" + std::to_string(ty) +
                            " in this dataset");
  }

  // A level's store file, opened on first use; null when the store is off or unusable.
  template <class Store, class... Args>
  Store* opened(std::vector<PerLevel<Store>>& stores, int level, const Args&... args) const {
    if (store_dir_.empty()) return nullptr;
    PerLevel<Store>& s = stores[std::size_t(level)];
    std::call_once(s.once, [&] { s.store = std::make_unique<Store>(store_dir_, level, info_, args..., store_key_); });
    return s.store->usable() ? s.store.get() : nullptr;
  }
  TileStore* store(int level) const { return opened(stores_, level); }
  TexelStore* texel_store(int level) const { return opened(texel_stores_, level, store_map_); }

  std::shared_ptr<const Tile> load(int level, int tx, int ty) const {
    const int ts = info_.tile_size;
    const int w = std::min(ts, info_.level_width(level) - tx * ts);
    const int h = std::min(ts, info_.level_height(level) - ty * ts);
    TileStore* fast = store(level);
    if (fast) {
      auto t = std::make_shared<Tile>();
      if (fast->read(tx, ty, *t) && t->w == w && t->h == h) {
        ++loaded_;
        ++g_tile_store_reads;
        return t;
      }
    }
    auto t = decode(level, tx, ty, w, h);
    if (fast) fast->write(tx, ty, *t);
    return t;
  }

  // The tile from its PNGs (the interchange format), checked against the manifest: the headers
  // (IHDR) first, so that a tile of the wrong size or depth is refused before any pixel memory is
  // allocated; a failure is remembered until either file changes (tile_failures.hpp).
  std::shared_ptr<Tile> decode(int level, int tx, int ty, int w, int h) const {
    std::string hp = tile_path(dir_, level, tx, ty, false), cp = tile_path(dir_, level, tx, ty, true);
    // Opened without following links (dataset_file.hpp): a tile linked to /etc/passwd is an error.
    const std::string level_dir = "L" + std::to_string(level);
    const std::string file = std::to_string(tx) + "_" + std::to_string(ty) + ".png";
    const UniqueFd height_fd = open_dataset_file(dir_, {level_dir, "height", file});
    const UniqueFd color_fd = open_dataset_file(dir_, {level_dir, "color", file});
    const FileIdentity height_id = file_identity(height_fd.get(), hp), color_id = file_identity(color_fd.get(), cp);
    const TileFailures::Key key{level, tx, ty};
    if (auto known = failures_.find(key, height_id, color_id)) throw *known;
    ++g_png_decodes;  // counted when attempted: a tile that fails to decode was still read
    try {
      const auto expect = std::to_string(w) + "x" + std::to_string(h);
      auto check_header = [&](int fd, const std::string& path, bool grey) {
        const PngHeader header = read_png_header(fd, path);
        if (header.width != w || header.height != h)
          throw Error(path, "tile is " + std::to_string(header.width) + "x" + std::to_string(header.height) +
                                " but the manifest implies " + expect);
        if (grey && header.bit_depth != info_.bits)
          throw Error(path, "tile is " + std::to_string(header.bit_depth) + "-bit but the manifest says " +
                                std::to_string(info_.bits));
      };
      check_header(height_fd.get(), hp, true);
      check_header(color_fd.get(), cp, false);
      GreyImage heights = read_png_grey(height_fd.get(), hp);
      if (heights.width != w || heights.height != h || heights.bits != info_.bits)
        throw Error(hp, "tile changed while it was read");
      Image colors = read_png_rgb(color_fd.get(), cp);
      if (colors.width != w || colors.height != h) throw Error(cp, "tile changed while it was read");
      auto t = std::make_shared<Tile>();
      t->w = w;
      t->h = h;
      t->code = std::move(heights.value);
      t->color.resize(std::size_t(w) * h);
      std::memcpy(t->color.data(), colors.rgb.data(), colors.rgb.size());
      ++loaded_;
      return t;
    } catch (const Error& e) {
      failures_.remember(key, height_id, color_id, e);
      throw;
    }
  }

  std::string dir_;
  std::shared_ptr<TileCache> cache_;
  Manifest manifest_;
  TerrainInfo info_;
  std::string store_key_, store_dir_;
  mutable std::vector<PerLevel<TileStore>> stores_;
  mutable std::vector<PerLevel<TexelStore>> texel_stores_;
  TexelMap store_map_;
  mutable std::atomic<std::uint64_t> loaded_{0};
  mutable TileFailures failures_;
};

}  // namespace

TileStoreStats tile_store_stats(const Terrain& terrain) {
  auto* d = dynamic_cast<const DatasetTerrain*>(&terrain);
  return d ? d->store_stats() : TileStoreStats{};
}

TileStoreStats texel_store_stats(const Terrain& terrain) {
  auto* d = dynamic_cast<const DatasetTerrain*>(&terrain);
  return d ? d->texel_store_stats() : TileStoreStats{};
}

TileStoreStats fill_tile_store(const std::string& dataset_dir, int threads) {
  DatasetTerrain terrain(dataset_dir, std::make_shared<TileCache>(1));
  terrain.fill_store(threads);
  return terrain.store_stats();
}

TileSourceCounts tile_source_counts() {
  return {g_png_decodes.load(), g_tile_store_reads.load(), g_texel_store_reads.load()};
}

std::shared_ptr<Terrain> open_dataset(const std::string& dataset_dir, std::shared_ptr<TileCache> cache) {
  return std::make_shared<DatasetTerrain>(dataset_dir, std::move(cache));
}

}  // namespace voxel
