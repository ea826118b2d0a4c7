#pragma once
// A 256-colour palette generated for one frame (median cut), for GIF output.
//
// Colours are first reduced to 5 bits per channel (32768 bins, an error of at most 4 levels of
// 255 per channel before the cut); the cut splits the box with the most pixels along its longest
// side at the weighted median until there are 256 boxes (or one bin per box). Each palette entry is
// the pixel-weighted mean of its box; a pixel takes the entry of the box its bin lies in.
#include <array>
#include <cstdint>
#include <vector>

#include "voxel/core/image.hpp"

namespace voxel::flyover {

struct PalettedImage {
  std::array<std::uint32_t, 256> palette{};  // 0xAARRGGBB (FFmpeg's PAL8 layout), alpha 0xFF
  std::vector<std::uint8_t> index;           // width * height entries, row-major
};

PalettedImage quantize_median_cut(const Image& image);

}  // namespace voxel::flyover
