// libpng as one of codec's PNG encoders (png.hpp). Its errors never escape as longjmp: each call
// owns its setjmp frame and converts libpng's message into a voxel::Error.
#include <png.h>

#include <algorithm>
#include <string>

#include "voxel/codec/png.hpp"
#include "voxel/core/error.hpp"

namespace voxel::codec {

namespace {

void on_png_error(png_structp png, png_const_charp msg) {
  auto* out = static_cast<std::string*>(png_get_error_ptr(png));
  if (out) *out = msg;
  png_longjmp(png, 1);
}
void on_png_warning(png_structp, png_const_charp) {}

void append_bytes(png_structp png, png_bytep data, png_size_t n) {
  auto* out = static_cast<std::vector<std::uint8_t>*>(png_get_io_ptr(png));
  out->insert(out->end(), data, data + n);
}
void no_flush(png_structp) {}

// Encodes rows of `bytes_per_row` bytes; type/depth are libpng's. swap16: the rows hold
// little-endian 16-bit samples (PNG's are big-endian).
std::vector<std::uint8_t> encode(int w, int h, int type, int depth, const std::uint8_t* data, std::size_t bytes_per_row,
                                 int level, bool filter_none, bool swap16) {
  std::vector<std::uint8_t> out;
  std::string message;
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &message, on_png_error, on_png_warning);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!info) throw Error("png", "out of memory creating a PNG writer");
  std::vector<png_const_bytep> rows(h);
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    throw Error("png", "encoding failed: " + message);
  }
  png_set_write_fn(png, &out, append_bytes, no_flush);
  png_set_IHDR(png, info, w, h, depth, type, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_set_compression_level(png, level);
  if (filter_none) png_set_filter(png, 0, PNG_FILTER_NONE);
  png_write_info(png, info);
  if (swap16) png_set_swap(png);
  for (int r = 0; r < h; ++r) rows[r] = data + std::size_t(r) * bytes_per_row;
  png_write_image(png, const_cast<png_bytepp>(rows.data()));
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return out;
}

}  // namespace

std::vector<std::uint8_t> encode_png_libpng(const Image& image, int level, bool filter_none) {
  return encode(image.width, image.height, PNG_COLOR_TYPE_RGB, 8, image.rgb.data(), std::size_t(image.width) * 3, level,
                filter_none, false);
}

std::vector<std::uint8_t> encode_png_libpng(const GreyImage& image, int level, bool filter_none) {
  if (image.bits == 16)
    return encode(image.width, image.height, PNG_COLOR_TYPE_GRAY, 16,
                  reinterpret_cast<const std::uint8_t*>(image.value.data()), std::size_t(image.width) * 2, level,
                  filter_none, true);
  std::vector<std::uint8_t> bytes(image.value.size());
  for (std::size_t i = 0; i < bytes.size(); ++i) bytes[i] = std::uint8_t(std::min<std::uint16_t>(image.value[i], 255));
  return encode(image.width, image.height, PNG_COLOR_TYPE_GRAY, 8, bytes.data(), std::size_t(image.width), level,
                filter_none, false);
}

std::vector<std::uint8_t> encode_png_rgba(int width, int height, const std::uint8_t* rgba, int level) {
  if (width <= 0 || height <= 0) throw Error("png", "an RGBA image without pixels");
  return encode(width, height, PNG_COLOR_TYPE_RGBA, 8, rgba, std::size_t(width) * 4, std::clamp(level, 0, 9), false,
                false);
}

}  // namespace voxel::codec
