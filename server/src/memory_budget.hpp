#pragma once
// The memory a server may fault in at start (memory_reserve_mb) against what the machine (or
// the container's cgroup) has available, so that an oversized reserve is a config error naming
// the key and both figures rather than a bare std::bad_alloc or the OOM killer.
#include <cstdint>
#include <optional>

namespace voxel::server {

// MiB available now: MemAvailable of /proc/meminfo, lowered to the cgroup v2 memory.max less
// memory.current when the process runs under such a limit; nullopt when neither can be read.
std::optional<std::int64_t> available_memory_mb();

// Throws voxel::Error("memory_reserve_mb", ...) when `reserve_mb` is over available_memory_mb().
void check_memory_reserve(std::int64_t reserve_mb);

}  // namespace voxel::server
