#pragma once
#include <string>
namespace voxel::ingest_detail {
// Lower-case hex SHA-256 of a file's bytes (OpenSSL EVP); throws Error(path) when unreadable.
std::string sha256_file(const std::string& path);
}  // namespace voxel::ingest_detail
