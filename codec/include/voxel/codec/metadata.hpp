#pragma once
// A still's metadata: one text value (the pose JSON, docs/api.md "Stills carry their pose") under
// one key, spliced into encoded PNG, JPEG or WebP bytes, and read back from them. Every encoder's
// output goes through the same splice (png.cpp, format.cpp), so the pixels and the other bytes
// stay what the encoder made.
//   PNG   an sRGB chunk (perceptual intent) and an iTXt chunk, keyword kPoseKey, uncompressed
//         UTF-8, both right after IHDR (sRGB must precede IDAT; pngcheck -v lists them)
//   JPEG  an APP1 XMP packet ("http://ns.adobe.com/xap/1.0/\0" + the packet) after SOI/APP0
//   WebP  the simple VP8/VP8L file turned into the extended one: VP8X (XMP flag), the image
//         chunk, then an "XMP " chunk (the WebP container specification's order)
// In XMP the text is the attribute voxel:pose of the namespace kXmpNamespace, XML-escaped.
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace voxel::codec {

inline constexpr const char* kPoseKey = "voxel:pose";
inline constexpr const char* kXmpNamespace = "urn:voxel:pose:1";
// A PNG iTXt chunk or a JPEG segment holds at most 64 KB: longer text is refused.
inline constexpr std::size_t kMaxMetadataBytes = 60000;

// Throws voxel::Error("metadata", ...) when the bytes are not of that format's layout or the
// text is longer than kMaxMetadataBytes.
std::vector<std::uint8_t> with_png_metadata(std::vector<std::uint8_t> png, std::string_view text);
std::vector<std::uint8_t> with_jpeg_metadata(std::vector<std::uint8_t> jpeg, std::string_view text);
std::vector<std::uint8_t> with_webp_metadata(std::vector<std::uint8_t> webp, int width, int height,
                                             std::string_view text);

// The text under kPoseKey in a PNG, JPEG or WebP file's bytes (told apart by their signature);
// nullopt when it has none or the bytes are of none of the three formats. Never reads past `size`.
std::optional<std::string> read_pose_text(const std::uint8_t* data, std::size_t size);
// The same on a file; throws voxel::Error(path, ...) when it cannot be read.
std::optional<std::string> read_pose_text_file(const std::string& path);

}  // namespace voxel::codec
