// POST /v1/flyover?dataset=NAME[&frames=A-B][&format=zip|mp4|webm|gif]: a flyover spec (JSON body, docs/flyover.md) in,
// a streamed ZIP of PNG frames (or one video) out. The body is bounded in size and in time; the frame count and
// frame size by the limits; the whole stream holds the heavy lane by the cost of one frame.
#include <chrono>

#include "client_watch.hpp"
#include "http_error.hpp"
#include "http_front.hpp"
#include "router.hpp"
#include "voxel/flyover/flyover.hpp"
#include "voxel/flyover/video.hpp"
#include "voxel/render/quality.hpp"

namespace voxel::server {
namespace {

using Clock = std::chrono::steady_clock;

// Reads the body, refusing more than max_bytes (413) or slower than timeout (408).
std::string read_body(const httplib::ContentReader& reader, const httplib::Response& res, std::int64_t max_bytes,
                      std::chrono::milliseconds timeout) {
  std::string body;
  auto deadline = Clock::now() + timeout;
  bool too_large = false, too_slow = false;
  bool ok = reader([&](const char* data, std::size_t n) {
    if (std::int64_t(body.size() + n) > max_bytes) return !(too_large = true);
    if (Clock::now() > deadline) return !(too_slow = true);
    body.append(data, n);
    return true;
  });
  // httplib itself refuses a body longer than the payload limit (it sets 413 and stops reading).
  if (too_large || res.status == 413)
    throw HttpError(413, "body", "request body exceeds the server limit max_body_bytes = " + std::to_string(max_bytes));
  if (too_slow)
    throw HttpError(408, "body", "request body did not arrive within " + std::to_string(timeout.count()) + " ms");
  // The front fails reads past its own body deadline (a little after this one).
  if (!ok && Clock::now() > deadline)
    throw HttpError(408, "body", "request body did not arrive within " + std::to_string(timeout.count()) + " ms");
  if (!ok) throw HttpError(400, "body", "request body could not be read");
  return body;
}

void handle_flyover(ServerContext& ctx, const httplib::Request& req, httplib::Response& res,
                    const httplib::ContentReader& reader) {
  const auto t_arrival = Clock::now();
  QueryReader query(req.params, req.target);
  std::string name = query.required_text("dataset");
  auto frames_text = query.text("frames");
  const std::string format_name = query.text("format").value_or("zip");
  query.refuse_unknown();
  std::optional<VideoFormat> video = video_format_from_name(format_name);
  if (format_name != "zip" && (!video || !video_format_available(*video)))
    throw HttpError(
        400, "format", "'" + format_name + "' is not one of zip, mp4, webm, gif (those this build can encode: " + [] {
          std::string s;
          for (auto& f : available_video_formats()) s += " " + f;
          return s;
        }() + ")");
  auto dataset = ctx.catalog->get(name);

  std::string body =
      read_body(reader, res, ctx.config.limits.max_body_bytes, std::chrono::milliseconds(ctx.config.timeouts.body_ms));
  nlohmann::json spec;
  try {
    spec = nlohmann::json::parse(body);
  } catch (const nlohmann::json::parse_error& e) {
    throw HttpError(400, "body", std::string("not valid JSON: ") + e.what());
  }

  // The path may be longer than the server's frame limit: the limit counts the frames asked
  // (frames=A-B), so planning takes the library's own cap and the range is checked below.
  FlyoverLimits limits;
  limits.max_pixels_per_frame = ctx.config.limits.max_flyover_pixels;
  limits.spec_font = false;  // overlays in the server's font, output.font
  limits.default_font = ctx.config.output.font;
  auto plan = std::make_shared<FlyoverPlan>([&] {
    std::unique_lock<std::mutex> lock;
    if (dataset->georef) {
      crs_of(*dataset);
      lock = std::unique_lock(dataset->georef_mutex);
    }
    return plan_flyover(spec, *dataset->terrain, dataset->georef ? &*dataset->georef : nullptr, limits);
  }());
  const int count = int(plan->frames.size());
  const FrameRange range = frames_text ? parse_frame_range(*frames_text, count) : FrameRange{0, count - 1};
  const int asked = range.last - range.first + 1;
  const int max_frames = ctx.config.limits.max_flyover_frames;
  if (asked > max_frames)
    throw HttpError(413, frames_text ? "frames" : "body",
                    std::to_string(asked) + " frames asked (" +
                        (frames_text ? "frames=" + *frames_text : "the whole path") + ", of " + std::to_string(count) +
                        ") exceed the server limit max_flyover_frames = " + std::to_string(max_frames) +
                        "; ask for fewer with frames=A-B");
  for (int i = range.first; i <= range.last; ++i)
    if (plan->frames[i].camera.distance > ctx.config.limits.max_distance)
      throw HttpError(
          413, "/render/distance",
          "exceeds the server limit max_distance = " + std::to_string(ctx.config.limits.max_distance) + " cells");
  if (video) flyover_video_fps(*plan);  // a spec's fps that is no video rate: 400 before streaming
  if (current_client_gone()) throw HttpError(499, "", "client closed the connection while the flyover was planned");

  // The heavy lane by the cost of one frame (frames render one at a time), waiting at most until
  // the lane's deadline; every frame at the lane's priority (background workers) and within the
  // lane's deadline; the client's leaving or a drain stops a frame mid-render.
  const LaneConfig& lane = ctx.config.lanes.heavy;
  const Camera& shape = plan->frames.front().camera;
  const double cost = ServerContext::render_cost(plan->quality, shape.width, shape.height);
  std::shared_ptr<RenderGate::Permit> permit =
      ctx.heavy.try_enter(cost, t_arrival + std::chrono::milliseconds(lane.deadline_ms));
  if (!permit) {
    ctx.metrics.count_rejected();
    res.set_header("Retry-After", "1");
    throw HttpError(503, "", "server busy: the heavy lane is full and its wait queue too; retry after 1 s");
  }
  auto watch = std::make_shared<ClientWatch>(req.local_addr, req.local_port, req.remote_addr, req.remote_port);
  FlyoverFrameOptions frames;
  frames.render.threads = lane.render_threads > 0 ? lane.render_threads : ctx.config.render_threads;
  frames.render.limits = camera_limits(ctx.config.limits);
  frames.render.background = true;
  frames.render.cancelled = [watch, &ctx] { return ctx.cut_streams.load() || watch->gone(); };
  frames.frame_deadline = std::chrono::milliseconds(lane.deadline_ms);
  // A frame stopped (deadline, client gone, drain) is counted, and the stream ends without its
  // terminating chunk: the client sees it cut.
  auto stream = [permit, &ctx](const std::function<void()>& write) {
    try {
      write();
    } catch (const RenderCancelled& e) {
      ctx.metrics.count_cancelled(e.deadline_passed);
      stream_cut_status() = e.deadline_passed ? 504 : ctx.cut_streams ? 503 : 499;
      return false;
    } catch (const std::exception&) {
      stream_cut_status() = ctx.cut_streams ? 503 : current_client_gone() ? 499 : 500;
      return false;  // headers are gone: abort the stream
    }
    return true;
  };
  res.set_header("Content-Disposition", "attachment; filename=\"flyover." + format_name + "\"");
  res.set_header("X-Voxel-Frames", std::to_string(count));
  res.set_header("X-Voxel-Tolerance", tolerance_text(plan->quality));  // every frame's
  if (video) {
    res.set_chunked_content_provider(video_mime_type(*video), [plan, dataset, range, frames, stream, format = *video](
                                                                  std::size_t, httplib::DataSink& sink) {
      if (!stream([&] {
            write_flyover_video(
                *plan, *dataset->terrain, range, format,
                [&](const void* data, std::size_t n) { return sink.write(static_cast<const char*>(data), n); }, frames);
          }))
        return false;
      sink.done();
      return true;
    });
    return;
  }
  res.set_chunked_content_provider("application/zip",
                                   [plan, dataset, range, frames, stream, &ctx](std::size_t, httplib::DataSink& sink) {
                                     // Before each frame and each 64 KiB block: is the client still there, is a drain
                                     // ending?
                                     if (!stream([&] {
                                           write_flyover_zip(
                                               *plan, *dataset->terrain, range,
                                               [&](const void* data, std::size_t n) {
                                                 if (ctx.cut_streams || current_client_gone()) return false;
                                                 return n == 0 || sink.write(static_cast<const char*>(data), n);
                                               },
                                               frames);
                                         }))
                                       return false;
                                     sink.done();
                                     return true;
                                   });
}

}  // namespace

void add_flyover_routes(Router& router) {
  ServerContext& ctx = router.context();
  router.post_streaming("/v1/flyover", "/v1/flyover",
                        [&ctx](const httplib::Request& req, httplib::Response& res, const httplib::ContentReader& r) {
                          handle_flyover(ctx, req, res, r);
                        });
}

}  // namespace voxel::server
