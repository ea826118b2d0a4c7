// `voxel flyover PATH.json (--dataset DIR | --map COLOR.png:HEIGHT.png) --out DIR [--frames A-B]
//  [--video FILE.mp4|.webm|.gif] [--frames-png]`: PNG frames, or a video encoded as frames render
//  (PNG frames too with --frames-png).
// Exit codes: 0 done; 2 bad input (spec, options, terrain), found before any frame renders;
// 1 a failure while rendering or writing.
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>

#include "flyover_cli.hpp"
#include "progress.hpp"
#include "voxel/core/error.hpp"
#include "voxel/flyover/flyover.hpp"
#include "voxel/flyover/video.hpp"
#include "voxel/ingest/georef.hpp"
#include "voxel/render/dataset.hpp"
#include "voxel/render/map_pair.hpp"

namespace voxel {

namespace {

struct FlyoverArgs {
  std::string spec_path, dataset, map, out, frames, video;
  bool frames_png = false;
  std::string progress;
  int threads = 0;
  int cache_mb = 512;
  int max_frames = FlyoverLimits{}.max_frames;
};

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path, "cannot be read (no such file, or no permission)");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

struct OpenedTerrain {
  std::shared_ptr<Terrain> terrain;
  std::optional<GeoRef> georef;
};

OpenedTerrain open_terrain(const FlyoverArgs& a) {
  OpenedTerrain t;
  if (!a.dataset.empty()) {
    t.terrain = open_dataset(a.dataset, std::make_shared<TileCache>(std::uint64_t(a.cache_mb) << 20));
    t.georef = GeoRef::from_manifest(read_manifest(a.dataset));
  } else {
    const auto [color, height] = split_map_argument(a.map);
    t.terrain = open_map_pair(color, height, [](const std::string& m) { std::cerr << "voxel flyover: " << m << "\n"; });
  }
  return t;
}

int run(const FlyoverArgs& a) {
  FlyoverPlan plan;
  OpenedTerrain t;
  FrameRange range;
  try {  // everything that can be wrong with the input, before any frame renders
    const nlohmann::json spec = parse_flyover_json(read_text(a.spec_path), a.spec_path);
    t = open_terrain(a);
    FlyoverLimits limits;
    limits.max_frames = a.max_frames;
    plan = plan_flyover(spec, *t.terrain, t.georef ? &*t.georef : nullptr, limits);
    range = a.frames.empty() ? FrameRange{0, int(plan.frames.size()) - 1}
                             : parse_frame_range(a.frames, int(plan.frames.size()));
    if (!a.video.empty()) {
      const VideoFormat format = video_format_for_path(a.video, "--video");
      if (!video_format_available(format))
        throw Error("--video", "this build's FFmpeg cannot encode " + video_format_name(format));
      flyover_video_fps(plan);  // a spec's fps that is no video rate is bad input, found now
    }
  } catch (const Error& e) {
    std::cerr << "voxel flyover: " << e.what() << "\n";
    return 2;
  }
  try {
    std::unique_ptr<VideoEncoder> video;
    if (!a.video.empty()) {
      const Camera& c = plan.frames.front().camera;
      // The video's folder is made like --out's (`--out fly --video fly/orbit.mp4`).
      const auto folder = std::filesystem::path(a.video).parent_path();
      std::error_code ec;
      if (!folder.empty() && !std::filesystem::create_directories(folder, ec) && ec)
        throw Error("--video", "cannot make the folder " + folder.string() + ": " + ec.message());
      video = std::make_unique<VideoEncoder>(
          VideoSettings{video_format_for_path(a.video, "--video"), c.width, c.height, flyover_video_fps(plan), 0},
          a.video);
    }
    if (cli::verbose())
      std::cerr << "voxel flyover: " << plan.frames.size() << " frames at " << plan.fps << " fps (" << plan.duration
                << " s), " << plan.frames.front().camera.width << "x" << plan.frames.front().camera.height << " "
                << plan.quality.name << "; rendering " << range.first << "-" << range.last << "\n";
    cli::Progress bar(cli::progress_mode(a.progress));
    int kept = 0;
    FlyoverRunOptions options;
    options.out_dir = a.out;
    options.range = range;
    options.threads = a.threads;
    options.write_pngs = !video || a.frames_png;
    if (video) options.on_image = [&](int, const Image& image) { video->add(image); };
    options.on_frame = [&](int done, int total, bool was_kept) {
      kept += was_kept;
      bar.update(done, total, kept);
    };
    const FlyoverRunResult r = run_flyover_to_dir(plan, *t.terrain, options);
    if (video) video->finish();
    bar.finish();
    const double fps = r.render_ms_total > 0 ? r.rendered / (r.render_ms_total / 1000.0) : 0;
    if (cli::quiet()) return 0;
    std::cout << "frames " << range.first << "-" << range.last << " of " << plan.frames.size() << ": rendered "
              << r.rendered << ", kept " << r.kept << " (render " << fps << " frames/s, wall " << r.wall_s << " s)\n"
              << r.frames_json_path << "\n";
    if (!r.contact_sheet_path.empty()) std::cout << r.contact_sheet_path << "\n";
    if (video)
      std::cout << a.video << "  (" << video->frames() << " frames at " << flyover_video_fps(plan) << " fps)\n";
    return 0;
  } catch (const Error& e) {
    std::cerr << "\nvoxel flyover: " << e.what() << "\n";
    return cli::kExitFailure;
  }
}

}  // namespace

void add_flyover_command(CLI::App& app) {
  auto args = std::make_shared<FlyoverArgs>();
  auto* cmd = app.add_subcommand("flyover", "render a camera path (JSON spec, docs/flyover.md) as PNG frames");
  cmd->add_option("spec", args->spec_path, "path spec, JSON")->required();
  auto* dataset = cmd->add_option("--dataset", args->dataset, "dataset folder (voxel ingest output)");
  auto* map = cmd->add_option("--map", args->map, "classic map pair COLOR.png:HEIGHT.png");
  dataset->excludes(map);
  map->excludes(dataset);
  cmd->add_option("--out", args->out, "output folder (created; frames already there with equal settings are kept)")
      ->required();
  cmd->add_option("--frames", args->frames, "only frames A-B (0-based, inclusive)");
  cmd->add_option("--video", args->video,
                  "also encode the frames as FILE.mp4 (H.264), .webm (VP9) or .gif, "
                  "streamed as they render (then PNG frames only with --frames-png)");
  cmd->add_flag("--frames-png", args->frames_png, "with --video: write the PNG frames too (resumable)");
  cli::add_progress_option(*cmd, args->progress);
  cmd->add_option("--threads", args->threads, "render threads per frame (0: every core)")->check(CLI::Range(0, 256));
  cmd->add_option("--cache-mb", args->cache_mb, "tile cache budget for --dataset, MiB")->check(CLI::Range(16, 1 << 20));
  cmd->add_option("--max-frames", args->max_frames, "refuse specs with more frames than this")
      ->check(CLI::Range(1, 10000000));
  cmd->callback([args] {
    if (args->dataset.empty() == args->map.empty()) {
      std::cerr << "voxel flyover: give exactly one of --dataset DIR or --map COLOR.png:HEIGHT.png\n";
      throw CLI::RuntimeError(2);
    }
    const int code = run(*args);
    if (code != 0) throw CLI::RuntimeError(code);
  });
}

}  // namespace voxel
