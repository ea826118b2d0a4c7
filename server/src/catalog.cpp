// Dataset lookup by name (see catalog.hpp).
#include "catalog.hpp"

#include <algorithm>
#include <cctype>

#include "http_error.hpp"
#include "voxel/core/error.hpp"
#include "voxel/render/map_pair.hpp"

namespace voxel::server {

namespace fs = std::filesystem;

bool valid_dataset_name(const std::string& name) {
  if (name.empty() || name.size() > 128 || name[0] == '.') return false;
  if (name.find("..") != std::string::npos) return false;
  for (char c : name)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.')) return false;
  return true;
}

Catalog::Catalog(const ServerConfig& config, std::shared_ptr<TileCache> cache)
    : datasets_dir_(config.datasets), cache_(std::move(cache)) {
  if (!config.datasets.empty() && !fs::is_directory(datasets_dir_))
    throw Error("datasets", "\"" + config.datasets + "\" is not a folder");
  for (std::size_t i = 0; i < config.maps.size(); ++i) {
    const auto& m = config.maps[i];
    auto entry = std::make_shared<DatasetEntry>();
    entry->name = m.name;
    entry->kind = "map_pair";
    try {
      entry->terrain = open_map_pair(m.color, m.height);
    } catch (const std::exception& e) {
      throw Error("maps[" + std::to_string(i) + "]", e.what());
    }
    maps_[m.name] = entry;
  }
}

std::shared_ptr<const DatasetEntry> Catalog::open_folder(const std::string& name, const fs::path& dir) {
  auto entry = std::make_shared<DatasetEntry>();
  entry->name = name;
  entry->kind = "dataset";
  entry->manifest_time = fs::last_write_time(dir / "manifest.json");
  entry->manifest = read_manifest(dir.string());
  entry->terrain = open_dataset(dir.string(), cache_);
  entry->georef = GeoRef::from_manifest(*entry->manifest);
  return entry;
}

std::shared_ptr<const DatasetEntry> Catalog::get(const std::string& name, const std::string& param) {
  if (!valid_dataset_name(name))
    throw HttpError(400, param, "\"" + name + "\" is not a dataset name (1-128 of A-Z a-z 0-9 . _ -, no \"..\")");
  if (auto it = maps_.find(name); it != maps_.end()) return it->second;
  if (datasets_dir_.empty()) throw HttpError(404, param, "no dataset \"" + name + "\"");
  fs::path dir = datasets_dir_ / name;
  std::error_code ec;
  auto mtime = fs::last_write_time(dir / "manifest.json", ec);
  if (ec) throw HttpError(404, param, "no dataset \"" + name + "\"");
  {
    std::lock_guard lock(mutex_);
    if (auto it = opened_.find(name); it != opened_.end() && it->second->manifest_time == mtime) return it->second;
  }
  std::shared_ptr<const DatasetEntry> entry;
  try {
    entry = open_folder(name, dir);  // outside the lock: reading a manifest can take a while
  } catch (const std::exception& e) {
    throw HttpError(500, param, "dataset \"" + name + "\" cannot be opened: " + e.what());
  }
  std::lock_guard lock(mutex_);
  opened_[name] = entry;
  return entry;
}

std::vector<std::string> Catalog::names() const {
  std::vector<std::string> out;
  for (auto& [name, entry] : maps_) out.push_back(name);
  std::error_code ec;
  if (!datasets_dir_.empty())
    for (auto& d : fs::directory_iterator(datasets_dir_, ec)) {
      std::string name = d.path().filename().string();
      if (valid_dataset_name(name) && !maps_.count(name) && fs::exists(d.path() / "manifest.json"))
        out.push_back(name);
    }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace voxel::server
