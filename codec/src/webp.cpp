// WebP through libwebp's advanced API: lossy, method 0 (the fastest; method 4, WebPEncodeRGB's
// default, is ~3x slower for a few percent smaller files).
#include <webp/decode.h>
#include <webp/encode.h>

#include "voxel/codec/codec.hpp"
#include "voxel/core/error.hpp"

namespace voxel::codec {

std::vector<std::uint8_t> encode_webp(const Image& image, int quality) {
  if (quality < 1 || quality > 100) throw Error("quality", std::to_string(quality) + " is outside [1, 100]");
  if (image.width > WEBP_MAX_DIMENSION || image.height > WEBP_MAX_DIMENSION)
    throw Error("webp", "images over " + std::to_string(WEBP_MAX_DIMENSION) + " pixels a side cannot be WebP");
  WebPConfig config;
  if (!WebPConfigPreset(&config, WEBP_PRESET_DEFAULT, float(quality))) throw Error("webp", "libwebp version mismatch");
  config.method = 0;
  WebPPicture pic;
  if (!WebPPictureInit(&pic)) throw Error("webp", "libwebp version mismatch");
  pic.width = image.width;
  pic.height = image.height;
  WebPMemoryWriter writer;
  WebPMemoryWriterInit(&writer);
  pic.writer = WebPMemoryWrite;
  pic.custom_ptr = &writer;
  bool ok = WebPPictureImportRGB(&pic, image.rgb.data(), image.width * 3) && WebPEncode(&config, &pic);
  int code = pic.error_code;
  WebPPictureFree(&pic);
  if (!ok) {
    WebPMemoryWriterClear(&writer);
    throw Error("webp", "encoding failed (libwebp error " + std::to_string(code) + ")");
  }
  std::vector<std::uint8_t> out(writer.mem, writer.mem + writer.size);
  WebPMemoryWriterClear(&writer);
  return out;
}

Image decode_webp(const std::uint8_t* data, std::size_t size) {
  int w = 0, h = 0;
  if (!WebPGetInfo(data, size, &w, &h)) throw Error("webp", "not a WebP image");
  Image out(w, h);
  if (!WebPDecodeRGBInto(data, size, out.rgb.data(), out.rgb.size(), w * 3)) throw Error("webp", "corrupt WebP image");
  return out;
}

}  // namespace voxel::codec
