#pragma once
// PNG input (libpng): tiles and maps. Every reader error names the file and says what is wrong
// with it (missing, not a PNG, truncated, unsupported layout). Writing PNGs is codec's
// (voxel/codec/png.hpp). Sizes above kMaxPngSide per side or
// kMaxPngPixels in all are refused before any pixel memory is allocated.
#include <cstdint>
#include <string>
#include <vector>

#include "voxel/core/image.hpp"

namespace voxel {

inline constexpr int kMaxPngSide = 1 << 16;
inline constexpr std::int64_t kMaxPngPixels = std::int64_t(1) << 26;  // 8192 x 8192

struct PngHeader {
  int width = 0, height = 0, bit_depth = 0, color_type = 0;  // libpng's colour types
};

PngHeader read_png_header(const std::string& path);
// The header of a file the caller opened (read from its start; the descriptor stays open).
PngHeader read_png_header(int fd, const std::string& name);

// Any PNG (palette, grey, grey+alpha, RGB, RGBA, 8 or 16 bit) as 8-bit RGB; alpha is dropped.
Image read_png_rgb(const std::string& path);
// A grey PNG (8 or 16 bit) as values with their bit depth. Colour PNGs are refused (file named).
GreyImage read_png_grey(const std::string& path);
// The same on a file the caller opened (a dataset's tile, opened without following links:
// dataset_file.hpp), read from its start; `name` names it in errors. The descriptor stays open.
Image read_png_rgb(int fd, const std::string& name);
GreyImage read_png_grey(int fd, const std::string& name);

}  // namespace voxel
