// PNG writing without libpng: signature, IHDR, one IDAT holding a zlib stream, IEND; CRCs by
// libdeflate_crc32. Views use filter 0 (none) on every row: on them the other filters cost more
// time than they save. Dataset tiles (smooth heights, shaded colours) use one filter for the whole
// image, the one png_filter.hpp's choose_filter() estimates smallest.
//
// The zlib stream: at level 1 (the server's default), ISA-L's igzip (isal_deflate_stateless) in
// parts of whole rows made at once and joined (as parallel encoders such as pigz do): every part
// but the last ends in a full flush (byte-aligned, not final), back-references never cross a part,
// the Adler-32 covers all the rows. On a rendered 1280x720 view's 2.8 MB of rows, one stream: ISA-L
// level 1 1.6 ms and 192 KB, zlib level 1 7.4 ms and 203 KB, libdeflate level 1 9.1 ms and 171 KB.
// Other levels: one libdeflate call, or with threads, the parts by zlib ending in a sync flush and
// the last by libdeflate (which always ends its stream with a final block, so it can only come last).
#include <isa-l/igzip_lib.h>
#include <libdeflate.h>
#include <zlib.h>

#include <cstring>
#include <memory>

#include "png_filter.hpp"
#include "voxel/codec/codec.hpp"
#include "voxel/core/block_pool.hpp"
#include "voxel/core/error.hpp"
#include "voxel/core/image.hpp"
#include "voxel/core/thread_pool.hpp"

namespace voxel::codec {

namespace {

// The encoder's working buffers: left unzeroed (each is written before it is read) and, when large,
// blocks of the process's pool (voxel/core/block_pool.hpp), huge pages kept when freed: made per
// image, they are the blocks the previous image freed, whichever thread encodes, so that neither a
// fresh process nor a request on a thread that has not encoded yet pays a page fault per 4 KiB.
using Buffer = std::vector<std::uint8_t, UninitializedAllocator<std::uint8_t>>;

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

struct ZStream {
  z_stream z{};
  int level = -1;
  ~ZStream() {
    if (level >= 0) deflateEnd(&z);
  }
};

// Rows [begin, end) of the scanlines as raw deflate blocks ending in a sync flush (not final).
void deflate_part_zlib(const std::uint8_t* begin, std::size_t n, int level, Buffer& out) {
  thread_local ZStream s;  // one per thread: initialising one costs its 256 KB of tables
  if (s.level != level) {
    if (s.level >= 0) deflateEnd(&s.z);
    s.z = z_stream{};
    s.level = -1;
    if (deflateInit2(&s.z, level, Z_DEFLATED, -15, 8, Z_DEFAULT_STRATEGY) != Z_OK)
      throw Error("png", "cannot initialise zlib at level " + std::to_string(level));
    s.level = level;
  } else {
    deflateReset(&s.z);
  }
  out.resize(deflateBound(&s.z, n) + 16);  // + the sync flush's empty stored block
  s.z.next_in = const_cast<Bytef*>(begin);
  s.z.avail_in = uInt(n);
  s.z.next_out = out.data();
  s.z.avail_out = uInt(out.size());
  if (deflate(&s.z, Z_SYNC_FLUSH) != Z_OK || s.z.avail_in != 0) throw Error("png", "zlib could not compress a part");
  out.resize(out.size() - s.z.avail_out);
}

// The last part: raw deflate ending in a final block.
void deflate_part_last(const std::uint8_t* begin, std::size_t n, int level, Buffer& out) {
  libdeflate_compressor* c = compressor(level);
  out.resize(libdeflate_deflate_compress_bound(c, n));
  const std::size_t zn = libdeflate_deflate_compress(c, begin, n, out.data(), out.size());
  if (zn == 0) throw Error("png", "libdeflate could not compress the image");
  out.resize(zn);
}

// Level 1: rows [begin, begin + n) as raw deflate by ISA-L, ending in a final block when `last`,
// else in a full flush (byte-aligned, not final).
void deflate_part_isal(const std::uint8_t* begin, std::size_t n, bool last, Buffer& out) {
  // ISA-L's working tables (it initialises them each call): an unzeroed pool block (see Buffer).
  const std::shared_ptr<std::uint8_t[]> level_buf = make_block_array<std::uint8_t>(ISAL_DEF_LVL1_DEFAULT);
  // Its required part (the tables and the match hash, ISAL_DEF_LVL1_REQ; the rest is token output,
  // written before it is read) zeroed, and the stream zeroed before its init: a pool block holds
  // the last call's hash, and equal rows must give equal bytes whatever the block or stack held
  // (IngestDeterminism, Partition: one height tile's bytes differed between two runs under ASan).
  std::memset(level_buf.get(), 0, ISAL_DEF_LVL1_REQ);
  isal_zstream s{};
  isal_deflate_stateless_init(&s);
  // isal_deflate_stateless_init (ISA-L 2.30) leaves hist_bits unset, and a nonzero one caps the
  // match distance at 2^hist_bits: the stack's garbage there changed the streams (valid, but a
  // smaller window compresses worse) from one run to the next. 0 is the full window. (valgrind
  // memcheck finds no other field read unset.)
  s.hist_bits = 0;
  s.level = 1;
  s.level_buf = level_buf.get();
  s.level_buf_size = ISAL_DEF_LVL1_DEFAULT;
  s.gzip_flag = IGZIP_DEFLATE;
  s.end_of_stream = last ? 1 : 0;
  s.flush = last ? NO_FLUSH : FULL_FLUSH;
  // Room for stored blocks (5 bytes each 65535), which ISA-L writes where the rows do not compress.
  out.resize(n + n / 1024 + 64);
  s.next_in = const_cast<std::uint8_t*>(begin);
  s.avail_in = std::uint32_t(n);
  s.next_out = out.data();
  s.avail_out = std::uint32_t(out.size());
  const int rc = isal_deflate_stateless(&s);
  if (rc != COMP_OK || s.avail_in != 0)
    throw Error("png", "ISA-L could not compress a part (" + std::to_string(rc) + ")");
  out.resize(s.total_out);
}

// choose_filter() looks at every 8th row: a tenth of the time of one filter pass over the image.
constexpr int kFilterSampleStep = 8;

// Below this many bytes of scanlines one stream on one core is as fast.
constexpr std::size_t kParallelBytes = std::size_t(1) << 20;

// The zlib stream of `rows` (filtered scanlines of `row_bytes` each) in parts on `parts` threads.
void zlib_stream_in_parts(const Buffer& rows, std::size_t row_bytes, int level, int parts, Buffer& z) {
  const std::size_t h = rows.size() / row_bytes;
  // Equal parts of whole rows. zlib is slower than libdeflate on the same bytes, but a view's top
  // rows (sky) compress fastest: on a rendered 1280x720 view equal parts finished together best
  // (2.7 ms against 3.9 for one stream; giving the last part 1.7x the rows, 3.1 ms).
  std::vector<std::size_t> first_row(parts + 1, h);
  for (int p = 0; p < parts; ++p) first_row[p] = h * std::size_t(p) / std::size_t(parts);
  std::vector<Buffer> part_bytes(parts);
  parallel_for(parts, parts, [&](int p) {
    const std::uint8_t* begin = rows.data() + first_row[p] * row_bytes;
    const std::size_t n = (first_row[p + 1] - first_row[p]) * row_bytes;
    const bool last = p + 1 == parts;
    if (level == 1)
      deflate_part_isal(begin, n, last, part_bytes[p]);
    else if (!last)
      deflate_part_zlib(begin, n, level, part_bytes[p]);
    else
      deflate_part_last(begin, n, level, part_bytes[p]);
  });
  std::size_t size = 2 + 4;
  for (const auto& b : part_bytes) size += b.size();
  z.resize(size);
  z[0] = 0x78;  // CMF: deflate, 32 KB window
  z[1] = 0x01;  // FLG: fastest, no dictionary ((0x78 << 8 | 0x01) % 31 == 0)
  std::size_t at = 2;
  for (const auto& b : part_bytes) {
    std::memcpy(z.data() + at, b.data(), b.size());
    at += b.size();
  }
  const std::uint32_t adler = libdeflate_adler32(1, rows.data(), rows.size());
  for (int shift = 24; shift >= 0; shift -= 8) z[at++] = std::uint8_t(adler >> shift);
}

// `rows` holds the filtered scanlines (filter byte + row bytes, `row_bytes` in all).
std::vector<std::uint8_t> assemble(int w, int h, int bit_depth, int color_type, const Buffer& rows,
                                   std::size_t row_bytes, int level, int threads) {
  if (level < 0 || level > 12) throw Error("png_level", std::to_string(level) + " is outside [0, 12]");
  if (threads <= 0) threads = usable_cpus();
  const int parts = rows.size() >= kParallelBytes && level >= 1 && level <= 9 ? std::min(threads, h) : 1;
  // (Level 1 always in parts, one part with one thread: ISA-L writes raw deflate, the zlib header
  // and Adler-32 are the parts' join.)
  Buffer z;
  std::size_t zn = 0;
  if (parts > 1 || level == 1) {
    zlib_stream_in_parts(rows, row_bytes, level, parts, z);
    zn = z.size();
  } else {
    libdeflate_compressor* c = compressor(level);
    z.resize(libdeflate_zlib_compress_bound(c, rows.size()));
    zn = libdeflate_zlib_compress(c, rows.data(), rows.size(), z.data(), z.size());
    if (zn == 0) throw Error("png", "libdeflate could not compress the image");
  }
  static const std::uint8_t sig[8] = {137, 80, 78, 71, 13, 10, 26, 10};
  std::vector<std::uint8_t> out(sig, sig + 8);
  out.reserve(zn + 64);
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

namespace {

// Rows of n bytes each (the image's samples as PNG orders them) as scanlines: "none" on every row,
// or with `choose`, the one filter of choose_filter() on every row.
void scanlines(const std::uint8_t* raw, std::size_t n, int h, int bpp, bool choose, Buffer& rows) {
  rows.resize((n + 1) * std::size_t(h));
  const PngFilter f = choose ? choose_filter(raw, n, h, bpp, kFilterSampleStep) : PngFilter::none;
  for (int r = 0; r < h; ++r) {
    std::uint8_t* out = &rows[std::size_t(r) * (n + 1)];
    const std::uint8_t* cur = raw + std::size_t(r) * n;
    out[0] = std::uint8_t(f);
    if (f == PngFilter::none)
      std::memcpy(out + 1, cur, n);
    else
      filter_row(f, cur, r > 0 ? cur - n : nullptr, n, bpp, out + 1);
  }
}

std::vector<std::uint8_t> encode_rgb(const Image& image, int level, int threads, bool choose) {
  const std::size_t stride = std::size_t(image.width) * 3;
  if (image.width < 1 || image.height < 1 || image.rgb.size() != stride * image.height)
    throw Error("png", "image has no pixels or a wrong buffer size");
  Buffer rows;
  scanlines(image.rgb.data(), stride, image.height, 3, choose, rows);
  return assemble(image.width, image.height, 8, 2, rows, stride + 1, level, threads);
}

std::vector<std::uint8_t> encode_grey(const GreyImage& image, int level, int threads, bool choose) {
  if (image.bits != 8 && image.bits != 16) throw Error("png", "grey image bits must be 8 or 16");
  if (image.width < 1 || image.height < 1 || image.value.size() != std::size_t(image.width) * image.height)
    throw Error("png", "image has no pixels or a wrong buffer size");
  const int bytes = image.bits / 8;
  const std::size_t stride = std::size_t(image.width) * bytes;
  Buffer raw;
  raw.resize(stride * image.height);
  std::uint8_t* p = raw.data();
  for (const std::uint16_t v : image.value) {
    if (bytes == 2) *p++ = std::uint8_t(v >> 8);  // PNG samples are big-endian
    *p++ = std::uint8_t(bytes == 2 ? v : std::min<std::uint16_t>(v, 255));
  }
  Buffer rows;
  scanlines(raw.data(), stride, image.height, bytes, choose, rows);
  return assemble(image.width, image.height, image.bits, 0, rows, stride + 1, level, threads);
}

}  // namespace

std::vector<std::uint8_t> encode_png(const Image& image, int level, int threads) {
  return encode_rgb(image, level, threads, false);
}
std::vector<std::uint8_t> encode_png(const GreyImage& image, int level, int threads) {
  return encode_grey(image, level, threads, false);
}
std::vector<std::uint8_t> encode_png_filtered(const Image& image, int level, int threads) {
  return encode_rgb(image, level, threads, true);
}
std::vector<std::uint8_t> encode_png_filtered(const GreyImage& image, int level, int threads) {
  return encode_grey(image, level, threads, true);
}

}  // namespace voxel::codec
