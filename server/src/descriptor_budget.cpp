#include "descriptor_budget.hpp"

#include <sys/resource.h>

#include <algorithm>

#include "voxel/core/error.hpp"

namespace voxel::server {

int fit_connections_to_descriptors(int max_connections, std::string& notice) {
  rlimit r{};
  if (getrlimit(RLIMIT_NOFILE, &r) != 0 || r.rlim_cur == RLIM_INFINITY) return max_connections;
  const long long limit = static_cast<long long>(r.rlim_cur);
  const long long room = limit - kDescriptorReserve;
  if (room < 1)
    throw Error("limits.max_connections", "RLIMIT_NOFILE is " + std::to_string(limit) +
                                              ": no descriptor left for connections (" +
                                              std::to_string(kDescriptorReserve) +
                                              " are kept for files); raise it "
                                              "(ulimit -n) to at least " +
                                              std::to_string(kDescriptorReserve + 1));
  if (max_connections <= room) return max_connections;
  notice = "limits.max_connections " + std::to_string(max_connections) + " lowered to " + std::to_string(room) +
           ": RLIMIT_NOFILE is " + std::to_string(limit) + " (" + std::to_string(kDescriptorReserve) +
           " descriptors kept for files)";
  return int(std::min<long long>(room, max_connections));
}

}  // namespace voxel::server
