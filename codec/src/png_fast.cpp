// PNG writing without libpng: signature, IHDR, one IDAT holding a zlib stream made by libdeflate in
// one call (2-4x faster than zlib level 1 on rendered views), IEND; CRCs by libdeflate_crc32.
// Every row uses filter 0 (none): on these views the other filters cost more time than they save.
#include <libdeflate.h>

#include <cstring>
#include <memory>

#include "voxel/codec/codec.hpp"
#include "voxel/core/error.hpp"
#include "voxel/core/prefault.hpp"

namespace voxel::codec {

namespace {

void put32(std::vector<std::uint8_t>& out, std::uint32_t v) {
  out.push_back(std::uint8_t(v >> 24));
  out.push_back(std::uint8_t(v >> 16));
  out.push_back(std::uint8_t(v >> 8));
  out.push_back(std::uint8_t(v));
}

// Appends length, type, data and the CRC over type + data.
void chunk(std::vector<std::uint8_t>& out, const char* type, const std::uint8_t* data, std::size_t n) {
  put32(out, std::uint32_t(n));
  std::size_t start = out.size();
  out.insert(out.end(), type, type + 4);
  out.insert(out.end(), data, data + n);
  put32(out, libdeflate_crc32(0, out.data() + start, n + 4));
}

struct CompressorDeleter {
  void operator()(libdeflate_compressor* c) const { libdeflate_free_compressor(c); }
};

// One compressor per thread and level: allocating one costs more than compressing a small view.
libdeflate_compressor* compressor(int level) {
  thread_local std::unique_ptr<libdeflate_compressor, CompressorDeleter> c;
  thread_local int c_level = -1;
  if (!c || c_level != level) {
    c.reset(libdeflate_alloc_compressor(level));
    c_level = level;
    if (!c) throw Error("png", "cannot allocate a libdeflate compressor at level " + std::to_string(level));
  }
  return c.get();
}

// `rows` holds the filtered scanlines (filter byte + row bytes).
std::vector<std::uint8_t> assemble(int w, int h, int bit_depth, int color_type, const std::vector<std::uint8_t>& rows,
                                   int level) {
  if (level < 0 || level > 12) throw Error("png_level", std::to_string(level) + " is outside [0, 12]");
  libdeflate_compressor* c = compressor(level);
  // Reused per thread: a fresh 3 MB buffer per image costs more in page faults than the deflate
  // itself on a loaded VM (glibc hands large blocks back to the OS and faults them in again).
  thread_local std::vector<std::uint8_t> z;
  resize_prefaulted(z, libdeflate_zlib_compress_bound(c, rows.size()));
  std::size_t zn = libdeflate_zlib_compress(c, rows.data(), rows.size(), z.data(), z.size());
  if (zn == 0) throw Error("png", "libdeflate could not compress the image");
  std::vector<std::uint8_t> out;
  out.reserve(zn + 64);
  static const std::uint8_t sig[8] = {137, 80, 78, 71, 13, 10, 26, 10};
  out.insert(out.end(), sig, sig + 8);
  std::uint8_t ihdr[13] = {std::uint8_t(w >> 24),
                           std::uint8_t(w >> 16),
                           std::uint8_t(w >> 8),
                           std::uint8_t(w),
                           std::uint8_t(h >> 24),
                           std::uint8_t(h >> 16),
                           std::uint8_t(h >> 8),
                           std::uint8_t(h),
                           std::uint8_t(bit_depth),
                           std::uint8_t(color_type),
                           0,
                           0,
                           0};
  chunk(out, "IHDR", ihdr, sizeof ihdr);
  chunk(out, "IDAT", z.data(), zn);
  chunk(out, "IEND", nullptr, 0);
  return out;
}

}  // namespace

std::vector<std::uint8_t> encode_png(const Image& image, int level) {
  const std::size_t stride = std::size_t(image.width) * 3;
  if (image.width < 1 || image.height < 1 || image.rgb.size() != stride * image.height)
    throw Error("png", "image has no pixels or a wrong buffer size");
  thread_local std::vector<std::uint8_t> rows;  // reused: see assemble()
  resize_prefaulted(rows, (stride + 1) * image.height);
  for (int r = 0; r < image.height; ++r) {
    rows[r * (stride + 1)] = 0;
    std::memcpy(&rows[r * (stride + 1) + 1], image.rgb.data() + r * stride, stride);
  }
  return assemble(image.width, image.height, 8, 2, rows, level);
}

std::vector<std::uint8_t> encode_png(const GreyImage& image, int level) {
  if (image.bits != 8 && image.bits != 16) throw Error("png", "grey image bits must be 8 or 16");
  if (image.width < 1 || image.height < 1 || image.value.size() != std::size_t(image.width) * image.height)
    throw Error("png", "image has no pixels or a wrong buffer size");
  const int bytes = image.bits / 8;
  const std::size_t stride = std::size_t(image.width) * bytes;
  thread_local std::vector<std::uint8_t> rows;  // reused: see assemble()
  resize_prefaulted(rows, (stride + 1) * image.height);
  for (int r = 0; r < image.height; ++r) {
    std::uint8_t* p = &rows[r * (stride + 1)];
    *p++ = 0;
    const std::uint16_t* v = image.value.data() + std::size_t(r) * image.width;
    for (int c = 0; c < image.width; ++c) {
      if (bytes == 2) *p++ = std::uint8_t(v[c] >> 8);  // PNG samples are big-endian
      *p++ = std::uint8_t(bytes == 2 ? v[c] : std::min<std::uint16_t>(v[c], 255));
    }
  }
  return assemble(image.width, image.height, image.bits, 0, rows, level);
}

}  // namespace voxel::codec
