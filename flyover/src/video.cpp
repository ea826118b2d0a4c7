// Video output through FFmpeg's libraries (Debian 12: FFmpeg 5.1). One encoder, one stream;
// RGB frames are converted with libswscale (YUV 4:2:0, or 4:4:4 for H.264 with an odd side,
// which 4:2:0 cannot code) or quantised to a per-frame palette (GIF, gif_palette.hpp).
extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/imgutils.h>
#include <libavutil/opt.h>
#include <libswscale/swscale.h>
}

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>

#include "gif_palette.hpp"
#include "voxel/core/error.hpp"
#include "voxel/flyover/video.hpp"

namespace voxel {

namespace {

struct FormatInfo {
  VideoFormat format;
  const char* name;
  const char* muxer;
  const char* encoder;
  const char* mime;
};

constexpr FormatInfo kFormats[] = {
    {VideoFormat::mp4, "mp4", "mp4", "libx264", "video/mp4"},
    {VideoFormat::webm, "webm", "webm", "libvpx-vp9", "video/webm"},
    {VideoFormat::gif, "gif", "gif", "gif", "image/gif"},
};

const FormatInfo& info(VideoFormat f) {
  for (const auto& i : kFormats)
    if (i.format == f) return i;
  return kFormats[0];
}

std::string av_message(int code) {
  char buf[AV_ERROR_MAX_STRING_SIZE] = {};
  av_strerror(code, buf, sizeof buf);
  return buf;
}

}  // namespace

std::optional<VideoFormat> video_format_from_name(const std::string& name) {
  for (const auto& i : kFormats)
    if (name == i.name) return i.format;
  return std::nullopt;
}

VideoFormat video_format_for_path(const std::string& path, const std::string& subject) {
  const auto dot = path.find_last_of('.');
  std::string ext = dot == std::string::npos ? "" : path.substr(dot + 1);
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  if (auto f = video_format_from_name(ext)) return *f;
  throw Error(subject, path + " has no video extension: use .mp4 (H.264), .webm (VP9) or .gif");
}

std::string video_format_name(VideoFormat format) { return info(format).name; }
std::string video_mime_type(VideoFormat format) { return info(format).mime; }

bool video_format_available(VideoFormat format) {
  const FormatInfo& i = info(format);
  return avcodec_find_encoder_by_name(i.encoder) && av_guess_format(i.muxer, nullptr, nullptr);
}

std::vector<std::string> available_video_formats() {
  std::vector<std::string> out;
  for (const auto& i : kFormats)
    if (video_format_available(i.format)) out.push_back(i.name);
  return out;
}

struct VideoEncoder::Impl {
  VideoSettings settings;
  std::string subject;
  Sink sink;
  bool aborted = false, finished = false;
  bool header_written = false, trailer_written = false;
  AVFormatContext* fmt = nullptr;
  AVCodecContext* codec = nullptr;
  AVStream* stream = nullptr;
  AVFrame* frame = nullptr;
  AVPacket* packet = nullptr;
  SwsContext* sws = nullptr;
  unsigned char* io_buffer = nullptr;  // owned by the AVIOContext once allocated
  bool custom_io = false;
  int count = 0;

  [[noreturn]] void fail(const std::string& what, int code) {
    if (aborted) throw Error("video", "aborted by the sink (client gone) while " + what);
    throw Error(subject, what + " failed: " + av_message(code));
  }
  void check(int code, const std::string& what) {
    if (code < 0) fail(what, code);
  }

  static int write_packet(void* opaque, std::uint8_t* buf, int size) {
    auto* self = static_cast<Impl*>(opaque);
    if (self->aborted || !self->sink(buf, std::size_t(size))) {
      self->aborted = true;
      return AVERROR(EPIPE);
    }
    return size;
  }

  void open(const std::string* path) {
    // FFmpeg logs per-encode statistics at info level to stderr; errors come back as codes here.
    av_log_set_level(AV_LOG_ERROR);
    const FormatInfo& fi = info(settings.format);
    if (settings.width < 1 || settings.height < 1)
      throw Error(subject, "frame size " + std::to_string(settings.width) + "x" + std::to_string(settings.height) +
                               " is not a size");
    if (!(settings.fps > 0) || !std::isfinite(settings.fps))
      throw Error(subject, "frame rate " + std::to_string(settings.fps) + " must be > 0");
    const AVCodec* enc = avcodec_find_encoder_by_name(fi.encoder);
    if (!enc) throw Error(subject, std::string("this build's FFmpeg has no ") + fi.encoder + " encoder for " + fi.name);
    check(avformat_alloc_output_context2(&fmt, nullptr, fi.muxer, path ? path->c_str() : nullptr), "the muxer");
    codec = avcodec_alloc_context3(enc);
    if (!codec) throw Error(subject, "cannot allocate the encoder");
    const AVRational rate = av_d2q(settings.fps, 1001000);
    codec->width = settings.width;
    codec->height = settings.height;
    codec->framerate = rate;
    codec->time_base = av_inv_q(rate);
    codec->thread_count = settings.threads;
    const bool odd = settings.width % 2 || settings.height % 2;
    switch (settings.format) {
      case VideoFormat::mp4:
        codec->pix_fmt = odd ? AV_PIX_FMT_YUV444P : AV_PIX_FMT_YUV420P;
        codec->gop_size = std::max(1, int(std::lround(settings.fps * 2)));  // a key frame every 2 s
        av_opt_set(codec->priv_data, "preset", "veryfast", 0);
        av_opt_set(codec->priv_data, "crf", "20", 0);
        break;
      case VideoFormat::webm:
        codec->pix_fmt = AV_PIX_FMT_YUV420P;
        codec->gop_size = std::max(1, int(std::lround(settings.fps * 2)));
        codec->bit_rate = 0;  // constant quality
        av_opt_set(codec->priv_data, "crf", "32", 0);
        av_opt_set(codec->priv_data, "deadline", "realtime", 0);
        av_opt_set(codec->priv_data, "cpu-used", "8", 0);
        av_opt_set(codec->priv_data, "row-mt", "1", 0);
        break;
      case VideoFormat::gif:
        codec->pix_fmt = AV_PIX_FMT_PAL8;
        break;
    }
    if (fmt->oformat->flags & AVFMT_GLOBALHEADER) codec->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
    check(avcodec_open2(codec, enc, nullptr), std::string("opening the ") + fi.encoder + " encoder");
    stream = avformat_new_stream(fmt, nullptr);
    if (!stream) throw Error(subject, "cannot add a stream");
    check(avcodec_parameters_from_context(stream->codecpar, codec), "the stream parameters");
    stream->time_base = codec->time_base;
    stream->avg_frame_rate = rate;
    stream->r_frame_rate = rate;

    if (path) {
      check(avio_open(&fmt->pb, path->c_str(), AVIO_FLAG_WRITE), "opening " + *path);
    } else {
      constexpr int kBuffer = 64 * 1024;
      io_buffer = static_cast<unsigned char*>(av_malloc(kBuffer));
      fmt->pb = avio_alloc_context(io_buffer, kBuffer, 1, this, nullptr, &Impl::write_packet, nullptr);
      if (!fmt->pb) throw Error(subject, "cannot allocate the output");
      io_buffer = nullptr;
      fmt->pb->seekable = 0;
      custom_io = true;
    }
    AVDictionary* options = nullptr;
    // A non-seekable MP4 cannot have its index written at the end: fragments carry it instead.
    if (!path && settings.format == VideoFormat::mp4)
      av_dict_set(&options, "movflags", "frag_keyframe+empty_moov+default_base_moof", 0);
    const int header = avformat_write_header(fmt, &options);
    av_dict_free(&options);
    check(header, "writing the header");
    header_written = true;

    frame = av_frame_alloc();
    packet = av_packet_alloc();
    if (!frame || !packet) throw Error(subject, "cannot allocate a frame");
    frame->format = codec->pix_fmt;
    frame->width = settings.width;
    frame->height = settings.height;
    check(av_frame_get_buffer(frame, 0), "allocating a frame");
    if (settings.format != VideoFormat::gif) {
      sws = sws_getContext(settings.width, settings.height, AV_PIX_FMT_RGB24, settings.width, settings.height,
                           codec->pix_fmt, SWS_BICUBIC, nullptr, nullptr, nullptr);
      if (!sws) throw Error(subject, "cannot set up the colour conversion");
    }
  }

  void drain() {
    for (;;) {
      const int r = avcodec_receive_packet(codec, packet);
      if (r == AVERROR(EAGAIN) || r == AVERROR_EOF) return;
      check(r, "encoding");
      av_packet_rescale_ts(packet, codec->time_base, stream->time_base);
      packet->stream_index = stream->index;
      check(av_interleaved_write_frame(fmt, packet), "writing a frame");
    }
  }

  void add(const Image& image) {
    if (finished) throw Error(subject, "a frame added after finish()");
    if (image.width != settings.width || image.height != settings.height)
      throw Error(subject, "frame " + std::to_string(count) + " is " + std::to_string(image.width) + "x" +
                               std::to_string(image.height) + ", the video " + std::to_string(settings.width) + "x" +
                               std::to_string(settings.height));
    check(av_frame_make_writable(frame), "a writable frame");
    if (settings.format == VideoFormat::gif) {
      const flyover::PalettedImage p = flyover::quantize_median_cut(image);
      for (int r = 0; r < image.height; ++r)
        std::memcpy(frame->data[0] + std::ptrdiff_t(r) * frame->linesize[0],
                    p.index.data() + std::size_t(r) * std::size_t(image.width), std::size_t(image.width));
      std::memcpy(frame->data[1], p.palette.data(), AVPALETTE_SIZE);
    } else {
      const std::uint8_t* src[1] = {image.rgb.data()};
      const int stride[1] = {3 * image.width};
      sws_scale(sws, src, stride, 0, image.height, frame->data, frame->linesize);
    }
    frame->pts = count++;
    check(avcodec_send_frame(codec, frame), "encoding");
    drain();
  }

  void finish() {
    if (finished) return;
    finished = true;
    check(avcodec_send_frame(codec, nullptr), "flushing the encoder");
    drain();
    trailer_written = true;
    check(av_write_trailer(fmt), "writing the trailer");
    if (custom_io) avio_flush(fmt->pb);
    if (aborted) throw Error("video", "aborted by the sink (client gone) while writing the trailer");
  }

  ~Impl() {
    // A video given up half way (a failed frame, a sink that stopped) still gets its trailer call:
    // that is where a muxer frees what it holds (the GIF muxer keeps the previous frame's packet).
    // The sink is not called again.
    if (header_written && !trailer_written) {
      aborted = true;
      av_write_trailer(fmt);
    }
    sws_freeContext(sws);
    av_packet_free(&packet);
    av_frame_free(&frame);
    avcodec_free_context(&codec);
    if (fmt) {
      if (custom_io) {
        if (fmt->pb) av_freep(&fmt->pb->buffer);
        avio_context_free(&fmt->pb);
      } else if (fmt->pb) {
        avio_closep(&fmt->pb);
      }
      avformat_free_context(fmt);
    }
    av_free(io_buffer);
  }
};

VideoEncoder::VideoEncoder(const VideoSettings& settings, const std::string& path, const std::string& subject)
    : impl_(std::make_unique<Impl>()) {
  impl_->settings = settings;
  impl_->subject = subject;
  impl_->open(&path);
}

VideoEncoder::VideoEncoder(const VideoSettings& settings, Sink sink) : impl_(std::make_unique<Impl>()) {
  impl_->settings = settings;
  impl_->subject = "video";
  impl_->sink = std::move(sink);
  impl_->open(nullptr);
}

VideoEncoder::~VideoEncoder() = default;
void VideoEncoder::add(const Image& frame) { impl_->add(frame); }
void VideoEncoder::finish() { impl_->finish(); }
int VideoEncoder::frames() const { return impl_->count; }

}  // namespace voxel
