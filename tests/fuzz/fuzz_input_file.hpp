#pragma once
// The fuzz input as a file path for readers that take one (PNG, GeoTIFF): an in-memory file
// (memfd) reached through /proc/self/fd, so no disk is touched per input.
#include <sys/mman.h>
#include <unistd.h>

#include <cstdint>
#include <string>

namespace voxel::fuzz {

class InputFile {
 public:
  InputFile(const std::uint8_t* data, std::size_t size) : fd_(memfd_create("fuzz", 0)) {
    std::size_t done = 0;
    while (fd_ >= 0 && done < size) {
      ssize_t n = ::write(fd_, data + done, size - done);
      if (n <= 0) break;
      done += std::size_t(n);
    }
  }
  ~InputFile() {
    if (fd_ >= 0) ::close(fd_);
  }
  std::string path() const { return "/proc/self/fd/" + std::to_string(fd_); }

 private:
  int fd_;
};

}  // namespace voxel::fuzz
