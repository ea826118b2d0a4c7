#pragma once
// The datasets a server answers for: the sub-folders of the datasets folder (opened lazily, on
// first use, reopened when their manifest changes) and the classic map pairs named in the config
// (opened at start-up). All share one TileCache.
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "voxel/config/config.hpp"
#include "voxel/ingest/georef.hpp"
#include "voxel/render/dataset.hpp"
#include "voxel/render/terrain.hpp"
#include "voxel/render/tile_cache.hpp"

namespace voxel::server {

struct DatasetEntry {
  std::string name;
  std::string kind;  // "dataset" or "map_pair"
  std::shared_ptr<Terrain> terrain;
  std::optional<Manifest> manifest;  // datasets only
  std::optional<GeoRef> georef;      // datasets with a usable CRS and geotransform
  std::filesystem::file_time_type manifest_time{};
  // GDAL coordinate transformations are not thread-safe: conversions hold this lock.
  mutable std::mutex georef_mutex;
};

// The dataset's GeoRef with its CRS built: the first geographic request of a dataset builds it
// (PROJ), views need none (GeoRef::from_manifest). `d.georef` must be set. Throws HttpError 500
// naming `param`, as opening the dataset did when the CRS was parsed then, while it is unusable.
const GeoRef& crs_of(const DatasetEntry& d, const std::string& param = "dataset");

// 1-128 of [A-Za-z0-9._-], not starting with '.', no "..": never a path outside the folder.
bool valid_dataset_name(const std::string& name);

class Catalog {
 public:
  // Opens the map pairs; throws Error naming the config key when one cannot be opened.
  Catalog(const ServerConfig& config, std::shared_ptr<TileCache> cache);

  // Throws HttpError 400 for a malformed name, 404 for an unknown one, 500 for a broken dataset.
  std::shared_ptr<const DatasetEntry> get(const std::string& name, const std::string& param = "dataset");
  // Every dataset folder (with a manifest.json) and map pair, sorted by name. Folders that are
  // (or hold) symlinks leading outside the datasets folder are not datasets.
  std::vector<std::string> names() const;
  // Why the datasets folder cannot be listed (vanished, unreadable), or "" when it can.
  std::string folder_problem() const;
  // A file the catalog reads, as the client may see it: relative to the datasets folder
  // ("hills/0/1_2.png"), or its file name when outside. Empty when `path` is not a file path.
  std::string shown_path(const std::string& path) const;
  // Whether an Error's subject is a file of the datasets folder (a tile, a manifest).
  bool is_data_file(const std::string& subject) const;
  const TileCache& cache() const { return *cache_; }

 private:
  std::shared_ptr<const DatasetEntry> open_folder(const std::string& name, const std::filesystem::path& dir);
  // Whether `p` (after following every symlink) lies inside the datasets folder.
  bool inside_folder(const std::filesystem::path& p) const;

  std::filesystem::path datasets_dir_;
  std::shared_ptr<TileCache> cache_;
  std::map<std::string, std::shared_ptr<const DatasetEntry>> maps_;
  mutable std::mutex mutex_;
  std::map<std::string, std::shared_ptr<const DatasetEntry>> opened_;
};

}  // namespace voxel::server
