#include "memory_budget.hpp"

#include <algorithm>
#include <fstream>
#include <string>

#include "voxel/core/error.hpp"

namespace voxel::server {
namespace {

std::optional<std::int64_t> read_bytes(const char* path) {
  std::ifstream f(path);
  std::int64_t v = 0;
  if (f >> v) return v;  // "max" (no limit) does not parse
  return std::nullopt;
}

}  // namespace

std::optional<std::int64_t> available_memory_mb() {
  std::optional<std::int64_t> mb;
  std::ifstream meminfo("/proc/meminfo");
  std::string key;
  std::int64_t kib = 0;
  while (meminfo >> key >> kib) {
    if (key == "MemAvailable:") {
      mb = kib >> 10;
      break;
    }
    meminfo.ignore(256, '\n');
  }
  const auto max = read_bytes("/sys/fs/cgroup/memory.max"), current = read_bytes("/sys/fs/cgroup/memory.current");
  if (max && current) {
    const std::int64_t cgroup_mb = std::max<std::int64_t>(0, *max - *current) >> 20;
    mb = mb ? std::min(*mb, cgroup_mb) : cgroup_mb;
  }
  return mb;
}

void check_memory_reserve(std::int64_t reserve_mb) {
  if (reserve_mb <= 0) return;
  const auto available = available_memory_mb();
  if (available && reserve_mb > *available)
    throw Error("memory_reserve_mb", std::to_string(reserve_mb) + " MiB is more than the memory available (" +
                                         std::to_string(*available) + " MiB); lower it or set it to 0");
}

}  // namespace voxel::server
