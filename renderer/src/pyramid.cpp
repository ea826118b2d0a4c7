#include "pyramid.hpp"

#include "voxel/core/hash.hpp"
#include "voxel/render/pyramid_rule.hpp"

namespace voxel {

Tile downsample_tile(const Tile& fine) {
  Tile c;
  c.w = (fine.w + 1) / 2;
  c.h = (fine.h + 1) / 2;
  c.code.resize(std::size_t(c.w) * c.h);
  c.color.resize(std::size_t(c.w) * c.h);
  // Map pairs have no nodata: every child counts; codes and colours are rounded means.
  downsample_2x2(
      fine.w, fine.h, [](std::size_t) { return true; },
      [&](std::size_t k, const std::size_t* child, int n) {
        std::uint32_t hs = 0, r = 0, g = 0, b = 0;
        for (int m = 0; m < n; ++m) {
          hs += fine.code[child[m]];
          r += fine.color[child[m]].r;
          g += fine.color[child[m]].g;
          b += fine.color[child[m]].b;
        }
        const std::uint32_t u = std::uint32_t(n);
        c.code[k] = std::uint16_t((hs + u / 2) / u);
        c.color[k] = {std::uint8_t((r + u / 2) / u), std::uint8_t((g + u / 2) / u), std::uint8_t((b + u / 2) / u)};
      });
  return c;
}

std::string content_hash(const Tile& tile) {
  std::uint64_t h = fnv1a(&tile.w, sizeof tile.w);
  h = fnv1a(&tile.h, sizeof tile.h, h);
  h = fnv1a(tile.code.data(), tile.code.size() * sizeof(std::uint16_t), h);
  return hex16(fnv1a(tile.color.data(), tile.color.size() * sizeof(Rgb), h));
}

}  // namespace voxel
