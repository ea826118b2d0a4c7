// A flyover rendered straight into a streamed video: one frame in memory at a time.
#include "voxel/flyover/flyover.hpp"
#include "voxel/flyover/video.hpp"

namespace voxel {

void write_flyover_video(const FlyoverPlan& plan, const Terrain& terrain, FrameRange range, VideoFormat format,
                         const VideoEncoder::Sink& sink, const FlyoverFrameOptions& frames) {
  range = resolve_frame_range(range, int(plan.frames.size()));
  const Camera& c = plan.frames.front().camera;
  VideoEncoder video(VideoSettings{format, c.width, c.height, plan.fps, 0}, sink);
  for (int k = range.first; k <= range.last; ++k) video.add(render_flyover_frame(plan, terrain, k, frames).image);
  video.finish();
}

}  // namespace voxel
