#pragma once
// Reading the server's /metrics in tests, and waiting on what happened (a counter, a gauge)
// instead of on a wall-clock limit: one generous overall timeout, polled often.
#include <chrono>
#include <functional>
#include <sstream>
#include <string>
#include <thread>

#include "server_test_support.hpp"

namespace voxel::test {

// Long enough for a sanitized build under ctest -j on a shared machine; an event that does not
// happen within it is a failure, not a slow machine.
inline constexpr std::chrono::seconds kEventTimeout{30};

// The value of one Prometheus sample line "name{labels} value", or -1 when absent.
inline double metric(const std::string& text, const std::string& series) {
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line))
    if (line.rfind(series + " ", 0) == 0) return std::stod(line.substr(series.size() + 1));
  return -1;
}

// One series read from a live server's /metrics (a fresh connection), or -1.
inline double server_metric(const LiveServer& server, const std::string& series) {
  auto m = server.client().Get("/metrics");
  return m && m->status == 200 ? metric(m->body, series) : -1;
}

// Polls `happened` until it is true or `timeout` passes; true when it happened.
inline bool wait_until(const std::function<bool()>& happened, std::chrono::milliseconds timeout = kEventTimeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < end) {
    if (happened()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return happened();
}

}  // namespace voxel::test
