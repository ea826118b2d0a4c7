#pragma once
// Encoding rendered views for the wire and for files: PNG (lossless, png.hpp), JPEG (TurboJPEG)
// and WebP (lossy, libwebp), chosen by name (`format=`), by file extension or by an Accept header.
// Decoders are here for the tests that check each format against the rendered pixels.
//
// Numerical contract: PNG is exact (decodes to the same bytes). JPEG and WebP are lossy: at the
// default quality 85, 31-32 dB PSNR on a view whose colours change every sample (the worst case,
// tests/codec/codec_test.cpp), 30-31 dB on a small 96x64 view over HTTP (tests/server).
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "voxel/codec/png.hpp"
#include "voxel/core/image.hpp"

namespace voxel::codec {

enum class ImageFormat { png, jpeg, webp };

// "png", "jpeg" (or "jpg"), "webp"; nullopt otherwise.
std::optional<ImageFormat> format_from_name(std::string_view name);
// By the file's extension (.png, .jpg/.jpeg, .webp; any case); nullopt for anything else.
std::optional<ImageFormat> format_from_path(const std::string& path);
// The first of png/jpeg/webp an Accept header value admits, in the header's q order (ties: the
// order listed); nullopt when it names none of them (including "*/*" alone: the caller's default).
std::optional<ImageFormat> format_from_accept(std::string_view accept);
const char* format_name(ImageFormat f);  // "png", "jpeg", "webp"
const char* mime_type(ImageFormat f);    // "image/png", ...

struct EncodeOptions {
  int quality = 85;   // JPEG and WebP, 1..100
  int png_level = 1;  // PNG deflate level, 0..12 for fast (1: fastest that still compresses: ISA-L; others
                      // libdeflate's), 0..9 for libpng
  int threads = 1;    // JPEG strips, PNG deflate parts made at once on the shared pool (0: every usable CPU)
  // Last, so that positional initializers {quality, png_level, threads} keep their meaning.
  PngEncoder png_encoder = PngEncoder::fast;  // png.hpp
  // Non-empty: the still's pose JSON, in the file as metadata.hpp says (PNG iTXt + sRGB, JPEG and
  // WebP XMP); the pixels are the same either way.
  std::string pose;
};

// Throws voxel::Error("format"/"quality", ...) on a bad option; never returns an empty buffer.
std::vector<std::uint8_t> encode(const Image& image, ImageFormat format, const EncodeOptions& options = {});

// A standard PNG (8-bit RGB or 16-bit grey, no interlace, filter type 0 "none" on every row) as one
// zlib stream: what libpng, browsers and pngcheck read. Level 1: ISA-L (igzip), with threads > 1
// and 1 MB of rows or more in parts of whole rows deflated at once and joined into the one stream.
// Other levels: one libdeflate stream, or with threads > 1, levels 2-9 and 1 MB of rows or more,
// parts by zlib, the last by libdeflate. The same pixels every way.
std::vector<std::uint8_t> encode_png(const Image& image, int level = 1, int threads = 1);
std::vector<std::uint8_t> encode_png(const GreyImage& image, int level = 1, int threads = 1);  // bits 8 or 16
// The same with one PNG filter on every row instead of "none": the filter (sub, up, average or
// paeth, or none) whose output has the smallest sum of absolute bytes over a sample of the rows.
std::vector<std::uint8_t> encode_png_filtered(const Image& image, int level = 1, int threads = 1);
std::vector<std::uint8_t> encode_png_filtered(const GreyImage& image, int level = 1, int threads = 1);
// 4:2:0 chroma, TurboJPEG's fast DCT. With threads > 1 and an image of 128 K pixels or more, strips
// of whole MCU rows are encoded at once and joined with restart markers (a standard baseline JPEG
// that decodes to exactly the pixels of the one-strip encoding).
std::vector<std::uint8_t> encode_jpeg(const Image& image, int quality = 85, int threads = 1);
// libwebp lossy, method 0 (its fastest).
std::vector<std::uint8_t> encode_webp(const Image& image, int quality = 85);

Image decode_jpeg(const std::uint8_t* data, std::size_t size);
Image decode_webp(const std::uint8_t* data, std::size_t size);

// Peak signal-to-noise ratio of b against a in dB over the 8-bit channels (99 when identical).
double psnr(const Image& a, const Image& b);

}  // namespace voxel::codec
