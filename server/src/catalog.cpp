// Dataset lookup by name (see catalog.hpp).
#include "catalog.hpp"

#include <dirent.h>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstring>
#include <functional>
#include <memory>
#include <string_view>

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

namespace {
// Without a trailing separator, so that element-wise prefix tests work.
fs::path no_trailing(fs::path p) {
  if (p.has_filename() || !p.has_parent_path() || p == p.root_path()) return p;
  return p.parent_path();
}
}  // namespace

bool Catalog::is_data_file(const std::string& subject) const {
  if (datasets_dir_.empty() || subject.find('/') == std::string::npos) return false;
  if (subject[0] != '/') return true;  // relative path (JSON pointers, the other '/' subjects, start with '/')
  std::error_code ec;
  const fs::path root = no_trailing(fs::absolute(datasets_dir_, ec).lexically_normal());
  const fs::path abs = fs::path(subject).lexically_normal();
  auto [r, q] = std::mismatch(root.begin(), root.end(), abs.begin(), abs.end());
  return r == root.end();
}

bool Catalog::inside_folder(const fs::path& p) const {
  std::error_code ec;
  const fs::path root = no_trailing(fs::weakly_canonical(datasets_dir_, ec));
  if (ec) return false;
  const fs::path real = fs::weakly_canonical(p, ec);
  if (ec) return false;
  auto [r, q] = std::mismatch(root.begin(), root.end(), real.begin(), real.end());
  return r == root.end();
}

std::string Catalog::folder_problem() const {
  if (datasets_dir_.empty()) return "";
  std::error_code ec;
  if (!fs::is_directory(datasets_dir_, ec)) return "the datasets folder is gone or not a folder";
  fs::directory_iterator it(datasets_dir_, ec);
  if (ec) return "the datasets folder cannot be read: " + ec.message();
  return "";
}

std::string Catalog::shown_path(const std::string& path) const {
  if (path.empty() || path.find('/') == std::string::npos) return "";
  std::error_code ec;
  const fs::path p(path);
  if (!datasets_dir_.empty()) {
    const fs::path root = no_trailing(fs::absolute(datasets_dir_, ec).lexically_normal());
    const fs::path abs = fs::absolute(p, ec).lexically_normal();
    auto [r, q] = std::mismatch(root.begin(), root.end(), abs.begin(), abs.end());
    if (r == root.end()) return abs.lexically_relative(root).string();
  }
  return p.filename().string();
}

namespace {

// Calls on_link(path) for every symlink among the entries of the folder open as `dir` (consumed),
// not below them; returns 0, or the errno of a folder that could not be listed. One folder only:
// the dataset's tiles are opened component by component without following links
// (dataset_file.hpp), so a link at any depth below the dataset's own entries is refused when a
// tile under it is read, and opening a dataset costs the same whatever its number of tiles
// (no listing of its level folders: test ServerScale.OpeningADatasetOf100000TilesTouchesNoTileFolder).
int each_symlink(int dir, const fs::path& path, const std::function<void(const fs::path&)>& on_link) {
  std::unique_ptr<DIR, int (*)(DIR*)> d(::fdopendir(dir), ::closedir);
  if (!d) {
    const int err = errno;
    ::close(dir);
    return err;
  }
  for (;;) {
    errno = 0;
    const dirent* e = ::readdir(d.get());
    if (!e) return errno;
    const std::string_view n = e->d_name;
    if (n == "." || n == "..") continue;
    unsigned char type = e->d_type;
    if (type == DT_UNKNOWN) {  // file systems without entry types
      struct stat st {};
      if (::fstatat(::dirfd(d.get()), e->d_name, &st, AT_SYMLINK_NOFOLLOW) != 0) return errno;
      type = S_ISLNK(st.st_mode) ? DT_LNK : DT_REG;
    }
    if (type == DT_LNK) on_link(path / e->d_name);
  }
}

}  // namespace

const GeoRef& crs_of(const DatasetEntry& d, const std::string& param) {
  try {
    d.georef->check();
  } catch (const Error& e) {
    throw HttpError(500, param, "dataset \"" + d.name + "\" cannot be opened: " + e.what());
  }
  return *d.georef;
}

std::shared_ptr<const DatasetEntry> Catalog::open_folder(const std::string& name, const fs::path& dir) {
  // A symlink among the dataset's entries (a level folder, the manifest, .tilestore) must not lead
  // outside the datasets folder: the server would read, serve or write any file the process can.
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);  // the folder itself may be a link
  const int err = fd < 0 ? errno : each_symlink(fd, dir, [&](const fs::path& link) {
    if (!inside_folder(link)) throw Error(shown_path(link.string()), "is a symlink to outside the datasets folder");
  });
  if (err) throw Error(name, std::string("cannot be listed: ") + std::strerror(err));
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
  if (ec && !folder_problem().empty()) throw HttpError(503, "", folder_problem());
  if (ec || !inside_folder(dir)) throw HttpError(404, param, "no dataset \"" + name + "\"");
  {
    std::lock_guard lock(mutex_);
    if (auto it = opened_.find(name); it != opened_.end() && it->second->manifest_time == mtime) return it->second;
  }
  std::shared_ptr<const DatasetEntry> entry;
  try {
    entry = open_folder(name, dir);  // outside the lock: reading a manifest can take a while
  } catch (const Error& e) {
    // The message names the file relative to the datasets folder, never the server's path.
    const std::string what = e.what();
    const std::string file = shown_path(e.subject());
    const std::string detail = file.empty() ? what : file + what.substr(std::min(what.size(), e.subject().size()));
    throw HttpError(500, param, "dataset \"" + name + "\" cannot be opened: " + detail);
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
      if (valid_dataset_name(name) && !maps_.count(name) && fs::exists(d.path() / "manifest.json", ec) &&
          inside_folder(d.path()))
        out.push_back(name);
    }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace voxel::server
