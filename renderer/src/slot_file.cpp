// The fast stores' level files (see slot_file.hpp).
#include "slot_file.hpp"

#include "store_disk_budget.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>

#include "voxel/core/hash.hpp"

namespace fs = std::filesystem;

namespace voxel {

namespace {

constexpr std::uint64_t kHeaderBytes = 4096;
constexpr std::uint32_t kFilled = 0x600D7115;

}  // namespace

struct SlotHeader {
  char magic[8];
  std::uint32_t level, tiles_x, tiles_y, tile_size, bits, reserved;
  char version[64];
  std::uint64_t check;  // FNV-1a of everything above
};

namespace {

std::uint64_t header_check(const SlotHeader& h) { return fnv1a(&h, offsetof(SlotHeader, check)); }

// Keys over 63 bytes are stored as their hash.
std::string stored_key(std::string key) { return key.size() > 63 ? hex16(fnv1a(key)) : key; }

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

}  // namespace

void SlotChecksum::mix(const std::uint8_t* block) {
  for (int k = 0; k < 4; ++k) {
    std::uint64_t w;
    std::memcpy(&w, block + 8 * k, 8);
    lane_[k] = (lane_[k] ^ w) * kPrime;
    sum_ += w;
  }
}

void SlotChecksum::add(const void* data, std::size_t n) {
  const auto* p = static_cast<const std::uint8_t*>(data);
  if (fill_ > 0) {  // complete a block begun by the previous part
    const std::size_t take = std::min(n, kBlock - fill_);
    std::memcpy(tail_ + fill_, p, take);
    fill_ += take, p += take, n -= take;
    if (fill_ < kBlock) return;
    mix(tail_);
    fill_ = 0;
  }
  for (; n >= kBlock; p += kBlock, n -= kBlock) mix(p);
  if (n > 0) {  // fill_ is 0 here: the first step completed the block or used up the part
    std::memcpy(tail_, p, n);
    fill_ = n;
  }
}

std::uint64_t SlotChecksum::value() const {
  std::uint64_t a = lane_[0];
  for (std::size_t i = 0; i < fill_; ++i) a = (a ^ tail_[i]) * kPrime;
  for (int k = 1; k < 4; ++k) a = (a ^ lane_[k]) * kPrime;
  return a ^ (sum_ * 0xC2B2AE3D27D4EB4FULL);
}

SlotFile::SlotFile(const std::string& dir, const std::string& name, const char (&magic)[9], int level,
                   const TerrainInfo& info, std::string version_key, std::size_t bytes_per_sample)
    : level_(level),
      tiles_x_(info.tiles_x(level)),
      tiles_y_(info.tiles_y(level)),
      tile_size_(info.tile_size),
      bits_(info.bits) {
  if (dir.empty()) return;
  path_ = (fs::path(dir) / name).string();
  slot_bytes_ = (std::uint64_t(tile_size_) * tile_size_ * bytes_per_sample + 4095) / 4096 * 4096;
  const std::uint64_t records = std::uint64_t(tiles_x_) * tiles_y_ * sizeof(SlotRecord);
  data_offset_ = kHeaderBytes + (records + 4095) / 4096 * 4096;
  open_or_rebuild(magic, stored_key(std::move(version_key)));
}

SlotFile::~SlotFile() {
  if (fd_ >= 0) ::close(fd_);  // the file stays on disk: its bytes stay counted
}

void SlotFile::recount_disk() {
  struct stat st {};
  if (fd_ < 0 || ::fstat(fd_, &st) != 0) return;
  const std::int64_t now = std::int64_t(st.st_blocks) * 512;
  store_disk_change(now - disk_bytes_);
  disk_bytes_ = now;
}

SlotHeader SlotFile::header(const char (&magic)[9], const std::string& version_key) const {
  SlotHeader h{};
  std::memcpy(h.magic, magic, 8);
  h.level = std::uint32_t(level_);
  h.tiles_x = std::uint32_t(tiles_x_);
  h.tiles_y = std::uint32_t(tiles_y_);
  h.tile_size = std::uint32_t(tile_size_);
  h.bits = std::uint32_t(bits_);
  std::memcpy(h.version, version_key.data(), std::min(version_key.size(), sizeof h.version - 1));
  h.check = header_check(h);
  return h;
}

bool SlotFile::rekey(const char (&magic)[9], std::string version_key) {
  const SlotHeader h = header(magic, stored_key(std::move(version_key)));
  return fd_ >= 0 && pwrite_all(fd_, &h, sizeof h, 0);
}

bool SlotFile::open_or_rebuild(const char (&magic)[9], const std::string& version_key) {
  const SlotHeader want = header(magic, version_key);
  const std::uint64_t size = file_bytes();

  // O_NOFOLLOW: a store file that is a link (to a crafted store, to a file to overwrite) is never
  // read or written through; it is replaced by a fresh file below.
  int fd = ::open(path_.c_str(), O_RDWR | O_CLOEXEC | O_NOFOLLOW);
  if (fd >= 0) {
    SlotHeader have{};
    struct stat st {};
    if (pread_all(fd, &have, sizeof have, 0) && std::memcmp(&have, &want, sizeof have) == 0 && ::fstat(fd, &st) == 0 &&
        std::uint64_t(st.st_size) == size) {
      fd_ = fd;
      no_readahead();
      recount_disk();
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
  ++rebuilds;
  fd_ = fd;
  no_readahead();
  recount_disk();
  return true;
}

// Reads are whole slots in the order views want them, never a stream: the kernel's readahead
// only spends time looking for pages to read ahead (a tenth of a cold view's time, perf).
void SlotFile::no_readahead() const { ::posix_fadvise(fd_, 0, 0, POSIX_FADV_RANDOM); }

bool SlotFile::valid(const SlotRecord& r) const {
  return r.state == kFilled && r.w > 0 && r.h > 0 && r.w <= tile_size_ && r.h <= tile_size_;
}

bool SlotFile::read_record(std::uint64_t index, SlotRecord& r) const {
  return fd_ >= 0 && pread_all(fd_, &r, sizeof r, record_offset(index)) && valid(r);
}

bool SlotFile::read(std::uint64_t index, std::uint64_t offset, void* out, std::size_t n) const {
  return fd_ >= 0 && pread_all(fd_, out, n, slot_offset(index) + offset);
}

bool SlotFile::write(std::uint64_t index, int w, int h, std::initializer_list<SlotPart> parts) {
  if (fd_ < 0 || w < 1 || h < 1 || w > tile_size_ || h > tile_size_) return false;
  std::uint64_t total = 0;
  for (const SlotPart& p : parts) total += p.bytes;
  if (total > slot_bytes_) return false;
  // A slot not on disk yet takes up to slot_bytes_ more, and its record maybe a fresh 4 KiB page
  // (reserved in the budget while it is written, so that writers at once cannot all pass it); a
  // rewritten one takes no more.
  SlotRecord old{};
  const bool fresh = !(read_record(index, old) && valid(old));
  const std::uint64_t reserve = slot_bytes_ + 4096;
  if (fresh && !store_disk_room(reserve, path_)) return false;
  const bool ok = write_slot(index, w, h, parts, total);
  recount_disk();
  if (fresh) store_disk_change(-std::int64_t(reserve));  // the reservation, now counted by recount_disk
  return ok;
}

bool SlotFile::write_slot(std::uint64_t index, int w, int h, std::initializer_list<SlotPart> parts,
                          std::uint64_t total) {
  SlotChecksum sum(total);
  std::uint64_t at = slot_offset(index);
  for (const SlotPart& p : parts) {
    sum.add(p.data, p.bytes);
    if (!pwrite_all(fd_, p.data, p.bytes, at)) return false;
    at += p.bytes;
  }
  const SlotRecord rec{kFilled, std::uint16_t(w), std::uint16_t(h), sum.value()};
  if (!pwrite_all(fd_, &rec, sizeof rec, record_offset(index))) return false;
  ++fills;
  return true;
}

}  // namespace voxel
