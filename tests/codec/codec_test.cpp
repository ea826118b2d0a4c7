// Each format decodes back to the rendered pixels: PNG exactly (libpng reads it, pngcheck accepts
// it), JPEG and WebP within a PSNR bound. The test view's colours vary every sample (a worst case
// for 4:2:0 chroma): measured at quality 85 JPEG 31.0 dB, WebP 32.0 dB (q30 27.8 / 28.6, q100
// 33.3 / 33.1); the tests ask 29 dB at 85 and that quality orders the error.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <functional>
#include <tuple>

#include "hills_view.hpp"
#include "temp_dir.hpp"
#include "test_terrain.hpp"
#include "voxel/codec/codec.hpp"
#include "voxel/core/atomic_file.hpp"
#include "voxel/core/error.hpp"
#include "voxel/render/png.hpp"

namespace voxel {
namespace {

// pngcheck is one of scripts/deps.sh's packages: a machine without it fails these tests (a skip
// inside the level loop would have passed every level after the first unchecked).
bool have_pngcheck() { return std::system("command -v pngcheck >/dev/null 2>&1") == 0; }

TEST(Png, DecodesToTheExactPixelsWithLibpngAndPassesPngcheck) {
  ASSERT_TRUE(have_pngcheck()) << "pngcheck is not installed (scripts/deps.sh installs it)";
  test::TempDir dir;
  Image view = test::hills_view(320, 180);
  for (int level : {0, 1, 6, 12}) {
    std::string path = dir / ("view" + std::to_string(level) + ".png");
    write_file_atomically(path, codec::encode_png(view, level));
    Image back = read_png_rgb(path);
    ASSERT_EQ(back.width, view.width);
    ASSERT_EQ(back.height, view.height);
    EXPECT_EQ(back.rgb, view.rgb) << "level " << level;
    EXPECT_EQ(std::system(("pngcheck -q " + path + " >/dev/null").c_str()), 0) << path;
  }
}

TEST(Png, SixteenBitGreyRoundTripsExactly) {
  test::TempDir dir;
  GreyImage g{.width = 37, .height = 11, .bits = 16};
  for (int i = 0; i < g.width * g.height; ++i) g.value.push_back(std::uint16_t(i * 977 % 65536));
  write_file_atomically(dir / "g.png", codec::encode_png(g));
  GreyImage back = read_png_grey(dir / "g.png");
  EXPECT_EQ(back.bits, 16);
  EXPECT_EQ(back.value, g.value);
  ASSERT_TRUE(have_pngcheck()) << "pngcheck is not installed (scripts/deps.sh installs it)";
  EXPECT_EQ(std::system(("pngcheck -q " + (dir / "g.png") + " >/dev/null").c_str()), 0);
}

// Deflate parts made at once and joined into the one zlib stream (level 1: ISA-L parts; others:
// zlib parts, the last by libdeflate): libpng reads the exact pixels, pngcheck accepts it, at every thread count and at
// the zlib levels; the size stays within a few percent of one stream's.
TEST(Png, PartsDeflatedAtOnceDecodeToTheExactPixels) {
  test::TempDir dir;
  const Image view = test::hills_view(1280, 720);  // 2.7 MB of scanlines: above the 1 MB threshold
  const std::size_t one_stream = codec::encode_png(view, 1, 1).size();
  ASSERT_TRUE(have_pngcheck()) << "pngcheck is not installed (scripts/deps.sh installs it)";
  for (int level : {1, 6, 9})
    for (int threads : {2, 3, 5}) {
      const std::string path = dir / ("parts" + std::to_string(level) + "_" + std::to_string(threads) + ".png");
      const auto bytes = codec::encode_png(view, level, threads);
      write_file_atomically(path, bytes);
      const Image back = read_png_rgb(path);
      EXPECT_EQ(back.rgb, view.rgb) << "level " << level << ", " << threads << " threads";
      if (level == 1) {
        EXPECT_LT(bytes.size(), one_stream * 1.15) << threads << " threads";
      }
      EXPECT_EQ(std::system(("pngcheck -q " + path + " >/dev/null").c_str()), 0) << path;
    }
  // 16-bit grey (depth images) in parts too.
  GreyImage g{.width = 1024, .height = 700, .bits = 16};
  for (int i = 0; i < g.width * g.height; ++i) g.value.push_back(std::uint16_t(i * 977 % 65536));
  write_file_atomically(dir / "g.png", codec::encode_png(g, 1, 2));
  EXPECT_EQ(read_png_grey(dir / "g.png").value, g.value);
}

// Level 1 is ISA-L's, whose parts but the last end in a full flush; rows that do not compress
// (noise) it writes as stored blocks, final only in the last part. Both decode to the exact
// pixels, in one part and in several.
TEST(Png, LevelOneDecodesExactlyAlsoWhereRowsDoNotCompress) {
  test::TempDir dir;
  const Image view = test::hills_view(1280, 720);
  Image noise = view;
  std::uint32_t x = 20261217;
  for (std::uint8_t& v : noise.rgb) {
    x = x * 1664525u + 1013904223u;
    v = std::uint8_t(x >> 24);
  }
  ASSERT_TRUE(have_pngcheck()) << "pngcheck is not installed (scripts/deps.sh installs it)";
  for (const Image* image : {&view, static_cast<const Image*>(&noise)})
    for (int threads : {1, 2, 3}) {
      const bool is_view = image == &view;
      const std::string path = dir / ("l1_" + std::to_string(is_view) + "_" + std::to_string(threads) + ".png");
      const auto bytes = codec::encode_png(*image, 1, threads);
      write_file_atomically(path, bytes);
      EXPECT_EQ(read_png_rgb(path).rgb, image->rgb) << threads << " threads";
      EXPECT_EQ(std::system(("pngcheck -q " + path + " >/dev/null").c_str()), 0) << path;
      if (is_view) {
        EXPECT_LT(bytes.size(), image->rgb.size() * 2 / 3) << "a rendered view compresses";  // (measured 0.47)
      } else {
        EXPECT_GT(bytes.size(), image->rgb.size()) << "noise is stored";
      }
    }
}

// Dataset tiles' encoder (one filter per image, chosen from a sample of rows): images made so that
// each filter wins (a row ramp: sub; a column ramp: up; a smooth surface: average or paeth; noise:
// none) decode exactly at 8-bit RGB and 8- and 16-bit grey, at edge sizes (1 pixel wide, 1 row),
// and pass pngcheck; on smooth terrain the filter makes the file smaller than "none".
TEST(Png, OneFilterPerImageDecodesExactlyAndPassesPngcheck) {
  ASSERT_TRUE(have_pngcheck()) << "pngcheck is not installed (scripts/deps.sh installs it)";
  test::TempDir dir;
  std::uint32_t seed = 27;
  auto noise = [&] {
    seed = seed * 1664525u + 1013904223u;
    return seed >> 16;
  };
  using Surface = std::function<int(int, int)>;
  const std::vector<std::pair<const char*, Surface>> surfaces = {
      {"row_ramp", [](int c, int) { return c * 37; }},
      {"column_ramp", [](int, int r) { return r * 53; }},
      {"smooth", [](int c, int r) { return int(20000 + 9000 * std::sin(c * 0.05) * std::cos(r * 0.04)); }},
      {"noise", [&](int, int) { return int(noise()); }},
  };
  int checked = 0;
  for (const auto& [name, z] : surfaces)
    for (auto [w, h] : {std::pair{256, 256}, std::pair{1, 40}, std::pair{40, 1}, std::pair{3, 3}}) {
      GreyImage g16{.width = w, .height = h, .bits = 16}, g8{.width = w, .height = h, .bits = 8};
      Image rgb(w, h);
      for (int r = 0; r < h; ++r)
        for (int c = 0; c < w; ++c) {
          const int v = z(c, r);
          g16.value.push_back(std::uint16_t(v));
          g8.value.push_back(std::uint16_t(v & 255));
          std::uint8_t* p = rgb.pixel(c, r);
          p[0] = std::uint8_t(v), p[1] = std::uint8_t(v >> 3), p[2] = std::uint8_t(255 - (v >> 5));
        }
      const std::string base = dir / (std::string(name) + "_" + std::to_string(w) + "x" + std::to_string(h));
      write_file_atomically(base + "_16.png", codec::encode_png_filtered(g16));
      write_file_atomically(base + "_8.png", codec::encode_png_filtered(g8));
      write_file_atomically(base + "_rgb.png", codec::encode_png_filtered(rgb));
      EXPECT_EQ(read_png_grey(base + "_16.png").value, g16.value) << base;
      EXPECT_EQ(read_png_grey(base + "_8.png").value, g8.value) << base;
      EXPECT_EQ(read_png_rgb(base + "_rgb.png").rgb, rgb.rgb) << base;
      for (const char* suffix : {"_16.png", "_8.png", "_rgb.png"})
        EXPECT_EQ(std::system(("pngcheck -q " + base + suffix + " >/dev/null").c_str()), 0) << base << suffix;
      ++checked;
    }
  EXPECT_EQ(checked, 16);
  // A real terrain's heights: filtered against unfiltered, the same deflate (level 1).
  auto terrain = test::hills_terrain(256);
  const auto tile = terrain->tile(0, 0, 0);
  GreyImage heights{.width = tile->w, .height = tile->h, .bits = 16};
  heights.value.assign(tile->code.begin(), tile->code.end());
  EXPECT_LT(codec::encode_png_filtered(heights).size(), codec::encode_png(heights).size() * 0.9);
}

// Fills `bytes` of the stack below the caller with the 16-bit `value`: what an encoder's locals
// would read if it left a field unset.
[[gnu::noinline]] void fill_stack(std::uint16_t value, std::size_t bytes = std::size_t(1) << 19) {
  std::vector<std::uint16_t> pattern(bytes / 2, value);
  auto* junk = static_cast<std::uint8_t*>(__builtin_alloca(bytes));
  std::memcpy(junk, pattern.data(), bytes);
  asm volatile("" : : "r"(junk) : "memory");  // the stores are kept
}

// The same image encodes to the same bytes whatever the stack held before. ISA-L's
// isal_deflate_stateless_init leaves isal_zstream::hist_bits unset: garbage from 1 to 14 there
// caps back-references at 2^hist_bits bytes (a 256 x 256 8-bit tile: 3141 bytes with 0, 3964 with
// 8, 28 384 with 1), and two ingests wrote different (valid) tiles.
// Every encoder that dataset tiles and views use, 8- and 16-bit grey and RGB, one and two threads.
TEST(Png, TheSameImageEncodesToTheSameBytesWhateverTheStackHeld) {
  auto terrain = test::hills_terrain(512);
  const auto tile = terrain->tile(0, 0, 0);
  GreyImage g16{.width = tile->w, .height = tile->h, .bits = 16}, g8{.width = tile->w, .height = tile->h, .bits = 8};
  g16.value.assign(tile->code.begin(), tile->code.end());
  for (std::uint16_t v : g16.value) g8.value.push_back(std::uint16_t(v >> 8));
  const Image view = test::hills_view(1280, 720);  // over 1 MiB of rows: in parts on two threads
  using Encode = std::function<std::vector<std::uint8_t>()>;
  const std::vector<std::pair<std::string, Encode>> encoders = {
      {"filtered 16-bit", [&] { return codec::encode_png_filtered(g16); }},
      {"filtered 8-bit", [&] { return codec::encode_png_filtered(g8); }},
      {"fast 8-bit", [&] { return codec::encode_png(g8); }},
      {"fast rgb, 1 thread", [&] { return codec::encode_png(view, 1, 1); }},
      {"fast rgb, 2 threads", [&] { return codec::encode_png(view, 1, 2); }},
      {"filtered rgb, 2 threads", [&] { return codec::encode_png_filtered(view, 1, 2); }},
  };
  for (const auto& [name, encode] : encoders) {
    fill_stack(0);
    const auto zeros = encode();
    for (std::uint16_t junk : {8, 3, 12, 1}) {
      fill_stack(junk);
      EXPECT_EQ(encode(), zeros) << name << " after a stack of " << junk << "s";
    }
  }
}

TEST(Png, CorruptingOneByteIsCaughtByTheCrc) {
  test::TempDir dir;
  auto bytes = codec::encode_png(test::hills_view(64, 32));
  bytes[bytes.size() / 2] ^= 0x55;  // inside IDAT
  write_file_atomically(dir / "bad.png", bytes);
  EXPECT_THROW(read_png_rgb(dir / "bad.png"), Error);
}

// The header's bounds for a lossy format: the test view at quality 85 decodes within 29 dB, and
// quality orders the error (30 < 85 < 100). `magic`: the bytes every encoding starts with.
void expect_psnr_bound_and_order(const char* format, const std::string& magic,
                                 std::vector<std::uint8_t> (*encode)(const Image&, int),
                                 Image (*decode)(const std::uint8_t*, std::size_t)) {
  const Image view = test::hills_view(320, 180);
  auto at = [&](int q) {
    const auto bytes = encode(view, q);
    EXPECT_EQ(std::string(bytes.begin(), bytes.begin() + std::ptrdiff_t(magic.size())), magic) << format;
    return codec::psnr(view, decode(bytes.data(), bytes.size()));
  };
  const double p85 = at(85), p30 = at(30), p100 = at(100);
  std::printf("%s PSNR q30 %.1f q85 %.1f q100 %.1f dB\n", format, p30, p85, p100);
  EXPECT_GE(p85, 29.0) << format;
  EXPECT_GT(p100, p85) << format;
  EXPECT_GT(p85, p30) << format;
}

TEST(Jpeg, DecodesWithinThePsnrBoundAndQualityOrdersIt) {
  expect_psnr_bound_and_order(
      "JPEG", "\xFF\xD8", [](const Image& v, int q) { return codec::encode_jpeg(v, q); }, codec::decode_jpeg);
}

// Counts JPEG markers FF xx in the entropy-coded data too (stuffed FF 00 bytes are not markers).
int count_markers(const std::vector<std::uint8_t>& j, int lo, int hi) {
  int n = 0;
  for (std::size_t i = 0; i + 1 < j.size(); ++i)
    if (j[i] == 0xFF && j[i + 1] >= lo && j[i + 1] <= hi) ++n;
  return n;
}

TEST(Jpeg, StripsEncodedAtOnceDecodeToExactlyTheOneStripPixels) {
  // Heights that are and are not whole MCU rows, widths that are and are not whole MCUs, and more
  // strips than eight (the restart markers RST0..RST7 cycle).
  for (auto [w, h, threads] : {std::tuple{1280, 720, 2}, std::tuple{1000, 333, 3}, std::tuple{720, 1283, 11}}) {
    Image view = test::hills_view(w, h);
    auto one = codec::encode_jpeg(view, 85, 1);
    auto strips = codec::encode_jpeg(view, 85, threads);
    Image a = codec::decode_jpeg(one.data(), one.size()), b = codec::decode_jpeg(strips.data(), strips.size());
    ASSERT_EQ(b.width, w);
    ASSERT_EQ(b.height, h);
    EXPECT_EQ(a.rgb, b.rgb) << w << "x" << h << " in " << threads << " strips";
    EXPECT_EQ(count_markers(one, 0xDD, 0xDD), 0);     // no restart interval in one strip
    EXPECT_EQ(count_markers(strips, 0xDD, 0xDD), 1);  // DRI
    const int mcu_rows = (h + 15) / 16, rows = (mcu_rows + threads - 1) / threads;
    EXPECT_EQ(count_markers(strips, 0xD0, 0xD7), (mcu_rows + rows - 1) / rows - 1) << w << "x" << h;
    EXPECT_NEAR(double(strips.size()), double(one.size()), 0.01 * double(one.size()));
  }
}

TEST(Jpeg, StripsDecodeWithFfmpegsOwnDecoderToo) {
  // Another decoder than libjpeg-turbo's: FFmpeg's MJPEG decoder must follow the restart markers
  // through every strip (a wrong join decodes to noise from the first restart on).
  ASSERT_EQ(std::system("command -v ffmpeg >/dev/null 2>&1"), 0)
      << "ffmpeg is not installed (scripts/deps.sh installs it)";
  test::TempDir dir;
  Image view = test::hills_view(1280, 720);
  write_file_atomically(dir / "strips.jpg", codec::encode_jpeg(view, 85, 4));
  const std::string raw = dir / "strips.rgb";
  ASSERT_EQ(std::system(("ffmpeg -v error -i " + (dir / "strips.jpg") + " -f rawvideo -pix_fmt rgb24 " + raw).c_str()),
            0);
  std::ifstream f(raw, std::ios::binary);
  Image back(view.width, view.height);
  f.read(reinterpret_cast<char*>(back.rgb.data()), std::streamsize(back.rgb.size()));
  ASSERT_EQ(f.gcount(), std::streamsize(back.rgb.size()));
  EXPECT_EQ(f.peek(), EOF);  // one frame of exactly this size
  const double db = codec::psnr(view, back);
  std::printf("JPEG in 4 strips, decoded by FFmpeg: %.1f dB\n", db);
  EXPECT_GE(db, 29.0);
}

TEST(Jpeg, SmallImagesAreOneStripWhateverTheThreads) {
  Image view = test::hills_view(200, 100);  // 20 K pixels: a thread would cost more than it saves
  EXPECT_EQ(codec::encode_jpeg(view, 85, 8), codec::encode_jpeg(view, 85, 1));
  EXPECT_THROW(codec::encode_jpeg(view, 0, 2), Error);
}

TEST(Webp, DecodesWithinThePsnrBoundAndQualityOrdersIt) {
  expect_psnr_bound_and_order("WebP", "RIFF", codec::encode_webp, codec::decode_webp);
}

TEST(Formats, NamesExtensionsAndAcceptNegotiation) {
  using codec::ImageFormat;
  EXPECT_EQ(codec::format_from_path("a/b/View.JPG"), ImageFormat::jpeg);
  EXPECT_EQ(codec::format_from_path("x.webp"), ImageFormat::webp);
  EXPECT_EQ(codec::format_from_path("x.png"), ImageFormat::png);
  EXPECT_FALSE(codec::format_from_path("x.tif"));
  EXPECT_FALSE(codec::format_from_path("noext"));
  EXPECT_EQ(codec::format_from_accept("image/webp,image/apng,*/*;q=0.8"), ImageFormat::webp);
  EXPECT_EQ(codec::format_from_accept("image/png;q=0.5, image/jpeg"), ImageFormat::jpeg);
  EXPECT_FALSE(codec::format_from_accept("*/*"));
  EXPECT_FALSE(codec::format_from_accept("text/html"));
  EXPECT_THROW(codec::encode(test::hills_view(8, 8), ImageFormat::jpeg, {0, 1}), Error);
}

}  // namespace
}  // namespace voxel
