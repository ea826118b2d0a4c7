// Rendering one frame of a plan, and frames.json (the record of a run: settings and every frame).
#include <cmath>

#include "voxel/flyover/flyover.hpp"
#include "voxel/render/pose.hpp"

namespace voxel {

using nlohmann::json;

namespace {

// The render of a frame, with the plan's overlays drawn over it (they need the depth buffer).
RenderOutput render_with_overlays(const FlyoverPlan& plan, const Terrain& terrain, int index, RenderOptions options) {
  const FlyoverFrame& f = plan.frames.at(std::size_t(index));
  const bool overlays = plan.overlays.any();
  options.want_depth = options.want_depth || overlays;
  RenderOutput out = render(terrain, f.camera, plan.scene, plan.quality, options);
  if (overlays) {
    overlay::Spec spec = plan.overlays;
    spec.convergence_deg = f.convergence_deg;
    overlay::apply(out.image, terrain, f.camera, plan.scene, out.depth, spec);
  }
  return out;
}

}  // namespace

RenderOutput render_flyover_frame(const FlyoverPlan& plan, const Terrain& terrain, int index, int threads) {
  RenderOptions options;
  options.threads = threads;
  return render_with_overlays(plan, terrain, index, options);
}

FrameRecord frame_record(const RenderOutput& out) { return {out.stats.ms, view_warnings(out.stats)}; }

RenderOutput render_flyover_frame(const FlyoverPlan& plan, const Terrain& terrain, int index,
                                  const FlyoverFrameOptions& options) {
  RenderOptions render_options = options.render;
  if (options.frame_deadline.count() > 0) {
    const auto frame_end = std::chrono::steady_clock::now() + options.frame_deadline;
    if (!render_options.deadline || frame_end < *render_options.deadline) render_options.deadline = frame_end;
  }
  return render_with_overlays(plan, terrain, index, render_options);
}

json flyover_frame_pose(const FlyoverPlan& plan, int index) {
  const FlyoverFrame& f = plan.frames.at(std::size_t(index));
  return pose_json(plan.dataset_name, plan.dataset_version, f.alt_m, f.camera, plan.scene, plan.quality);
}

codec::PngOptions flyover_frame_png(const FlyoverPlan& plan, int index) {
  codec::PngOptions png = plan.png;
  png.pose = flyover_frame_pose(plan, index).dump();
  return png;
}

namespace {

json number_or_null(double v) { return std::isfinite(v) ? json(v) : json(); }

json frame_json(const FlyoverPlan& plan, const FlyoverFrame& f, const FrameRecord& rec) {
  const double ms = rec.render_ms;
  const Camera& c = f.camera;
  json j = {{"index", f.index},
            {"file", rec.has_png ? json(flyover_frame_name(f.index)) : json()},
            {"t", f.t},
            {"camera",
             {{"x", c.x},
              {"y", c.y},
              {"z_cells", c.z},
              {"alt_m", f.alt_m},
              {"heading", c.heading_deg},
              {"pitch", c.pitch_deg},
              {"fov", c.fov_deg},
              {"width", c.width},
              {"height", c.height},
              {"distance", c.distance}}},
            {"ground_m", number_or_null(f.ground_m)},
            {"render_ms", ms >= 0 ? json(ms) : json()},
            // [] for a view that shows terrain from above it (docs/flyover.md)
            {"warnings", rec.warnings ? json(*rec.warnings) : json()},
            {"hash", f.hash},
            {"pose", flyover_frame_pose(plan, f.index)}};
  if (f.lat) j["camera"]["lat"] = *f.lat;
  if (f.lon) j["camera"]["lon"] = *f.lon;
  return j;
}

}  // namespace

json flyover_frames_json(const FlyoverPlan& plan, const std::vector<int>& frames,
                         const std::vector<FrameRecord>& records) {
  json list = json::array();
  for (std::size_t i = 0; i < frames.size(); ++i)
    list.push_back(
        frame_json(plan, plan.frames.at(std::size_t(frames[i])), i < records.size() ? records[i] : FrameRecord{}));
  const auto& first = plan.frames.front().camera;
  return {{"format", "voxel-flyover-frames"},
          {"version", 1},
          {"settings_hash", plan.settings_hash},
          {"dataset", plan.dataset_name},
          {"dataset_version", plan.dataset_version},
          {"renderer", VOXEL_VERSION},
          {"quality", plan.quality.name},
          {"width", first.width},
          {"height", first.height},
          {"fps", plan.fps},
          {"duration_s", plan.duration},
          {"frame_count", plan.frames.size()},
          {"keyframe_times", plan.keyframe_times},
          {"spec", plan.spec},
          {"frames", list}};
}

}  // namespace voxel
