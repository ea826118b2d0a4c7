#include "hash.hpp"

#include "voxel/core/hash.hpp"

namespace voxel::flyover {

std::string content_hash(const std::string& text) { return hex16(fnv1a(text)); }

}  // namespace voxel::flyover
