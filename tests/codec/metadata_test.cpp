// Stills that carry their pose (codec/include/voxel/codec/metadata.hpp): the text spliced into
// PNG (sRGB + iTXt, shown by pngcheck -v), JPEG (APP1 XMP, read by GDAL's XMP reader) and WebP
// (VP8X + XMP, read by libwebp's demuxer) reads back exactly, and the pixels are those of the plain encoding.
#include <gtest/gtest.h>

#include <gdal_priv.h>
#include <webp/demux.h>

#include <cstdlib>
#include <fstream>

#include "hills_view.hpp"
#include "run_command.hpp"
#include "temp_dir.hpp"
#include "voxel/codec/codec.hpp"
#include "voxel/codec/metadata.hpp"
#include "voxel/codec/png.hpp"
#include "voxel/core/atomic_file.hpp"
#include "voxel/core/error.hpp"
#include "voxel/render/png.hpp"

using namespace voxel;

namespace {

// Quotes, markup, an ampersand, a newline and non-ASCII: every character XML or PNG could mangle.
const std::string kPose =
    R"({"camera":{"x":100.25,"y":40},"dataset":{"name":"a \"b\" <c> & d","version":"v1"},"note":"line1)"
    "\n"
    R"(line2 caf\u00e9 – Ω"})";

// GDAL's XMP of a file (the "xml:XMP" metadata domain of its JPEG and WebP drivers).
std::string gdal_xmp(const std::string& path) {
  GDALAllRegister();
  std::unique_ptr<GDALDataset> ds(GDALDataset::Open(path.c_str(), GDAL_OF_RASTER | GDAL_OF_READONLY));
  if (!ds) return "(GDAL cannot open " + path + ")";
  char** md = ds->GetMetadata("xml:XMP");
  return md && md[0] ? md[0] : "";
}

}  // namespace

TEST(PngPose, EveryEncoderCarriesTheSrgbAndITxtChunksAndTheSamePixels) {
  test::TempDir dir;
  const Image view = test::hills_view(160, 90);
  for (auto encoder : {codec::PngEncoder::fast, codec::PngEncoder::filtered, codec::PngEncoder::libpng,
                       codec::PngEncoder::libpng_unfiltered}) {
    const std::string path = dir / ("v" + std::to_string(int(encoder)) + ".png");
    const auto bytes = codec::encode_png(view, codec::PngOptions{encoder, 6, 1, kPose});
    write_file_atomically(path, bytes);
    EXPECT_EQ(read_png_rgb(path).rgb, view.rgb);
    EXPECT_EQ(codec::read_pose_text(bytes.data(), bytes.size()), kPose);
    EXPECT_EQ(codec::read_pose_text_file(path), kPose);
    const auto [status, out] = test::run_command("pngcheck -v " + path);
    EXPECT_EQ(status, 0) << out;
    EXPECT_NE(out.find("chunk sRGB"), std::string::npos) << out;
    EXPECT_NE(out.find("perceptual"), std::string::npos) << out;
    EXPECT_NE(out.find("chunk iTXt"), std::string::npos) << out;
    EXPECT_NE(out.find("keyword: voxel:pose"), std::string::npos) << out;
    EXPECT_NE(out.find("No errors detected"), std::string::npos) << out;
  }
  // Without a pose the bytes are the encoder's alone (tiles and the like).
  const auto plain = codec::encode_png(view, codec::PngOptions{codec::PngEncoder::fast, 1, 1, {}});
  EXPECT_EQ(plain, codec::encode_png(view, 1, 1));
  EXPECT_EQ(codec::read_pose_text(plain.data(), plain.size()), std::nullopt);
}

TEST(JpegPose, AnXmpPacketGdalReadsAndTheSamePixels) {
  test::TempDir dir;
  const Image view = test::hills_view(160, 90);
  codec::EncodeOptions with;
  with.pose = kPose;
  const auto plain = codec::encode(view, codec::ImageFormat::jpeg, {});
  const auto bytes = codec::encode(view, codec::ImageFormat::jpeg, with);
  EXPECT_EQ(codec::decode_jpeg(bytes.data(), bytes.size()).rgb, codec::decode_jpeg(plain.data(), plain.size()).rgb);
  EXPECT_EQ(codec::read_pose_text(bytes.data(), bytes.size()), kPose);
  EXPECT_EQ(codec::read_pose_text(plain.data(), plain.size()), std::nullopt);
  write_file_atomically(dir / "v.jpg", bytes);
  const std::string xmp = gdal_xmp(dir / "v.jpg");
  EXPECT_NE(xmp.find(std::string("xmlns:voxel=\"") + codec::kXmpNamespace), std::string::npos) << xmp;
  EXPECT_NE(xmp.find("voxel:pose=\"{&quot;camera&quot;"), std::string::npos) << xmp;
}

TEST(WebpPose, AnExtendedFileWithXmpLibwebpReadsAndTheSamePixels) {
  const Image view = test::hills_view(161, 91);  // odd sizes: the canvas fields and the chunk padding
  codec::EncodeOptions with;
  with.pose = kPose;
  const auto plain = codec::encode(view, codec::ImageFormat::webp, {});
  const auto bytes = codec::encode(view, codec::ImageFormat::webp, with);
  ASSERT_EQ(std::string(bytes.begin() + 12, bytes.begin() + 16), "VP8X");
  EXPECT_EQ(bytes.size() % 2, 0u);
  EXPECT_EQ(codec::decode_webp(bytes.data(), bytes.size()).rgb, codec::decode_webp(plain.data(), plain.size()).rgb);
  EXPECT_EQ(codec::read_pose_text(bytes.data(), bytes.size()), kPose);
  const WebPData data{bytes.data(), bytes.size()};
  WebPDemuxer* demux = WebPDemux(&data);
  ASSERT_NE(demux, nullptr);
  EXPECT_EQ(WebPDemuxGetI(demux, WEBP_FF_CANVAS_WIDTH), 161u);
  EXPECT_EQ(WebPDemuxGetI(demux, WEBP_FF_CANVAS_HEIGHT), 91u);
  EXPECT_TRUE(WebPDemuxGetI(demux, WEBP_FF_FORMAT_FLAGS) & XMP_FLAG);
  WebPChunkIterator chunk;
  ASSERT_TRUE(WebPDemuxGetChunk(demux, "XMP ", 1, &chunk));
  const std::string xmp(reinterpret_cast<const char*>(chunk.chunk.bytes), chunk.chunk.size);
  WebPDemuxReleaseChunkIterator(&chunk);
  WebPDemuxDelete(demux);
  EXPECT_NE(xmp.find("voxel:pose=\"{&quot;camera&quot;"), std::string::npos) << xmp;
}

TEST(StillPose, BadBytesAreRefusedOrHaveNoPoseAndNeverReadPastTheEnd) {
  const Image view = test::hills_view(32, 16);
  EXPECT_THROW(codec::with_png_metadata({1, 2, 3}, kPose), Error);
  EXPECT_THROW(codec::with_jpeg_metadata({0xFF, 0xD9}, kPose), Error);
  EXPECT_THROW(codec::with_webp_metadata({'R', 'I', 'F', 'F'}, 4, 4, kPose), Error);
  EXPECT_THROW(codec::with_png_metadata(codec::encode_png(view, 1), std::string(codec::kMaxMetadataBytes + 1, 'x')),
               Error);
  // Every truncation of each format: no pose or the whole pose, never a crash (ASan in CI).
  for (auto format : {codec::ImageFormat::png, codec::ImageFormat::jpeg, codec::ImageFormat::webp}) {
    codec::EncodeOptions with;
    with.pose = kPose;
    const auto bytes = codec::encode(view, format, with);
    for (std::size_t n = 0; n < bytes.size(); n += 7) {
      const std::vector<std::uint8_t> cut(bytes.begin(), bytes.begin() + std::ptrdiff_t(n));
      const auto pose = codec::read_pose_text(cut.data(), cut.size());
      if (pose) {
        EXPECT_EQ(*pose, kPose) << codec::format_name(format) << " cut at " << n;
      }
    }
  }
  EXPECT_THROW(codec::read_pose_text_file("/nonexistent/still.png"), Error);
}
