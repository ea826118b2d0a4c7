#pragma once
// A 64 x 64 classic map pair for the CLI tests: dir/c.png (a colour gradient that is never the
// sky colour) and dir/h.png (8-bit heights from height_code(i, j)). Returns "c.png:h.png", the
// value of --map.
#include <cstdint>
#include <string>

#include "temp_dir.hpp"
#include "voxel/codec/png.hpp"
#include "voxel/render/png.hpp"

namespace voxel::test {

template <class HeightCode>
std::string write_map_pair_files(const TempDir& dir, HeightCode height_code) {
  constexpr int kSide = 64;
  Image c(kSide, kSide);
  GreyImage h;
  h.width = h.height = kSide;
  h.bits = 8;
  for (int j = 0; j < kSide; ++j)
    for (int i = 0; i < kSide; ++i) {
      h.value.push_back(std::uint16_t(height_code(i, j)));
      std::uint8_t* p = c.pixel(i, j);
      p[0] = std::uint8_t(i * 4), p[1] = std::uint8_t(j * 4), p[2] = 90;
    }
  codec::write_png(dir / "c.png", c);
  codec::write_png(dir / "h.png", h);
  return dir / "c.png" + ":" + dir / "h.png";
}

}  // namespace voxel::test
