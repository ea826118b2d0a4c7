#include "pyramid.hpp"

#include "voxel/core/hash.hpp"

namespace voxel {

Tile downsample_tile(const Tile& fine) {
  Tile c;
  c.w = (fine.w + 1) / 2;
  c.h = (fine.h + 1) / 2;
  c.code.resize(std::size_t(c.w) * c.h);
  c.color.resize(std::size_t(c.w) * c.h);
  for (int j = 0; j < c.h; ++j)
    for (int i = 0; i < c.w; ++i) {
      std::uint32_t hs = 0, r = 0, g = 0, b = 0, n = 0;
      for (int dj = 0; dj < 2; ++dj)
        for (int di = 0; di < 2; ++di) {
          int fi = 2 * i + di, fj = 2 * j + dj;
          if (fi >= fine.w || fj >= fine.h) continue;
          std::size_t k = std::size_t(fj) * fine.w + fi;
          hs += fine.code[k];
          r += fine.color[k].r;
          g += fine.color[k].g;
          b += fine.color[k].b;
          ++n;
        }
      std::size_t k = std::size_t(j) * c.w + i;
      c.code[k] = std::uint16_t((hs + n / 2) / n);
      c.color[k] = {std::uint8_t((r + n / 2) / n), std::uint8_t((g + n / 2) / n), std::uint8_t((b + n / 2) / n)};
    }
  return c;
}

std::string content_hash(const Tile& tile) {
  std::uint64_t h = fnv1a(&tile.w, sizeof tile.w);
  h = fnv1a(&tile.h, sizeof tile.h, h);
  h = fnv1a(tile.code.data(), tile.code.size() * sizeof(std::uint16_t), h);
  return hex16(fnv1a(tile.color.data(), tile.color.size() * sizeof(Rgb), h));
}

}  // namespace voxel
