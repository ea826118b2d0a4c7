// Splicing the pose text into encoded stills and reading it back (see metadata.hpp).
#include "voxel/codec/metadata.hpp"

#include <libdeflate.h>

#include <cstring>
#include <fstream>
#include <iterator>

#include "voxel/core/error.hpp"
#include "voxel/core/xml_text.hpp"

namespace voxel::codec {

namespace {

using Bytes = std::vector<std::uint8_t>;

constexpr std::uint8_t kPngSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
constexpr char kXmpHeader[] = "http://ns.adobe.com/xap/1.0/";  // and its NUL: the APP1 XMP identifier

void put32be(Bytes& out, std::uint32_t v) {
  for (int s = 24; s >= 0; s -= 8) out.push_back(std::uint8_t(v >> s));
}
void put32le(Bytes& out, std::uint32_t v) {
  for (int s = 0; s <= 24; s += 8) out.push_back(std::uint8_t(v >> s));
}
void put24le(Bytes& out, std::uint32_t v) {
  for (int s = 0; s <= 16; s += 8) out.push_back(std::uint8_t(v >> s));
}
std::uint32_t get32be(const std::uint8_t* p) {
  return std::uint32_t(p[0]) << 24 | std::uint32_t(p[1]) << 16 | std::uint32_t(p[2]) << 8 | p[3];
}
std::uint32_t get32le(const std::uint8_t* p) {
  return std::uint32_t(p[3]) << 24 | std::uint32_t(p[2]) << 16 | std::uint32_t(p[1]) << 8 | p[0];
}

void check_length(std::string_view text) {
  if (text.size() > kMaxMetadataBytes)
    throw Error("metadata", std::to_string(text.size()) + " bytes of text exceed the limit of " +
                                std::to_string(kMaxMetadataBytes));
}

// A PNG chunk: length, type, data, CRC over type and data.
Bytes png_chunk(const char* type, const Bytes& data) {
  Bytes out;
  out.reserve(12 + data.size());
  put32be(out, std::uint32_t(data.size()));
  out.insert(out.end(), type, type + 4);
  out.insert(out.end(), data.begin(), data.end());
  put32be(out, libdeflate_crc32(0, out.data() + 4, data.size() + 4));
  return out;
}

// The inverse of xml_escaped for the five named entities and decimal/hex character references
// below 128 (what an XMP writer that re-serialises the packet may use); others stay as they are.
std::string xml_unescaped(std::string_view text) {
  std::string out;
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text[i] != '&') {
      out += text[i];
      continue;
    }
    const std::size_t semi = text.find(';', i);
    if (semi == std::string_view::npos || semi - i > 8) {
      out += text[i];
      continue;
    }
    const std::string_view e = text.substr(i + 1, semi - i - 1);
    char c = 0;
    if (e == "amp")
      c = '&';
    else if (e == "lt")
      c = '<';
    else if (e == "gt")
      c = '>';
    else if (e == "quot")
      c = '"';
    else if (e == "apos")
      c = '\'';
    else if (e.size() > 1 && e[0] == '#') {
      const bool hex = e[1] == 'x' || e[1] == 'X';
      const std::string digits(e.substr(hex ? 2 : 1));
      char* end = nullptr;
      const long v = std::strtol(digits.c_str(), &end, hex ? 16 : 10);
      if (!digits.empty() && *end == 0 && v > 0 && v < 128) c = char(v);
    }
    if (c == 0) {
      out += text[i];
      continue;
    }
    out += c;
    i = semi;
  }
  return out;
}

std::string xmp_packet(std::string_view text) {
  return std::string("<?xpacket begin=\"\xEF\xBB\xBF\" id=\"W5M0MpCehiHzreSzNTczkc9d\"?>") +
         "<x:xmpmeta xmlns:x=\"adobe:ns:meta/\"><rdf:RDF xmlns:rdf=\"http://www.w3.org/1999/02/22-rdf-syntax-ns#\">"
         "<rdf:Description rdf:about=\"\" xmlns:voxel=\"" +
         kXmpNamespace + "\" " + kPoseKey + "=\"" + xml_escaped(text) +
         "\"/></rdf:RDF></x:xmpmeta><?xpacket end=\"r\"?>";
}

// The value of the attribute voxel:pose="..." in an XMP packet.
std::optional<std::string> pose_from_xmp(std::string_view xmp) {
  const std::string attr = std::string(kPoseKey) + "=\"";
  const std::size_t at = xmp.find(attr);
  if (at == std::string_view::npos) return std::nullopt;
  const std::size_t begin = at + attr.size(), end = xmp.find('"', begin);
  if (end == std::string_view::npos) return std::nullopt;
  return xml_unescaped(xmp.substr(begin, end - begin));
}

std::optional<std::string> png_pose(const std::uint8_t* d, std::size_t n) {
  std::size_t at = 8;
  const std::string key = kPoseKey;
  while (at + 12 <= n) {
    const std::uint32_t len = get32be(d + at);
    if (len > n - at - 12) return std::nullopt;  // truncated
    const std::uint8_t* type = d + at + 4;
    const std::uint8_t* data = d + at + 8;
    if (std::memcmp(type, "iTXt", 4) == 0 && len >= key.size() + 5 && std::memcmp(data, key.data(), key.size()) == 0 &&
        data[key.size()] == 0) {
      // keyword NUL, compression flag, method, language NUL, translated keyword NUL, text
      if (data[key.size() + 1] != 0) return std::nullopt;  // compressed: never written so
      std::size_t p = key.size() + 3;
      for (int nul = 0; nul < 2; ++nul) {
        while (p < len && data[p] != 0) ++p;
        ++p;
      }
      if (p > len) return std::nullopt;
      return std::string(reinterpret_cast<const char*>(data + p), len - p);
    }
    if (std::memcmp(type, "IEND", 4) == 0) break;
    at += 12 + std::size_t(len);
  }
  return std::nullopt;
}

std::optional<std::string> jpeg_pose(const std::uint8_t* d, std::size_t n) {
  std::size_t at = 2;
  const std::size_t id_len = sizeof kXmpHeader;  // with its NUL
  while (at + 4 <= n && d[at] == 0xFF) {
    const std::uint8_t marker = d[at + 1];
    if (marker == 0xDA || marker == 0xD9) break;  // start of scan, end of image: no more headers
    const std::size_t len = std::size_t(d[at + 2]) << 8 | d[at + 3];
    if (len < 2 || len > n - at - 2) return std::nullopt;
    const std::uint8_t* body = d + at + 4;
    const std::size_t body_len = len - 2;
    if (marker == 0xE1 && body_len > id_len && std::memcmp(body, kXmpHeader, id_len) == 0)
      if (auto pose = pose_from_xmp(std::string_view(reinterpret_cast<const char*>(body + id_len), body_len - id_len)))
        return pose;
    at += 2 + len;
  }
  return std::nullopt;
}

std::optional<std::string> webp_pose(const std::uint8_t* d, std::size_t n) {
  std::size_t at = 12;
  while (at + 8 <= n) {
    const std::uint32_t len = get32le(d + at + 4);
    if (len > n - at - 8) return std::nullopt;
    if (std::memcmp(d + at, "XMP ", 4) == 0)
      return pose_from_xmp(std::string_view(reinterpret_cast<const char*>(d + at + 8), len));
    at += 8 + std::size_t(len) + (len & 1);  // chunks are padded to even sizes
  }
  return std::nullopt;
}

}  // namespace

std::vector<std::uint8_t> with_png_metadata(std::vector<std::uint8_t> png, std::string_view text) {
  check_length(text);
  // Signature, then IHDR: 4 length + 4 type + 13 data + 4 CRC.
  constexpr std::size_t kAfterIhdr = 8 + 25;
  if (png.size() < kAfterIhdr || std::memcmp(png.data(), kPngSignature, 8) != 0 ||
      std::memcmp(png.data() + 12, "IHDR", 4) != 0)
    throw Error("metadata", "not a PNG starting with IHDR");
  Bytes itxt(kPoseKey, kPoseKey + std::strlen(kPoseKey));
  itxt.insert(itxt.end(), {0, 0, 0, 0, 0});  // NUL, uncompressed, method 0, no language, no translation
  itxt.insert(itxt.end(), text.begin(), text.end());
  Bytes chunks = png_chunk("sRGB", Bytes{0});  // rendering intent 0: perceptual
  const Bytes t = png_chunk("iTXt", itxt);
  chunks.insert(chunks.end(), t.begin(), t.end());
  png.insert(png.begin() + kAfterIhdr, chunks.begin(), chunks.end());
  return png;
}

std::vector<std::uint8_t> with_jpeg_metadata(std::vector<std::uint8_t> jpeg, std::string_view text) {
  check_length(text);
  if (jpeg.size() < 4 || jpeg[0] != 0xFF || jpeg[1] != 0xD8) throw Error("metadata", "not a JPEG (no SOI)");
  std::size_t at = 2;  // after SOI, and after APP0 (JFIF) when the encoder wrote one: JFIF wants it first
  if (jpeg.size() >= 6 && jpeg[2] == 0xFF && jpeg[3] == 0xE0) at = 4 + (std::size_t(jpeg[4]) << 8 | jpeg[5]);
  if (at > jpeg.size()) throw Error("metadata", "JPEG APP0 segment runs past the end");
  const std::string packet = xmp_packet(text);
  const std::size_t len = 2 + sizeof kXmpHeader + packet.size();
  if (len > 0xFFFF) throw Error("metadata", "the XMP packet does not fit one JPEG segment");
  Bytes seg{0xFF, 0xE1, std::uint8_t(len >> 8), std::uint8_t(len)};
  seg.insert(seg.end(), kXmpHeader, kXmpHeader + sizeof kXmpHeader);
  seg.insert(seg.end(), packet.begin(), packet.end());
  jpeg.insert(jpeg.begin() + std::ptrdiff_t(at), seg.begin(), seg.end());
  return jpeg;
}

std::vector<std::uint8_t> with_webp_metadata(std::vector<std::uint8_t> webp, int width, int height,
                                             std::string_view text) {
  check_length(text);
  if (webp.size() < 20 || std::memcmp(webp.data(), "RIFF", 4) != 0 || std::memcmp(webp.data() + 8, "WEBP", 4) != 0)
    throw Error("metadata", "not a WebP file (no RIFF WEBP header)");
  const bool lossless = std::memcmp(webp.data() + 12, "VP8L", 4) == 0;
  if (!lossless && std::memcmp(webp.data() + 12, "VP8 ", 4) != 0)
    throw Error("metadata", "only a simple WebP file (one VP8 or VP8L chunk) takes metadata here");
  if (width < 1 || height < 1 || width > (1 << 24) || height > (1 << 24))
    throw Error("metadata", "WebP canvas size out of range");
  Bytes out{'R', 'I', 'F', 'F', 0, 0, 0, 0, 'W', 'E', 'B', 'P', 'V', 'P', '8', 'X'};
  put32le(out, 10);
  out.insert(out.end(), {0x04, 0, 0, 0});  // flags: XMP present (bit 2); no ICC, alpha, EXIF, animation
  put24le(out, std::uint32_t(width - 1));
  put24le(out, std::uint32_t(height - 1));
  out.insert(out.end(), webp.begin() + 12, webp.end());  // the image chunk as the encoder wrote it
  if (out.size() % 2) out.push_back(0);
  const std::string packet = xmp_packet(text);
  out.insert(out.end(), {'X', 'M', 'P', ' '});
  put32le(out, std::uint32_t(packet.size()));
  out.insert(out.end(), packet.begin(), packet.end());
  if (packet.size() % 2) out.push_back(0);
  const std::uint32_t riff = std::uint32_t(out.size() - 8);
  for (int i = 0; i < 4; ++i) out[4 + i] = std::uint8_t(riff >> (8 * i));
  return out;
}

std::optional<std::string> read_pose_text(const std::uint8_t* data, std::size_t size) {
  if (size >= 8 && std::memcmp(data, kPngSignature, 8) == 0) return png_pose(data, size);
  if (size >= 3 && data[0] == 0xFF && data[1] == 0xD8 && data[2] == 0xFF) return jpeg_pose(data, size);
  if (size >= 12 && std::memcmp(data, "RIFF", 4) == 0 && std::memcmp(data + 8, "WEBP", 4) == 0)
    return webp_pose(data, size);
  return std::nullopt;
}

std::optional<std::string> read_pose_text_file(const std::string& path) {
  std::ifstream f(path, std::ios::binary | std::ios::ate);
  if (!f) throw Error(path, "cannot open the file");
  // A still is at most kMaxStillBytes (8192 x 8192 RGB unpacked): anything larger is not one.
  constexpr std::streamoff kMaxStillBytes = std::streamoff(256) << 20;
  if (f.tellg() > kMaxStillBytes) throw Error(path, "larger than 256 MB: not a still this program wrote");
  f.seekg(0);
  Bytes bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  if (f.bad()) throw Error(path, "reading the file failed");
  return read_pose_text(bytes.data(), bytes.size());
}

}  // namespace voxel::codec
