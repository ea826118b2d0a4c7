#pragma once
// The URLs a listening socket answers on: its own address, or, bound to a wildcard (0.0.0.0,
// ::), one URL per address of the machine's interfaces that are up, loopback first.
#include <sys/socket.h>

#include <string>
#include <vector>

namespace voxel::server {

std::vector<std::string> listen_urls(const sockaddr_storage& bound);

}  // namespace voxel::server
