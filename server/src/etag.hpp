#pragma once
// Strong entity tags. A render is a pure function of the normalised request, the dataset's content
// version, the server version and the PNG settings, so hashing those names the bytes exactly.
#include <string>

namespace voxel::server {

// "\"<32 hex digits>\"": two independent 64-bit FNV-1a hashes of the parts joined by '\n'.
std::string strong_etag(const std::string& canonical_request, const std::string& dataset_version,
                        const std::string& settings);

// True when an If-None-Match header value ("*", or a comma list of tags, W/ allowed: the weak
// comparison RFC 9110 asks for If-None-Match) matches `etag`.
bool if_none_match_matches(const std::string& header, const std::string& etag);

}  // namespace voxel::server
