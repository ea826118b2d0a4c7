#pragma once
// Flyover paths (docs/flyover.md): a JSON spec of keyframes and render settings, interpolated
// into one camera per frame (frame k at time k / fps), rendered as PNG frames.
// Errors in a spec are voxel::Error whose subject is the JSON pointer of the field ("/keyframes/1/t").
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "voxel/camera.hpp"
#include "voxel/quality.hpp"
#include "voxel/render.hpp"
#include "voxel/terrain.hpp"

namespace voxel {

class GeoRef;

struct FlyoverLimits {
  int max_frames = 10000;
  std::int64_t max_pixels_per_frame = std::int64_t(3840) * 2160;
};

struct FrameRange {
  int first = 0, last = -1;  // inclusive; last == -1: to the end
};

struct FlyoverFrame {
  int index = 0;
  double t = 0;
  Camera camera;
};

struct FlyoverPlan {
  nlohmann::json spec;          // the spec as given (normalised)
  Quality quality;
  Scene scene;
  std::vector<FlyoverFrame> frames;
  std::string settings_hash;    // identifies spec + dataset version: frames on disk are reused only if equal
};

// Parses and validates a spec against a terrain (keyframes on a non-periodic map must lie on it);
// georef may be null (then geographic keyframes are an error naming their pointer).
FlyoverPlan plan_flyover(const nlohmann::json& spec, const Terrain& terrain, const GeoRef* georef,
                         const FlyoverLimits& limits = {});

// "A-B" (inclusive, 0-based) checked against the frame count; throws Error("frames").
FrameRange parse_frame_range(const std::string& text, int frame_count);

// Streams a ZIP (frame_00000.png ..., frames.json) of the frames in `range` to `sink`;
// sink returns false to abort (client gone).
void write_flyover_zip(const FlyoverPlan& plan, const Terrain& terrain, FrameRange range,
                       const std::function<bool(const void* data, std::size_t size)>& sink);

}  // namespace voxel
