// The flyover spec: any JSON planned against a small periodic terrain (no frame is rendered;
// planning must be cheap whatever the path: its cost is bounded by the frame count and limits).
#include <cstdint>
#include <vector>

#include <nlohmann/json.hpp>

#include "voxel/core/error.hpp"
#include "voxel/flyover/flyover.hpp"
#include "voxel/render/map_pair.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const auto terrain = [] {
    const int n = 64;
    std::vector<std::uint16_t> codes(n * n);
    for (int i = 0; i < n * n; ++i) codes[std::size_t(i)] = std::uint16_t((i * 37) % 200);
    return voxel::make_memory_terrain(n, n, std::move(codes), std::vector<voxel::Rgb>(n * n, {90, 120, 60}), 1.0, 0.0,
                                      true, "fuzz");
  }();
  auto j = nlohmann::json::parse(data, data + size, nullptr, false);
  if (j.is_discarded()) return 0;
  voxel::FlyoverLimits limits;
  limits.max_frames = 64;  // the server's limits bound a real request the same way
  limits.max_pixels_per_frame = 64 * 64;
  try {
    auto plan = voxel::plan_flyover(j, *terrain, nullptr, limits);
    (void)plan.frames.size();
  } catch (const voxel::Error&) {
  }
  return 0;
}
