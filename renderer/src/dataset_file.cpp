// Dataset files opened component by component with openat(O_NOFOLLOW) (see dataset_file.hpp):
// no check-then-open race, and no link followed anywhere below the dataset folder.
#include "dataset_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

#include "voxel/core/error.hpp"

namespace voxel {

UniqueFd::~UniqueFd() {
  if (fd_ >= 0) ::close(fd_);
}

UniqueFd& UniqueFd::operator=(UniqueFd&& o) noexcept {
  if (this != &o) {
    if (fd_ >= 0) ::close(fd_);
    fd_ = o.fd_;
    o.fd_ = -1;
  }
  return *this;
}

UniqueFd open_dataset_file(const std::string& dataset_dir, const std::vector<std::string>& parts) {
  std::filesystem::path joined(dataset_dir);
  for (const auto& p : parts) joined /= p;
  const std::string path = joined.string();  // as tile_path() spells it
  std::string shown;
  UniqueFd dir(::open(dataset_dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC));
  if (dir.get() < 0) throw Error(path, std::string("cannot open: ") + std::strerror(errno));
  for (std::size_t i = 0; i < parts.size(); ++i) {
    const bool last = i + 1 == parts.size();
    shown += (i ? "/" : "") + parts[i];
    // O_NONBLOCK: a FIFO planted as a tile must not block the open.
    const int flags = O_RDONLY | O_NOFOLLOW | O_CLOEXEC | (last ? O_NONBLOCK : O_DIRECTORY);
    UniqueFd next(::openat(dir.get(), parts[i].c_str(), flags));
    if (next.get() < 0) {
      const int err = errno;
      struct stat st {};
      if (::fstatat(dir.get(), parts[i].c_str(), &st, AT_SYMLINK_NOFOLLOW) == 0 && S_ISLNK(st.st_mode))
        throw Error(path, (last ? std::string("is") : shown + " is") +
                              " a symbolic link: dataset files are opened without following links");
      throw Error(path, std::string("cannot open: ") + std::strerror(err));
    }
    dir = std::move(next);
  }
  struct stat st {};
  if (::fstat(dir.get(), &st) != 0 || !S_ISREG(st.st_mode)) throw Error(path, "is not a regular file");
  ::fcntl(dir.get(), F_SETFL, ::fcntl(dir.get(), F_GETFL) & ~O_NONBLOCK);
  return dir;
}

std::string read_dataset_text(const std::string& dataset_dir, const std::string& name) {
  UniqueFd fd = open_dataset_file(dataset_dir, {name});
  std::string text;
  char buf[65536];
  for (;;) {
    const ssize_t n = ::read(fd.get(), buf, sizeof buf);
    if (n == 0) return text;
    if (n < 0) {
      if (errno == EINTR) continue;
      throw Error((std::filesystem::path(dataset_dir) / name).string(),
                  std::string("cannot read: ") + std::strerror(errno));
    }
    text.append(buf, std::size_t(n));
  }
}

}  // namespace voxel
