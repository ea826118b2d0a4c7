// Remembered tile failures (see tile_failures.hpp).
#include "tile_failures.hpp"

#include <sys/stat.h>

#include <cerrno>
#include <cstring>

namespace voxel {

FileIdentity file_identity(int fd, const std::string& name) {
  struct stat st {};
  if (::fstat(fd, &st) != 0) throw Error(name, std::string("cannot stat: ") + std::strerror(errno));
  return {st.st_dev, st.st_ino, st.st_size, (long long)st.st_mtim.tv_sec * 1000000000LL + st.st_mtim.tv_nsec};
}

std::optional<Error> TileFailures::find(const Key& key, const FileIdentity& height, const FileIdentity& color) const {
  std::lock_guard lock(mutex_);
  auto it = failures_.find(key);
  if (it == failures_.end() || !(it->second.height == height) || !(it->second.color == color)) return std::nullopt;
  return it->second.error;
}

void TileFailures::remember(const Key& key, const FileIdentity& height, const FileIdentity& color, const Error& error) {
  std::lock_guard lock(mutex_);
  failures_.insert_or_assign(key, Failure{height, color, error});
}

}  // namespace voxel
