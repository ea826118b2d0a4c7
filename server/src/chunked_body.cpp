// The chunked body scanner (see chunked_body.hpp).
#include "chunked_body.hpp"

#include <cstdint>

namespace voxel::server {
namespace {

constexpr std::size_t kMaxSizeLine = 1024;  // hex digits and an extension
constexpr std::size_t kMaxHexDigits = 15;   // below 2^60: no overflow of size + offsets

int hex_value(char ch) {
  if (ch >= '0' && ch <= '9') return ch - '0';
  if (ch >= 'a' && ch <= 'f') return ch - 'a' + 10;
  if (ch >= 'A' && ch <= 'F') return ch - 'A' + 10;
  return -1;
}

}  // namespace

ChunkedScan scan_chunked(std::string_view body, std::size_t& at) {
  while (true) {
    const std::size_t nl = body.find('\n', at);
    if (nl == std::string_view::npos) return body.size() - at > kMaxSizeLine ? ChunkedScan::Bad : ChunkedScan::More;
    if (nl - at > kMaxSizeLine || nl == at || body[nl - 1] != '\r') return ChunkedScan::Bad;
    const std::string_view line = body.substr(at, nl - 1 - at);
    std::uint64_t size = 0;
    std::size_t digits = 0;
    for (; digits < line.size() && hex_value(line[digits]) >= 0; ++digits) {
      if (digits == kMaxHexDigits) return ChunkedScan::Bad;
      size = size * 16 + std::uint64_t(hex_value(line[digits]));
    }
    if (digits == 0 || (digits < line.size() && line[digits] != ';') || line.find('\r') != std::string_view::npos)
      return ChunkedScan::Bad;
    const std::size_t data = nl + 1;
    const std::size_t end = data + std::size_t(size);  // the CRLF after the chunk's data (none for the last)
    const std::string_view after = body.substr(std::min(end, body.size()), 2);
    if (std::string_view("\r\n").substr(0, after.size()) != after) return ChunkedScan::Bad;
    if (after.size() < 2) return ChunkedScan::More;
    at = end + 2;
    if (size == 0) return ChunkedScan::Whole;
  }
}

}  // namespace voxel::server
