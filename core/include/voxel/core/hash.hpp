#pragma once
// FNV-1a, 64 bit: the one content hash of the project (dataset versions, map-pair versions, ETags,
// flyover frame hashes). Not cryptographic: it identifies content, it does not authenticate it.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>

namespace voxel {

inline constexpr std::uint64_t kFnvOffsetBasis = 0xcbf29ce484222325ULL;

// Continues hash `h` over n bytes (pass the previous result to hash several pieces as one).
inline std::uint64_t fnv1a(const void* data, std::size_t n, std::uint64_t h = kFnvOffsetBasis) {
  const auto* b = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < n; ++i) h = (h ^ b[i]) * 0x100000001b3ULL;
  return h;
}
inline std::uint64_t fnv1a(const std::string& text, std::uint64_t h = kFnvOffsetBasis) {
  return fnv1a(text.data(), text.size(), h);
}

// 16 lowercase hex digits.
inline std::string hex16(std::uint64_t v) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(v));
  return buf;
}

}  // namespace voxel
