#pragma once
// The strip's column-major 32-bit samples into the row-major 3-byte image (n = 1): the one
// transpose per frame (strip.hpp). Words are 0x00BBGGRR, so a pixel is the word's first 3 bytes.
#include <cstddef>
#include <cstdint>

#include "voxel/render/texel.hpp"

namespace voxel {

// Rows [0, h) of `columns` sample columns (column k at px + k * rows) into image rows starting at
// `out` (row r at out + r * stride, 3 bytes a pixel). Writes exactly the strip's own bytes (the
// bytes after its last pixel belong to another strip, written by another thread). Picks the SSSE3
// path at run time where the CPU has it; the portable path gives the same bytes.
void transpose_to_rgb(const Pixel* px, std::size_t rows, int columns, int h, std::uint8_t* out, std::size_t stride);

// The portable path on its own (tests compare both).
void transpose_to_rgb_portable(const Pixel* px, std::size_t rows, int columns, int h, std::uint8_t* out,
                               std::size_t stride);

}  // namespace voxel
