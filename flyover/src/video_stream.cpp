// A flyover rendered straight into a streamed video: one frame in memory at a time.
#include "voxel/core/error.hpp"
#include "voxel/core/number_text.hpp"
#include "voxel/flyover/flyover.hpp"
#include "voxel/flyover/video.hpp"

namespace voxel {

double flyover_video_fps(const FlyoverPlan& plan) {
  if (!plan.spec.contains("fps")) return kStandardVideoFps;
  if (!(plan.fps >= kMinVideoFps && plan.fps <= kMaxVideoFps))
    throw Error("/fps", number_text(plan.fps) + " frames a second is not a video rate: a video needs " +
                            number_text(kMinVideoFps) + " to " + number_text(kMaxVideoFps) +
                            " (or give frame_count: the video is then " + number_text(kStandardVideoFps) + " fps)");
  return plan.fps;
}

void write_flyover_video(const FlyoverPlan& plan, const Terrain& terrain, FrameRange range, VideoFormat format,
                         const VideoEncoder::Sink& sink, const FlyoverFrameOptions& frames) {
  range = resolve_frame_range(range, int(plan.frames.size()));
  const Camera& c = plan.frames.front().camera;
  VideoEncoder video(VideoSettings{format, c.width, c.height, flyover_video_fps(plan), 0}, sink);
  for (int k = range.first; k <= range.last; ++k) video.add(render_flyover_frame(plan, terrain, k, frames).image);
  video.finish();
}

}  // namespace voxel
