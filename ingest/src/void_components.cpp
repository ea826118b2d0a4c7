#include "void_components.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <numeric>

#include "voxel/core/error.hpp"

namespace voxel::ingest_detail {

namespace {

// Files: forward.runs / forward.index (row r's record offset at 8 r), enclosed.runs /
// enclosed.index (row r's offset at 8 (height - 1 - r): the backward pass appends).
std::string file(const std::string& dir, const char* name) { return dir + "/" + name; }

std::FILE* open_append(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) throw Error(path, "cannot create the void runs file (" + std::string(std::strerror(errno)) + ")");
  return f;
}

void put(std::FILE* f, const void* p, std::size_t n, const std::string& path) {
  if (n > 0 && std::fwrite(p, 1, n, f) != n)
    throw Error(path, "cannot write the void runs file (disk full?) (" + std::string(std::strerror(errno)) + ")");
}

void close_checked(std::FILE*& f, const std::string& path) {
  const bool ok = std::fclose(f) == 0;
  f = nullptr;
  if (!ok) throw Error(path, "cannot write the void runs file (disk full?)");
}

class Reader {
 public:
  explicit Reader(const std::string& path) : path_(path), fd_(::open(path.c_str(), O_RDONLY | O_CLOEXEC)) {
    if (fd_ < 0) throw Error(path, "cannot open the void runs file (" + std::string(std::strerror(errno)) + ")");
  }
  ~Reader() { ::close(fd_); }
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;
  void read(void* p, std::size_t n, std::uint64_t at) const {
    char* c = static_cast<char*>(p);
    while (n > 0) {
      const ssize_t got = ::pread(fd_, c, n, off_t(at));
      if (got < 0 && errno == EINTR) continue;
      if (got <= 0) throw Error(path_, "cannot read the void runs file (truncated?)");
      c += got;
      n -= std::size_t(got);
      at += std::uint64_t(got);
    }
  }
  template <class T>
  T value(std::uint64_t at) const {
    T v;
    read(&v, sizeof v, at);
    return v;
  }

 private:
  std::string path_;
  int fd_;
};

// Calls f(i, j) for every run i of `a` that overlaps a run j of `b` (both sorted, disjoint).
template <class F>
void overlaps(const std::vector<Run>& a, const std::vector<Run>& b, F&& f) {
  std::size_t i = 0, j = 0;
  while (i < a.size() && j < b.size()) {
    if (a[i].c0 <= b[j].c1 && b[j].c0 <= a[i].c1) f(i, j);
    if (a[i].c1 < b[j].c1)
      ++i;
    else
      ++j;
  }
}

std::uint32_t find(std::vector<std::uint32_t>& parent, std::uint32_t x) {
  while (parent[x] != x) x = parent[x] = parent[parent[x]];
  return x;
}

}  // namespace

VoidComponents::VoidComponents(int width, int height, std::string dir)
    : width_(width), height_(height), dir_(std::move(dir)) {
  forward_ = open_append(file(dir_, "forward.runs"));
  forward_index_ = open_append(file(dir_, "forward.index"));
}

VoidComponents::~VoidComponents() {
  if (forward_) std::fclose(forward_);
  if (forward_index_) std::fclose(forward_index_);
  ::unlink(file(dir_, "forward.runs").c_str());
  ::unlink(file(dir_, "forward.index").c_str());
}

void VoidComponents::add_row(int r, const float* z) {
  if (r != next_row_) throw Error(dir_, "internal: void rows out of order");
  ++next_row_;
  std::vector<Run> runs;
  for (int c = 0; c < width_;) {
    if (!std::isnan(z[c])) {
      ++c;
      continue;
    }
    const int c0 = c;
    while (c < width_ && std::isnan(z[c])) ++c;
    runs.push_back({c0, c - 1});
  }
  // Union-find over the previous row's components [0, P) and this row's runs [P, P + n).
  const std::uint32_t P = std::uint32_t(prev_status_.size()), n = std::uint32_t(runs.size());
  std::vector<std::uint32_t> parent(P + n);
  std::iota(parent.begin(), parent.end(), 0u);
  std::vector<std::uint8_t> status(P + n, 0);
  std::copy(prev_status_.begin(), prev_status_.end(), status.begin());
  const bool edge_row = r == 0 || r == height_ - 1;
  for (std::uint32_t i = 0; i < n; ++i) status[P + i] = edge_row || runs[i].c0 == 0 || runs[i].c1 == width_ - 1;
  overlaps(runs, prev_runs_, [&](std::size_t i, std::size_t j) {
    const std::uint32_t a = find(parent, P + std::uint32_t(i)), b = find(parent, prev_class_[j]);
    if (a != b) parent[std::max(a, b)] = std::min(a, b);
  });
  for (std::uint32_t x = 0; x < P + n; ++x) status[find(parent, x)] |= status[x];
  // This row's components, numbered in order of their first run.
  std::vector<std::uint32_t> number(P + n, UINT32_MAX), cls(n);
  std::vector<std::uint8_t> cls_status;
  for (std::uint32_t i = 0; i < n; ++i) {
    const std::uint32_t root = find(parent, P + i);
    if (number[root] == UINT32_MAX) {
      number[root] = std::uint32_t(cls_status.size());
      cls_status.push_back(status[root]);
    }
    cls[i] = number[root];
  }
  // Record: n, n runs, n classes, the class count, the class statuses.
  const std::string path = file(dir_, "forward.runs");
  put(forward_index_, &forward_bytes_, sizeof forward_bytes_, path);
  const std::uint32_t k = std::uint32_t(cls_status.size());
  put(forward_, &n, sizeof n, path);
  put(forward_, runs.data(), n * sizeof(Run), path);
  put(forward_, cls.data(), n * sizeof(std::uint32_t), path);
  put(forward_, &k, sizeof k, path);
  put(forward_, cls_status.data(), k, path);
  forward_bytes_ += sizeof n + n * (sizeof(Run) + sizeof(std::uint32_t)) + sizeof k + k;
  prev_runs_ = std::move(runs);
  prev_class_ = std::move(cls);
  prev_status_ = std::move(cls_status);
}

std::int64_t VoidComponents::finish() {
  if (next_row_ != height_) throw Error(dir_, "internal: void rows missing");
  close_checked(forward_, file(dir_, "forward.runs"));
  close_checked(forward_index_, file(dir_, "forward.index"));
  const Reader in(file(dir_, "forward.runs")), index(file(dir_, "forward.index"));
  const std::string out_path = file(dir_, "enclosed.runs");
  std::FILE* out = open_append(out_path);
  std::FILE* out_index = open_append(file(dir_, "enclosed.index"));
  std::int64_t enclosed = 0;
  std::uint64_t out_bytes = 0;
  std::vector<Run> next_runs;            // row r + 1
  std::vector<std::uint8_t> next_final;  // per run of row r + 1: 1 = its component touches an edge
  try {
    for (int r = height_ - 1; r >= 0; --r) {
      std::uint64_t at = index.value<std::uint64_t>(std::uint64_t(r) * 8);
      const auto n = in.value<std::uint32_t>(at);
      at += sizeof n;
      std::vector<Run> runs(n);
      std::vector<std::uint32_t> cls(n);
      in.read(runs.data(), n * sizeof(Run), at);
      at += n * sizeof(Run);
      in.read(cls.data(), n * sizeof(std::uint32_t), at);
      at += n * sizeof(std::uint32_t);
      const auto k = in.value<std::uint32_t>(at);
      at += sizeof k;
      std::vector<std::uint8_t> final_status(k);
      in.read(final_status.data(), k, at);
      overlaps(runs, next_runs, [&](std::size_t i, std::size_t j) { final_status[cls[i]] = next_final[j]; });
      std::vector<Run> kept;
      std::vector<std::uint8_t> run_final(n);
      for (std::uint32_t i = 0; i < n; ++i) {
        run_final[i] = final_status[cls[i]];
        if (run_final[i]) continue;
        kept.push_back(runs[i]);
        enclosed += runs[i].c1 - runs[i].c0 + 1;
      }
      const auto m = std::uint32_t(kept.size());
      put(out_index, &out_bytes, sizeof out_bytes, out_path);
      put(out, &m, sizeof m, out_path);
      put(out, kept.data(), m * sizeof(Run), out_path);
      out_bytes += sizeof m + m * sizeof(Run);
      next_runs = std::move(runs);
      next_final = std::move(run_final);
    }
  } catch (...) {
    std::fclose(out);
    std::fclose(out_index);
    throw;
  }
  close_checked(out, out_path);
  close_checked(out_index, file(dir_, "enclosed.index"));
  ::unlink(file(dir_, "forward.runs").c_str());
  ::unlink(file(dir_, "forward.index").c_str());
  return enclosed;
}

EnclosedRuns::EnclosedRuns(std::string dir, int width, int height)
    : dir_(std::move(dir)), width_(width), height_(height) {}

EnclosedVoids EnclosedRuns::window(int r0, int r1) const {
  r0 = std::max(0, r0);
  r1 = std::min(height_, r1);
  EnclosedVoids mask(width_, r0, std::max(r0, r1));
  if (r1 <= r0) return mask;
  const Reader in(file(dir_, "enclosed.runs")), index(file(dir_, "enclosed.index"));
  std::vector<Run> runs;
  for (int r = r0; r < r1; ++r) {
    std::uint64_t at = index.value<std::uint64_t>(std::uint64_t(height_ - 1 - r) * 8);
    const auto n = in.value<std::uint32_t>(at);
    runs.resize(n);
    in.read(runs.data(), n * sizeof(Run), at + sizeof n);
    for (const Run& run : runs)
      for (int c = run.c0; c <= run.c1; ++c) mask.mark_void(c, r);
  }
  return mask;
}

}  // namespace voxel::ingest_detail
