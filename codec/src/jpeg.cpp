// JPEG through TurboJPEG: 4:2:0, fast integer DCT (the quality loss is far below the 4:2:0 one).
#include <turbojpeg.h>

#include <memory>

#include "voxel/codec/codec.hpp"
#include "voxel/core/error.hpp"

namespace voxel::codec {

namespace {
struct HandleDeleter {
  void operator()(void* h) const { tjDestroy(h); }
};
using Handle = std::unique_ptr<void, HandleDeleter>;

// One handle per thread: tjInitCompress allocates a few hundred KB.
tjhandle compressor() {
  thread_local Handle h(tjInitCompress());
  if (!h) throw Error("jpeg", "cannot create a TurboJPEG compressor");
  return h.get();
}
}  // namespace

std::vector<std::uint8_t> encode_jpeg(const Image& image, int quality) {
  if (quality < 1 || quality > 100) throw Error("quality", std::to_string(quality) + " is outside [1, 100]");
  tjhandle h = compressor();
  unsigned char* buf = nullptr;
  unsigned long size = 0;
  if (tjCompress2(h, image.rgb.data(), image.width, 0, image.height, TJPF_RGB, &buf, &size, TJSAMP_420, quality,
                  TJFLAG_FASTDCT) != 0) {
    std::string msg = tjGetErrorStr2(h);
    tjFree(buf);
    throw Error("jpeg", "encoding failed: " + msg);
  }
  std::vector<std::uint8_t> out(buf, buf + size);
  tjFree(buf);
  return out;
}

Image decode_jpeg(const std::uint8_t* data, std::size_t size) {
  Handle h(tjInitDecompress());
  if (!h) throw Error("jpeg", "cannot create a TurboJPEG decompressor");
  int w = 0, hgt = 0, sub = 0, cs = 0;
  if (tjDecompressHeader3(h.get(), data, (unsigned long)size, &w, &hgt, &sub, &cs) != 0)
    throw Error("jpeg", std::string("not a JPEG: ") + tjGetErrorStr2(h.get()));
  Image out(w, hgt);
  if (tjDecompress2(h.get(), data, (unsigned long)size, out.rgb.data(), w, 0, hgt, TJPF_RGB, 0) != 0)
    throw Error("jpeg", std::string("corrupt JPEG: ") + tjGetErrorStr2(h.get()));
  return out;
}

}  // namespace voxel::codec
