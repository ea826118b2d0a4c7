// The PNG encoder choice (png.hpp): one switch, so every caller gets the same bytes for the same
// options.
#include "voxel/codec/png.hpp"

#include "voxel/codec/codec.hpp"
#include "voxel/codec/metadata.hpp"
#include "voxel/core/atomic_file.hpp"

namespace voxel::codec {

namespace {

template <class Img>
std::vector<std::uint8_t> encode_with(const Img& image, const PngOptions& o) {
  switch (o.encoder) {
    case PngEncoder::fast:
      return encode_png(image, o.level, o.threads);
    case PngEncoder::filtered:
      return encode_png_filtered(image, o.level, o.threads);
    case PngEncoder::libpng:
      return encode_png_libpng(image, o.level, false);
    case PngEncoder::libpng_unfiltered:
      return encode_png_libpng(image, o.level, true);
  }
  return encode_png(image, o.level, o.threads);
}

}  // namespace

std::vector<std::uint8_t> encode_png(const Image& image, const PngOptions& options) {
  if (options.pose.empty()) return encode_with(image, options);
  return with_png_metadata(encode_with(image, options), options.pose);
}
std::vector<std::uint8_t> encode_png(const GreyImage& image, const PngOptions& options) {
  if (options.pose.empty()) return encode_with(image, options);
  return with_png_metadata(encode_with(image, options), options.pose);
}

void write_png(const std::string& path, const Image& image, const PngOptions& options) {
  write_file_atomically(path, encode_png(image, options));
}
void write_png(const std::string& path, const GreyImage& image, const PngOptions& options) {
  write_file_atomically(path, encode_png(image, options));
}

}  // namespace voxel::codec
