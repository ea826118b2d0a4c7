#pragma once
// Tiles whose PNGs failed to read, remembered with their files' identity (device, inode, size,
// mtime): while both files are unchanged the same Error is thrown again without reading a byte of
// them, so a bad tile (an 8000x8000 PNG, a truncated one) costs each request two fstat calls, not
// a decode. Replacing or touching either file forgets the failure. Thread-safe.
#include <sys/types.h>

#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <tuple>

#include "voxel/core/error.hpp"

namespace voxel {

struct FileIdentity {
  dev_t dev = 0;
  ino_t ino = 0;
  off_t size = 0;
  long long mtime_ns = 0;
  bool operator==(const FileIdentity&) const = default;
};

// The identity of an open file; throws Error(name) when fstat fails.
FileIdentity file_identity(int fd, const std::string& name);

class TileFailures {
 public:
  using Key = std::tuple<int, int, int>;  // level, tx, ty
  // The remembered Error of the tile when its files are still `height` and `color`.
  std::optional<Error> find(const Key& key, const FileIdentity& height, const FileIdentity& color) const;
  void remember(const Key& key, const FileIdentity& height, const FileIdentity& color, const Error& error);

 private:
  struct Failure {
    FileIdentity height, color;
    Error error;
  };
  mutable std::mutex mutex_;
  std::map<Key, Failure> failures_;
};

}  // namespace voxel
