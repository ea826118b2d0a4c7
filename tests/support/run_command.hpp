#pragma once
// Runs a shell command for a test: its exit status (-1 if it did not exit normally) and everything
// it wrote to stdout and stderr.
#include <sys/wait.h>

#include <cstdio>
#include <string>
#include <utility>

namespace voxel::test {

inline std::pair<int, std::string> run_command(const std::string& command) {
  std::string out;
  FILE* p = popen((command + " 2>&1").c_str(), "r");
  if (!p) return {-1, ""};
  char buf[4096];
  std::size_t n;
  while ((n = fread(buf, 1, sizeof buf, p)) > 0) out.append(buf, n);
  const int status = pclose(p);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

}  // namespace voxel::test
