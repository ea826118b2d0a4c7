// JPEG through TurboJPEG: 4:2:0, fast integer DCT (the quality loss is far below the 4:2:0 one).
//
// In parallel: the image is cut into horizontal strips of whole MCU rows (16 rows at 4:2:0), each
// strip is compressed on its own, and the strips' entropy-coded data are joined into one baseline
// JPEG with restart markers between them (a DRI segment sets the restart interval to one strip's
// MCUs). This is exactly the file a single encoder writes with that restart interval: a restart
// resets the DC predictors, as a fresh encoder starts, and every strip uses the same quantisation
// and standard Huffman tables (checked: the strips' headers must agree).
#include <turbojpeg.h>

#include <atomic>
#include <cstring>
#include <memory>

#include "voxel/codec/codec.hpp"
#include "voxel/core/error.hpp"
#include "voxel/core/thread_pool.hpp"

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

constexpr int kMcuRows = 16;  // 4:2:0: an MCU is 16 x 16 pixels

struct BufferDeleter {
  void operator()(unsigned char* p) const { tjFree(p); }
};

// Rows [y0, y0 + rows) of the image as a complete JPEG. The output buffer is kept per thread at
// the worst-case size (TJFLAG_NOREALLOC): a fresh one per image costs its page faults every time.
std::vector<std::uint8_t> compress_rows(const Image& image, int y0, int rows, int quality) {
  tjhandle h = compressor();
  thread_local std::unique_ptr<unsigned char, BufferDeleter> buf;
  thread_local unsigned long capacity = 0;
  const unsigned long need = tjBufSize(image.width, rows, TJSAMP_420);
  if (need == (unsigned long)-1) throw Error("jpeg", "image too large for TurboJPEG");
  if (need > capacity) {
    buf.reset(tjAlloc(int(need)));
    capacity = buf ? need : 0;
    if (!buf) throw Error("jpeg", "cannot allocate " + std::to_string(need) + " bytes for the JPEG");
  }
  unsigned char* out = buf.get();
  unsigned long size = capacity;
  const unsigned char* src = image.rgb.data() + std::size_t(y0) * image.width * 3;
  if (tjCompress2(h, src, image.width, 0, rows, TJPF_RGB, &out, &size, TJSAMP_420, quality,
                  TJFLAG_FASTDCT | TJFLAG_NOREALLOC) != 0)
    throw Error("jpeg", std::string("encoding failed: ") + tjGetErrorStr2(h));
  return std::vector<std::uint8_t>(out, out + size);
}

// Where a strip's segments are: the frame header (SOF0, whose height the join rewrites), the scan
// header (SOS) and its entropy-coded data (up to the EOI marker, the file's last two bytes).
struct Layout {
  std::size_t sof = 0, sos = 0, data = 0, end = 0;
};

Layout layout_of(const std::vector<std::uint8_t>& j) {
  Layout l;
  std::size_t p = 2;  // after SOI
  while (p + 4 <= j.size() && j[p] == 0xFF) {
    const int marker = j[p + 1];
    const std::size_t len = std::size_t(j[p + 2]) << 8 | j[p + 3];
    if (marker == 0xC0) l.sof = p;
    if (marker == 0xDA) {
      l.sos = p;
      l.data = p + 2 + len;
      break;
    }
    p += 2 + len;
  }
  if (l.sof == 0 || l.sos == 0 || l.data > j.size() - 2 || j[j.size() - 2] != 0xFF || j.back() != 0xD9)
    throw Error("jpeg", "TurboJPEG wrote a strip the joiner cannot read (no baseline frame and one scan)");
  l.end = j.size() - 2;
  return l;
}

// The strips as one JPEG of `height` rows with restart interval `interval` MCUs.
std::vector<std::uint8_t> join(const std::vector<std::vector<std::uint8_t>>& strips, int height, int interval) {
  const std::vector<std::uint8_t>& first = strips[0];
  const Layout l0 = layout_of(first);
  std::size_t total = first.size() + 6;
  for (const auto& s : strips) total += s.size();
  std::vector<std::uint8_t> out;
  out.reserve(total);
  out.insert(out.end(), first.begin(), first.begin() + std::ptrdiff_t(l0.sos));
  out[l0.sof + 5] = std::uint8_t(height >> 8);  // SOF0: FF C0, length (2), precision (1), height (2)
  out[l0.sof + 6] = std::uint8_t(height);
  const std::uint8_t dri[6] = {0xFF, 0xDD, 0, 4, std::uint8_t(interval >> 8), std::uint8_t(interval)};
  out.insert(out.end(), dri, dri + 6);
  out.insert(out.end(), first.begin() + std::ptrdiff_t(l0.sos), first.begin() + std::ptrdiff_t(l0.end));
  for (std::size_t i = 1; i < strips.size(); ++i) {
    const std::vector<std::uint8_t>& s = strips[i];
    const Layout l = layout_of(s);
    // Same tables and scan as the first strip: everything before the data but the frame height.
    const bool same = l.sos == l0.sos && l.data == l0.data && std::memcmp(s.data(), first.data(), l.sof + 5) == 0 &&
                      std::memcmp(s.data() + l.sof + 7, first.data() + l0.sof + 7, l.data - l.sof - 7) == 0;
    if (!same) throw Error("jpeg", "strip " + std::to_string(i) + " was written with other tables than the first");
    out.push_back(0xFF);
    out.push_back(std::uint8_t(0xD0 + (i - 1) % 8));  // RST0..RST7 in turn
    out.insert(out.end(), s.begin() + std::ptrdiff_t(l.data), s.begin() + std::ptrdiff_t(l.end));
  }
  out.push_back(0xFF);
  out.push_back(0xD9);
  return out;
}
}  // namespace

std::vector<std::uint8_t> encode_jpeg(const Image& image, int quality, int threads) {
  if (quality < 1 || quality > 100) throw Error("quality", std::to_string(quality) + " is outside [1, 100]");
  if (image.width < 1 || image.height < 1 || image.rgb.size() != std::size_t(image.width) * image.height * 3)
    throw Error("jpeg", "image has no pixels or a wrong buffer size");
  if (threads <= 0) threads = usable_cpus();
  // A strip is worth a thread from about 64 K pixels on (one strip costs ~0.2 ms there).
  const int mcu_rows = (image.height + kMcuRows - 1) / kMcuRows;
  const int mcus_per_row = (image.width + kMcuRows - 1) / kMcuRows;
  int strips = std::min({threads, mcu_rows, int(std::int64_t(image.width) * image.height / 65536)});
  int rows_per_strip = strips > 1 ? (mcu_rows + strips - 1) / strips : mcu_rows;
  // The restart interval is a 16-bit count of MCUs.
  if (std::int64_t(rows_per_strip) * mcus_per_row > 65535) rows_per_strip = std::max(1, 65535 / mcus_per_row);
  strips = (mcu_rows + rows_per_strip - 1) / rows_per_strip;
  if (strips <= 1) return compress_rows(image, 0, image.height, quality);

  std::vector<std::vector<std::uint8_t>> parts(static_cast<std::size_t>(strips));
  parallel_for(strips, threads, [&](int i) {
    const int y0 = i * rows_per_strip * kMcuRows;
    parts[std::size_t(i)] = compress_rows(image, y0, std::min(image.height - y0, rows_per_strip * kMcuRows), quality);
  });
  return join(parts, image.height, rows_per_strip * mcus_per_row);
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
