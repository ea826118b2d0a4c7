#pragma once
// The one PNG path: every PNG the project writes (views over HTTP and from the CLI, dataset tiles,
// flyover frames) is made here, by one of the encoders picked by PngOptions::encoder:
//   fast                ISA-L at level 1, else libdeflate (zlib for parts), filter "none" on every
//                       row, parts of whole rows deflated at once with threads > 1 (codec.hpp)
//   filtered            the same deflate, with one filter for the whole image chosen from a sample
//                       of its rows (codec.hpp's encode_png_filtered; dataset tiles)
//   libpng              libpng with zlib at `level` and libpng's adaptive filter choice per row
//   libpng_unfiltered   the same with filter "none" (long runs of one code pack well unfiltered)
// Every encoder gives a standard PNG that decodes to the same pixels; the bytes differ.
#include <cstdint>
#include <string>
#include <vector>

#include "voxel/core/image.hpp"

namespace voxel::codec {

enum class PngEncoder { fast, filtered, libpng, libpng_unfiltered };

struct PngOptions {
  PngEncoder encoder = PngEncoder::libpng;
  int level = 6;    // deflate level: 0..9 for libpng; 0..12 for fast (1: ISA-L)
  int threads = 1;  // fast only: parts deflated at once on the shared pool (0: every usable CPU)
  // Non-empty: the still's pose JSON, added as an iTXt chunk (key kPoseKey) with an sRGB chunk
  // after IHDR, whichever encoder (metadata.hpp). Empty: the encoder's bytes alone (tiles).
  std::string pose;
};

// Throws voxel::Error("png", ...) on an image without pixels or a grey image not of 8 or 16 bits.
std::vector<std::uint8_t> encode_png(const Image& image, const PngOptions& options);
std::vector<std::uint8_t> encode_png(const GreyImage& image, const PngOptions& options);  // bits 8 or 16

// Encodes and writes through a temporary file renamed into place (write_file_atomically), so a
// reader never sees half a PNG. Errors name `path`.
void write_png(const std::string& path, const Image& image, const PngOptions& options = {});
void write_png(const std::string& path, const GreyImage& image, const PngOptions& options = {});

// libpng alone (filter_none: every row "none"; else libpng's adaptive choice), zlib at level 0..9.
std::vector<std::uint8_t> encode_png_libpng(const Image& image, int level, bool filter_none);
std::vector<std::uint8_t> encode_png_libpng(const GreyImage& image, int level, bool filter_none);
// 8-bit RGBA (web-map tiles with transparency): `rgba` holds width * height * 4 bytes, row-major.
// libpng with its adaptive filters, zlib at level 0..9.
std::vector<std::uint8_t> encode_png_rgba(int width, int height, const std::uint8_t* rgba, int level);

}  // namespace voxel::codec
