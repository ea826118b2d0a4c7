#pragma once
// Opening a dataset's own files (manifest, tiles) without following symlinks (issue 11): a tile,
// a level folder or a manifest that is a link (to /etc/passwd, to another dataset) is refused with
// an Error naming the file, however the dataset was reached and whatever changed since it was
// opened. The dataset folder itself may be a link (the server's catalog decides about that).
#include <string>
#include <vector>

namespace voxel {

class UniqueFd {
 public:
  explicit UniqueFd(int fd = -1) : fd_(fd) {}
  ~UniqueFd();
  UniqueFd(UniqueFd&& o) noexcept : fd_(o.fd_) { o.fd_ = -1; }
  UniqueFd& operator=(UniqueFd&& o) noexcept;
  UniqueFd(const UniqueFd&) = delete;
  UniqueFd& operator=(const UniqueFd&) = delete;
  int get() const { return fd_; }

 private:
  int fd_;
};

// dataset_dir / parts[0] / ... / parts.back(), every part opened with O_NOFOLLOW, the last a
// regular file. Throws Error(that path, why) naming a link, a non-file or the open's errno.
UniqueFd open_dataset_file(const std::string& dataset_dir, const std::vector<std::string>& parts);

// The whole of such a file (the manifest).
std::string read_dataset_text(const std::string& dataset_dir, const std::string& name);

}  // namespace voxel
