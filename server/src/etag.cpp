// Strong ETags and If-None-Match matching (see etag.hpp).
#include "etag.hpp"

#include <cstdint>
#include <cstdio>

#include "voxel/core/hash.hpp"

namespace voxel::server {
namespace {

std::string trim(const std::string& s) {
  auto b = s.find_first_not_of(" \t");
  if (b == std::string::npos) return "";
  auto e = s.find_last_not_of(" \t");
  return s.substr(b, e - b + 1);
}

}  // namespace

std::string strong_etag(const std::string& canonical_request, const std::string& dataset_version,
                        const std::string& settings) {
  std::string all = canonical_request + "\n" + dataset_version + "\n" + settings;
  char buf[40];
  std::snprintf(buf, sizeof buf, "\"%016llx%016llx\"", static_cast<unsigned long long>(voxel::fnv1a(all)),
                static_cast<unsigned long long>(voxel::fnv1a(all, 0x84222325cbf29ce4ULL)));
  return buf;
}

bool if_none_match_matches(const std::string& header, const std::string& etag) {
  std::size_t start = 0;
  while (start <= header.size()) {
    auto comma = header.find(',', start);
    std::string tag = trim(header.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
    if (tag == "*") return true;
    if (tag.rfind("W/", 0) == 0) tag = tag.substr(2);
    if (tag == etag) return true;
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return false;
}

}  // namespace voxel::server
