#pragma once
// PNG's five row filters (PNG spec, section 9) and the choice of one filter for a whole image.
// A filtered scanline is its filter byte then the row's bytes minus a prediction from the bytes
// `bpp` to the left (a), above (b) and above-left (c), each 0 outside the image (mod 256).
#include <cstddef>
#include <cstdint>

namespace voxel::codec {

enum class PngFilter : std::uint8_t { none = 0, sub = 1, up = 2, average = 3, paeth = 4 };

// Writes row `cur` (n bytes, bpp bytes a pixel) filtered with `f` into out[0..n); `prev` is the
// row above, or null for the first row.
void filter_row(PngFilter f, const std::uint8_t* cur, const std::uint8_t* prev, std::size_t n, int bpp,
                std::uint8_t* out);

// The filter whose output has the smallest sum of |signed byte| over every `step`-th row (libpng's
// heuristic, made once per image instead of once per row): a cheap estimate of what deflates
// smallest. `rows`: h rows of n bytes, contiguous.
PngFilter choose_filter(const std::uint8_t* rows, std::size_t n, int h, int bpp, int step);

}  // namespace voxel::codec
