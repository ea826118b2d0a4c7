// The per-level tile store files (see tile_store.hpp).
#include "voxel/render/tile_store.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <vector>

#include "voxel/core/hash.hpp"
#include "voxel/core/prefault.hpp"

namespace fs = std::filesystem;

namespace voxel {

namespace {

constexpr char kMagic[8] = {'V', 'O', 'X', 'T', 'S', '0', '0', '1'};
constexpr std::uint64_t kHeaderBytes = 4096, kRecordBytes = 16;
constexpr std::uint32_t kFilled = 0x600D7115;

struct Header {
  char magic[8];
  std::uint32_t level, tiles_x, tiles_y, tile_size, bits, reserved;
  char version[64];
  std::uint64_t check;  // FNV-1a of everything above
};

struct Record {
  std::uint32_t state;
  std::uint16_t w, h;
  std::uint64_t checksum;
};
static_assert(sizeof(Record) == kRecordBytes);

std::uint64_t header_check(const Header& h) {
  return fnv1a(std::string(reinterpret_cast<const char*>(&h), offsetof(Header, check)));
}

// Cheap, word-wise: ~10 GB/s, so verifying a 320 KB tile costs ~30 us (FNV-1a would cost ~300).
// Over the concatenation of the parts add() is given, exactly as over one buffer holding them (a
// tile is read straight into its two arrays, without a buffer of its own).
class Checksum {
 public:
  explicit Checksum(std::uint64_t total_bytes) : b_(total_bytes) {}
  void add(const std::uint8_t* p, std::size_t n) {
    while (fill_ > 0 && n > 0) {  // complete a word begun by the previous part
      tail_[fill_++] = *p++;
      --n;
      if (fill_ == 8) {
        mix(load(tail_));
        fill_ = 0;
      }
    }
    for (; n >= 8; p += 8, n -= 8) mix(load(p));
    while (n > 0) tail_[fill_++] = *p++, --n;
  }
  std::uint64_t value() const {
    std::uint64_t a = a_;
    for (int i = 0; i < fill_; ++i) a = (a ^ tail_[i]) * kPrime;
    return a ^ (b_ * 0xC2B2AE3D27D4EB4FULL);
  }

 private:
  static constexpr std::uint64_t kPrime = 0x100000001B3ULL;
  static std::uint64_t load(const std::uint8_t* p) {
    std::uint64_t w;
    std::memcpy(&w, p, 8);
    return w;
  }
  void mix(std::uint64_t w) {
    a_ = (a_ ^ w) * kPrime;
    b_ += w;
  }
  std::uint64_t a_ = 0x9E3779B97F4A7C15ULL, b_;
  std::uint8_t tail_[8] = {};
  int fill_ = 0;
};

bool pread_all(int fd, void* buf, std::size_t n, std::uint64_t off) {
  auto* p = static_cast<char*>(buf);
  while (n > 0) {
    ssize_t r = ::pread(fd, p, n, off_t(off));
    if (r <= 0) return false;
    p += r, n -= std::size_t(r), off += std::uint64_t(r);
  }
  return true;
}

bool pwrite_all(int fd, const void* buf, std::size_t n, std::uint64_t off) {
  auto* p = static_cast<const char*>(buf);
  while (n > 0) {
    ssize_t r = ::pwrite(fd, p, n, off_t(off));
    if (r <= 0) return false;
    p += r, n -= std::size_t(r), off += std::uint64_t(r);
  }
  return true;
}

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

TileStore::TileStore(std::string dir, int level, const TerrainInfo& info, std::string version_key)
    : version_key_(std::move(version_key)),
      level_(level),
      tiles_x_(info.tiles_x(level)),
      tiles_y_(info.tiles_y(level)),
      tile_size_(info.tile_size),
      bits_(info.bits) {
  if (dir.empty()) return;
  path_ = (fs::path(dir) / ("L" + std::to_string(level) + ".tiles")).string();
  slot_bytes_ = (std::uint64_t(tile_size_) * tile_size_ * 5 + 4095) / 4096 * 4096;
  const std::uint64_t records = std::uint64_t(tiles_x_) * tiles_y_ * kRecordBytes;
  data_offset_ = kHeaderBytes + (records + 4095) / 4096 * 4096;
  if (version_key_.size() > 63) version_key_ = hex16(fnv1a(version_key_));
  open_or_rebuild();
}

TileStore::~TileStore() {
  if (fd_ >= 0) ::close(fd_);
}

std::uint64_t TileStore::slot_offset(std::uint64_t index) const { return data_offset_ + index * slot_bytes_; }

bool TileStore::open_or_rebuild() {
  Header want{};
  std::memcpy(want.magic, kMagic, 8);
  want.level = std::uint32_t(level_);
  want.tiles_x = std::uint32_t(tiles_x_);
  want.tiles_y = std::uint32_t(tiles_y_);
  want.tile_size = std::uint32_t(tile_size_);
  want.bits = std::uint32_t(bits_);
  std::memcpy(want.version, version_key_.data(), version_key_.size());
  want.check = header_check(want);
  const std::uint64_t size = slot_offset(std::uint64_t(tiles_x_) * tiles_y_);

  // O_NOFOLLOW: a store file that is a link (to a crafted store, to a file to overwrite) is never
  // read or written through; it is replaced by a fresh file below.
  int fd = ::open(path_.c_str(), O_RDWR | O_CLOEXEC | O_NOFOLLOW);
  if (fd >= 0) {
    Header have{};
    struct stat st {};
    if (pread_all(fd, &have, sizeof have, 0) && std::memcmp(&have, &want, sizeof have) == 0 && ::fstat(fd, &st) == 0 &&
        std::uint64_t(st.st_size) == size) {
      fd_ = fd;
      return true;
    }
    ::close(fd);  // stale (another dataset version) or corrupt: build a fresh one
  }
  // A new file renamed into place: readers of the old one (other processes) keep their inode.
  std::string tmp = path_ + ".tmp-" + std::to_string(::getpid());
  ::unlink(tmp.c_str());  // a leftover (or a planted link) of the same name: O_EXCL then makes our own
  fd = ::open(tmp.c_str(), O_RDWR | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
  if (fd < 0) return false;
  if (::ftruncate(fd, off_t(size)) != 0 || !pwrite_all(fd, &want, sizeof want, 0) ||
      ::rename(tmp.c_str(), path_.c_str()) != 0) {
    ::close(fd);
    ::unlink(tmp.c_str());
    return false;
  }
  ++rebuilds_;
  fd_ = fd;
  return true;
}

bool TileStore::read(int tx, int ty, Tile& tile) {
  if (fd_ < 0) return false;
  const std::uint64_t index = std::uint64_t(ty) * tiles_x_ + tx;
  Record rec{};
  if (!pread_all(fd_, &rec, sizeof rec, kHeaderBytes + index * kRecordBytes) || rec.state != kFilled) return false;
  if (rec.w == 0 || rec.h == 0 || rec.w > tile_size_ || rec.h > tile_size_) return false;
  const std::size_t n = std::size_t(rec.w) * rec.h;
  // Straight into the tile's arrays (codes, then colours, as stored): no buffer of 5 bytes a
  // sample to fault in, fill and copy out of on a cold start.
  resize_prefaulted(tile.code, n);
  resize_prefaulted(tile.color, n);
  auto* code = reinterpret_cast<std::uint8_t*>(tile.code.data());
  auto* color = reinterpret_cast<std::uint8_t*>(tile.color.data());
  const std::uint64_t at = slot_offset(index);
  if (!pread_all(fd_, code, n * 2, at) || !pread_all(fd_, color, n * 3, at + n * 2)) return false;
  Checksum sum(n * 5);
  sum.add(code, n * 2);
  sum.add(color, n * 3);
  if (sum.value() != rec.checksum) {
    ++repairs_;  // the caller decodes the PNGs and write() replaces the bad bytes
    return false;
  }
  tile.w = rec.w;
  tile.h = rec.h;
  ++hits_;
  return true;
}

void TileStore::write(int tx, int ty, const Tile& tile) {
  if (fd_ < 0 || tile.w < 1 || tile.h < 1 || tile.w > tile_size_ || tile.h > tile_size_) return;
  const std::uint64_t index = std::uint64_t(ty) * tiles_x_ + tx;
  const std::size_t n = std::size_t(tile.w) * tile.h;
  std::vector<std::uint8_t> buf(n * 5);
  std::memcpy(buf.data(), tile.code.data(), n * 2);
  std::memcpy(buf.data() + n * 2, tile.color.data(), n * 3);
  Checksum sum(buf.size());
  sum.add(buf.data(), buf.size());
  Record rec{kFilled, std::uint16_t(tile.w), std::uint16_t(tile.h), sum.value()};
  // Data first, then the record: a crash in between leaves a record that fails its checksum.
  if (pwrite_all(fd_, buf.data(), buf.size(), slot_offset(index)) &&
      pwrite_all(fd_, &rec, sizeof rec, kHeaderBytes + index * kRecordBytes))
    ++fills_;
}

TileStoreStats TileStore::stats() const { return {hits_.load(), fills_.load(), repairs_.load(), rebuilds_.load()}; }

}  // namespace voxel
