#include "enclosed_voids.hpp"

#include <bit>

namespace voxel::ingest_detail {

EnclosedVoids::EnclosedVoids(int width, int height)
    : width_(width), height_(height), bits_((std::size_t(width) * std::size_t(height) + 63) / 64, 0) {}

void EnclosedVoids::clear_outside() {
  struct Span {
    int r, c0, c1;  // row r, columns [c0, c1] to scan for void runs
  };
  std::vector<Span> stack;
  // Clears the void run through (c, r) and queues the rows above and below it.
  auto flood_run = [&](int c, int r) {
    int a = c, b = c;
    while (a > 0 && enclosed(a - 1, r)) --a;
    while (b + 1 < width_ && enclosed(b + 1, r)) ++b;
    for (int k = a; k <= b; ++k) clear(k, r);
    if (r > 0) stack.push_back({r - 1, a, b});
    if (r + 1 < height_) stack.push_back({r + 1, a, b});
  };
  auto seed = [&](int c, int r) {
    if (enclosed(c, r)) flood_run(c, r);
  };
  for (int c = 0; c < width_; ++c) {
    seed(c, 0);
    seed(c, height_ - 1);
  }
  for (int r = 0; r < height_; ++r) {
    seed(0, r);
    seed(width_ - 1, r);
  }
  while (!stack.empty()) {
    const Span s = stack.back();
    stack.pop_back();
    for (int c = s.c0; c <= s.c1; ++c)
      if (enclosed(c, s.r)) flood_run(c, s.r);
  }
}

bool EnclosedVoids::any_in_rows(int y0, int y1) const {
  for (int r = y0; r < y1; ++r)
    for (int c = 0; c < width_; ++c)
      if (enclosed(c, r)) return true;
  return false;
}

std::int64_t EnclosedVoids::count() const {
  std::int64_t n = 0;
  for (auto w : bits_) n += std::popcount(w);
  return n;
}

}  // namespace voxel::ingest_detail
