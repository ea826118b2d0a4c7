#pragma once
// A short, stable content hash (FNV-1a 64, hex) for telling whether a frame on disk is the frame a
// spec asks for. Not cryptographic: it guards against stale frames, not against an adversary.
#include <string>

namespace voxel::flyover {
std::string content_hash(const std::string& text);
}  // namespace voxel::flyover
