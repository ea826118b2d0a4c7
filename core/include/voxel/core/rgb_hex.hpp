#pragma once
// Colours as the HTTP API and the CLI spell them: "RRGGBB", six hex digits, an optional '#'.
#include <cctype>
#include <optional>
#include <string>
#include <string_view>

#include "voxel/core/image.hpp"

namespace voxel {

// The colour, or nullopt when `text` is not RRGGBB (callers name their parameter in the error).
inline std::optional<Rgb> parse_rgb_hex(std::string_view text) {
  if (!text.empty() && text[0] == '#') text.remove_prefix(1);
  if (text.size() != 6) return std::nullopt;
  std::uint8_t v[3];
  for (int i = 0; i < 3; ++i) {
    int byte = 0;
    for (char c : text.substr(2 * i, 2)) {
      const auto u = static_cast<unsigned char>(c);
      if (!std::isxdigit(u)) return std::nullopt;
      byte = byte * 16 + (std::isdigit(u) ? u - '0' : std::tolower(u) - 'a' + 10);
    }
    v[i] = std::uint8_t(byte);
  }
  return Rgb{v[0], v[1], v[2]};
}

// The colour as RRGGBB, upper-case hex digits (what a still's pose and the parameter table write).
inline std::string rgb_hex(Rgb c) {
  const char* digits = "0123456789ABCDEF";
  std::string out;
  for (std::uint8_t v : {c.r, c.g, c.b}) out += {digits[v >> 4], digits[v & 15]};
  return out;
}

}  // namespace voxel
