// `voxel bench ...` runs `voxel-bench ...` (the benchmark suite lives in bench/, built with
// VOXEL_BENCHMARKS=ON): looked for beside this program, in the build tree's bench/, then on PATH.
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <vector>

#include "commands.hpp"

namespace voxel {

int exec_bench(int argc, char** argv) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::path self = fs::read_symlink("/proc/self/exe", ec);
  std::vector<fs::path> candidates;
  if (!ec) {
    candidates.push_back(self.parent_path() / "voxel-bench");
    candidates.push_back(self.parent_path().parent_path() / "bench" / "voxel-bench");
  }
  std::vector<char*> args;
  args.push_back(const_cast<char*>("voxel-bench"));
  for (int i = 2; i < argc; ++i) args.push_back(argv[i]);
  args.push_back(nullptr);
  for (const auto& c : candidates)
    if (fs::exists(c, ec)) execv(c.c_str(), args.data());
  execvp("voxel-bench", args.data());
  std::cerr << "voxel: error: bench: voxel-bench not found (" << std::strerror(errno)
            << "); build with -DVOXEL_BENCHMARKS=ON\n";
  return 2;
}

}  // namespace voxel
