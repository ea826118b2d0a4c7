#pragma once
// Writing a whole file so that readers never see half of it.
#include <cstdint>
#include <string>
#include <vector>

namespace voxel {

// Writes bytes to `path` through a temporary file beside it (`path`.tmp) renamed into place.
// Throws Error naming `path` when it cannot be written or renamed; the temporary file is removed.
void write_file_atomically(const std::string& path, const std::vector<std::uint8_t>& bytes);

}  // namespace voxel
