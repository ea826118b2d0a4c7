#pragma once
// Flyover frames encoded as a video while they render (FFmpeg's libavcodec/libavformat):
// H.264 in MP4 (libx264), VP9 in WebM (libvpx-vp9), or GIF with a palette generated per frame.
// Frames go in one at a time in display order; nothing is buffered beyond the encoder's own
// look-ahead, so memory does not grow with the frame count.
//
// Frame k of the stream has presentation time k / fps seconds. fps is stored as the nearest
// rational with a denominator up to 1001000 (so 30000/1001 stays exact). GIF stores delays in
// centiseconds: its frame times are rounded to 1/100 s (the mean rate stays fps).
#include <cstddef>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "voxel/core/image.hpp"

namespace voxel {

enum class VideoFormat { mp4, webm, gif };

// "mp4", "webm", "gif" -> the format; anything else nullopt.
std::optional<VideoFormat> video_format_from_name(const std::string& name);
// From a file name's extension (.mp4, .webm, .gif, any case); throws Error(subject, ...) otherwise.
VideoFormat video_format_for_path(const std::string& path, const std::string& subject);
std::string video_format_name(VideoFormat format);
std::string video_mime_type(VideoFormat format);
// Whether this build's FFmpeg has the encoder and muxer of the format.
bool video_format_available(VideoFormat format);
// The formats available, by name (for error messages and the API document).
std::vector<std::string> available_video_formats();

struct VideoSettings {
  VideoFormat format = VideoFormat::mp4;
  int width = 0, height = 0;  // pixels, >= 1 (H.264 with an odd side is coded 4:4:4)
  double fps = 0;             // frames per second, > 0
  int threads = 0;            // encoder threads; 0: the encoder's choice
};

class VideoEncoder {
 public:
  using Sink = std::function<bool(const void* data, std::size_t size)>;
  // Writes to a file (created or truncated). Throws Error(subject, ...) naming the file or codec.
  VideoEncoder(const VideoSettings& settings, const std::string& path, const std::string& subject = "--video");
  // Streams to a sink (a non-seekable output: MP4 is written fragmented). The sink returning false
  // aborts: add()/finish() then throw Error("video", "aborted by the sink").
  VideoEncoder(const VideoSettings& settings, Sink sink);
  ~VideoEncoder();
  VideoEncoder(const VideoEncoder&) = delete;
  VideoEncoder& operator=(const VideoEncoder&) = delete;

  // Appends one frame (its size must be the settings' size).
  void add(const Image& frame);
  // Flushes the encoder and writes the trailer. Called once; the destructor only releases.
  void finish();
  int frames() const;

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

struct FlyoverPlan;
struct FrameRange;
struct FlyoverFrameOptions;
class Terrain;

// Renders the frames in `range` of a plan and streams them as one video to `sink` (the server's
// POST /v1/flyover?format=mp4|webm|gif). The sink returning false aborts with Error("video", ...);
// a frame stopped by `frames` throws RenderCancelled (flyover.hpp).
void write_flyover_video(const FlyoverPlan& plan, const Terrain& terrain, FrameRange range, VideoFormat format,
                         const VideoEncoder::Sink& sink, const FlyoverFrameOptions& frames);

}  // namespace voxel
