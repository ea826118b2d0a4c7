#include "gif_palette.hpp"

#include <algorithm>

namespace voxel::flyover {

namespace {

constexpr int kBits = 5, kSide = 1 << kBits, kBins = kSide * kSide * kSide;

int bin_of(const std::uint8_t* p) {
  return ((p[0] >> (8 - kBits)) << (2 * kBits)) | ((p[1] >> (8 - kBits)) << kBits) | (p[2] >> (8 - kBits));
}
int channel(int bin, int c) { return (bin >> ((2 - c) * kBits)) & (kSide - 1); }

struct Box {
  std::vector<int> bins;  // non-empty bins inside
  std::uint64_t pixels = 0;
  int longest_channel(int& extent) const {
    int best = 0;
    extent = -1;
    for (int c = 0; c < 3; ++c) {
      int lo = kSide, hi = -1;
      for (int b : bins) lo = std::min(lo, channel(b, c)), hi = std::max(hi, channel(b, c));
      if (hi - lo > extent) extent = hi - lo, best = c;
    }
    return best;
  }
};

}  // namespace

PalettedImage quantize_median_cut(const Image& image) {
  std::vector<std::uint32_t> count(kBins, 0);
  std::vector<std::uint64_t> sum(std::size_t(kBins) * 3, 0);
  const std::size_t n = std::size_t(image.width) * std::size_t(image.height);
  std::vector<int> bin(n);
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint8_t* p = image.rgb.data() + 3 * i;
    const int b = bin_of(p);
    bin[i] = b;
    ++count[std::size_t(b)];
    for (int c = 0; c < 3; ++c) sum[std::size_t(b) * 3 + std::size_t(c)] += p[c];
  }
  std::vector<Box> boxes(1);
  for (int b = 0; b < kBins; ++b)
    if (count[std::size_t(b)]) boxes[0].bins.push_back(b), boxes[0].pixels += count[std::size_t(b)];

  while (boxes.size() < 256) {
    // The most populous box that can still be split.
    int pick = -1;
    for (std::size_t i = 0; i < boxes.size(); ++i)
      if (boxes[i].bins.size() > 1 && (pick < 0 || boxes[i].pixels > boxes[std::size_t(pick)].pixels)) pick = int(i);
    if (pick < 0) break;
    Box& box = boxes[std::size_t(pick)];
    int extent = 0;
    const int c = box.longest_channel(extent);
    std::sort(box.bins.begin(), box.bins.end(), [c](int a, int b) { return channel(a, c) < channel(b, c); });
    // Weighted median, keeping at least one bin on each side.
    std::uint64_t acc = 0;
    std::size_t cut = 1;
    for (; cut < box.bins.size(); ++cut) {
      acc += count[std::size_t(box.bins[cut - 1])];
      if (2 * acc >= box.pixels) break;
    }
    cut = std::min(cut, box.bins.size() - 1);
    Box upper;
    upper.bins.assign(box.bins.begin() + std::ptrdiff_t(cut), box.bins.end());
    box.bins.resize(cut);
    for (int b : upper.bins) upper.pixels += count[std::size_t(b)];
    box.pixels -= upper.pixels;
    boxes.push_back(std::move(upper));
  }

  PalettedImage out;
  std::vector<std::uint8_t> entry_of_bin(kBins, 0);
  for (std::size_t i = 0; i < boxes.size(); ++i) {
    std::uint64_t s[3] = {0, 0, 0};
    for (int b : boxes[i].bins) {
      entry_of_bin[std::size_t(b)] = std::uint8_t(i);
      for (int c = 0; c < 3; ++c) s[c] += sum[std::size_t(b) * 3 + std::size_t(c)];
    }
    const std::uint64_t px = std::max<std::uint64_t>(boxes[i].pixels, 1);
    std::uint32_t rgb = 0;
    for (int c = 0; c < 3; ++c) rgb = (rgb << 8) | std::uint32_t((s[c] + px / 2) / px);
    out.palette[i] = 0xFF000000u | rgb;
  }
  for (std::size_t i = boxes.size(); i < 256; ++i) out.palette[i] = 0xFF000000u;
  out.index.resize(n);
  for (std::size_t i = 0; i < n; ++i) out.index[i] = entry_of_bin[std::size_t(bin[i])];
  return out;
}

}  // namespace voxel::flyover
