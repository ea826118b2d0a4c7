#pragma once
// The connection cap against the process's descriptor limit: a cap the limit cannot hold ends
// in EMFILE at accept, so it is checked (and lowered) once at start.
#include <string>

namespace voxel::server {

// The descriptors a server keeps beside its connections (logs, tile files, encoders, GDAL).
inline constexpr int kDescriptorReserve = 32;

// max_connections fitted to RLIMIT_NOFILE (soft limit): at most the limit less
// kDescriptorReserve. Sets `notice` to a warning naming both figures when it lowered the cap;
// throws voxel::Error naming limits.max_connections when the limit leaves no descriptor for
// connections.
int fit_connections_to_descriptors(int max_connections, std::string& notice);

}  // namespace voxel::server
