#pragma once
// Flyover paths (docs/flyover.md): a JSON spec of keyframes and render settings, interpolated
// into one camera per frame (frame k at time k / fps), rendered as PNG frames.
// Errors in a spec are voxel::Error whose subject is the JSON pointer of the field ("/keyframes/1/t").
//
// Units: times in seconds; keyframe x, y in level-0 cells (camera contract); lat, lon in degrees
// (WGS 84); alt, clearance and smoothing in metres; speed in metres per second; render.distance
// and render.fog in cells (as Camera.distance and Scene.fog_distance); angles in degrees.
#include <chrono>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "voxel/codec/png.hpp"
#include "voxel/core/image.hpp"
#include "voxel/overlay/overlay.hpp"
#include "voxel/render/camera.hpp"
#include "voxel/render/quality.hpp"
#include "voxel/render/render.hpp"
#include "voxel/render/terrain.hpp"

namespace voxel {

class GeoRef;

struct FlyoverLimits {
  int max_frames = 10000;
  std::int64_t max_pixels_per_frame = std::int64_t(3840) * 2160;
  // The overlays' font: the spec's render.font where spec_font (voxel flyover: the user's own
  // files), else refused naming /render/font (the server: a client names no file of the server's);
  // default_font when the spec gives none (the server: its output.font).
  bool spec_font = true;
  std::string default_font = overlay::kDefaultFont;
};

struct FrameRange {
  int first = 0, last = -1;  // inclusive; last == -1: to the end
};

struct FlyoverFrame {
  int index = 0;
  double t = 0;                    // seconds: index / fps
  Camera camera;                   // z in cells (with the scene's vertical exaggeration)
  double alt_m = 0;                // camera altitude above the height datum, metres
  double ground_m = 0;             // bilinear ground height under the camera, metres (NaN off the map)
  std::optional<double> lat, lon;  // set for geographic paths
  std::string hash;                // identifies this frame's image: camera + scene + quality + dataset
  double convergence_deg = 0;      // grid convergence at the camera (the north arrow), 0 without a georef
};

struct ContactSheetSettings {
  int count = 12;  // frames shown (evenly spaced over the rendered range); 0: no sheet
  int columns = 4;
  int thumb_width = 320;  // pixels per thumbnail (height follows the frame's aspect)
};

struct FlyoverPlan {
  nlohmann::json spec;  // the spec as given (normalised)
  Quality quality;
  Scene scene;
  std::vector<FlyoverFrame> frames;
  std::string settings_hash;           // identifies spec + dataset version: frames on disk are reused only if equal
  double fps = 0;                      // frames per second (derived when the spec gives a frame count)
  double duration = 0;                 // seconds from the first to the last keyframe
  std::vector<double> keyframe_times;  // seconds (given, or derived from speed)
  ContactSheetSettings contact_sheet;
  codec::PngOptions png;  // frame encoding (spec "png_level", default 1: encoding dominates otherwise)
  std::string dataset_name, dataset_version;
  // Labels (in cells), north arrow, scale bar, title of the spec's render (issue 29), drawn on
  // every frame with that frame's convergence.
  overlay::Spec overlays;
};

// A flyover video's rate: the spec's fps, which must be a standard rate (kMinVideoFps to
// kMaxVideoFps; else Error("/fps")), or kStandardVideoFps when the spec gives only frame_count
// (the video then lasts frame_count / kStandardVideoFps seconds: the path's times only space the
// cameras). A slideshow of a few frames a second is not a video.
constexpr double kMinVideoFps = 24, kMaxVideoFps = 60, kStandardVideoFps = 30;
double flyover_video_fps(const FlyoverPlan& plan);

// Parses spec text; a text that is not JSON throws Error(subject, "is not JSON: ... at byte N").
nlohmann::json parse_flyover_json(const std::string& text, const std::string& subject);

// Parses and validates a spec against a terrain (keyframes on a non-periodic map must lie on it);
// georef may be null (then geographic keyframes are an error naming their pointer).
// Every error is thrown here, before any frame renders.
FlyoverPlan plan_flyover(const nlohmann::json& spec, const Terrain& terrain, const GeoRef* georef,
                         const FlyoverLimits& limits = {});

// The camera of the same path at arbitrary times (seconds, clamped to [0, duration]); frames of
// plan_flyover are this at t = k / fps. For tests and previews.
std::vector<FlyoverFrame> sample_flyover_path(const nlohmann::json& spec, const Terrain& terrain, const GeoRef* georef,
                                              const std::vector<double>& times, const FlyoverLimits& limits = {});

// "A-B" (inclusive, 0-based) or "A" checked against the frame count; throws Error("frames").
FrameRange parse_frame_range(const std::string& text, int frame_count);
// A range with last == -1 resolved to frame_count - 1 (checked: throws Error("frames")).
FrameRange resolve_frame_range(FrameRange range, int frame_count);

// File name of frame k: "frame_00000.png" (at least five digits).
std::string flyover_frame_name(int index);

// Renders frame `index` of the plan (deterministic: the same image alone or within a run).
RenderOutput render_flyover_frame(const FlyoverPlan& plan, const Terrain& terrain, int index, int threads = 0);

// What a run knows of a rendered frame: its render time (negative: unknown) and its view's
// warnings (voxel::view_warnings: "camera below the terrain", "no terrain in view"; unset: unknown,
// a record of an older run).
struct FrameRecord {
  double render_ms = -1;
  std::optional<std::vector<std::string>> warnings;
  bool has_png = true;  // false: not on disk (a video-only run, or outside the range): "file" is null
};
FrameRecord frame_record(const RenderOutput& out);

// How the frames of a streamed flyover render: `render` as for one render (threads, background
// priority, cancelled()); frame_deadline > 0 gives each frame that long from its start, past which
// render() throws RenderCancelled. Cancellation is checked inside a frame, not only between frames.
struct FlyoverFrameOptions {
  RenderOptions render;
  std::chrono::milliseconds frame_deadline{0};
};
RenderOutput render_flyover_frame(const FlyoverPlan& plan, const Terrain& terrain, int index,
                                  const FlyoverFrameOptions& options);

// A frame's pose (voxel/render/pose.hpp): what its PNG carries and frames.json lists.
nlohmann::json flyover_frame_pose(const FlyoverPlan& plan, int index);
// The frame encoding of plan.png with the frame's pose in the PNG.
codec::PngOptions flyover_frame_png(const FlyoverPlan& plan, int index);

// frames.json for the given frames: settings, then per frame its camera, pose, render time,
// warnings and hash. records[i] belongs to frames[i]; unknown values are written as null.
nlohmann::json flyover_frames_json(const FlyoverPlan& plan, const std::vector<int>& frames,
                                   const std::vector<FrameRecord>& records);

// A grid of thumbnails of `images` (row-major, settings.columns per row), with a grey gutter.
Image make_contact_sheet(const std::vector<Image>& images, const ContactSheetSettings& settings);
// Which frame indices of [range.first, range.last] a contact sheet of `count` shows (evenly spaced,
// first and last included).
std::vector<int> contact_sheet_frames(FrameRange range, int count);

// Streams a ZIP (frame_00000.png ..., frames.json) of the frames in `range` to `sink`;
// sink returns false to abort (client gone): then it throws Error("zip", "aborted by the sink").
// Before each frame is rendered the sink is called with size 0 (a probe: nothing to write).
// A frame stopped by `frames` (RenderCancelled) ends the stream: the exception propagates and
// nothing more reaches the sink.
void write_flyover_zip(const FlyoverPlan& plan, const Terrain& terrain, FrameRange range,
                       const std::function<bool(const void* data, std::size_t size)>& sink,
                       const FlyoverFrameOptions& frames = {});

// Rendering into a folder with resume (what `voxel flyover` does).
struct FlyoverRunOptions {
  std::string out_dir;
  FrameRange range;
  int threads = 0;  // per frame render; 0: every core
  std::string contact_sheet_name = "contact.png";
  // Called after each frame of the range (rendered or kept): done, total, kept.
  std::function<void(int done, int total, bool kept)> on_frame;
  // false: no PNG frames (and no resume): each frame only goes to on_image (a video).
  bool write_pngs = true;
  // Called with every frame of the range in order (rendered, or read back when kept), on the
  // writer thread, one at a time: what a video encoder needs. An exception stops the run.
  std::function<void(int index, const Image& image)> on_image;
};

struct FlyoverRunResult {
  int rendered = 0, kept = 0;
  double render_ms_total = 0;                        // sum of the rendered frames' render times
  double wall_s = 0;                                 // whole run, including PNG encoding and writing
  std::string frames_json_path, contact_sheet_path;  // contact path empty when no sheet
};

// Writes frame_NNNNN.png for the range into out_dir (created if missing), keeping frames already
// there whose hash (in frames.json or the progress log .flyover-progress.jsonl) equals the plan's;
// then frames.json (every frame of this plan present in the folder) and the contact sheet.
FlyoverRunResult run_flyover_to_dir(const FlyoverPlan& plan, const Terrain& terrain, const FlyoverRunOptions& options);

}  // namespace voxel
