// GET /v1/render: parse, negotiate the format, look up, ETag / 304, admission by lane, render
// (cancelled when the client goes away or the lane deadline passes), encode.
#include <algorithm>
#include <chrono>
#include <cmath>

#include "camera_resolve.hpp"
#include "client_watch.hpp"
#include "etag.hpp"
#include "http_error.hpp"
#include "overlay_request.hpp"
#include "router.hpp"
#include "voxel/codec/codec.hpp"
#include "voxel/codec/png.hpp"
#include "voxel/core/error.hpp"
#include "voxel/core/number_text.hpp"
#include "voxel/render/png.hpp"
#include "voxel/render/pose.hpp"
#include "voxel/render/render.hpp"

namespace voxel::server {
namespace {

using Clock = std::chrono::steady_clock;

// degrade: the tolerance of a render the full interactive lane would have refused, pixels (or 4x
// the request's own, when larger): flat and far ground in long steps (docs/api.md, Lanes).
constexpr double kDegradeTolerancePx = 32;

// Depth as 16-bit codes: code = round(d / distance * 65534), 65535 = sky (no terrain).
GreyImage depth_codes(const DepthImage& depth, double distance) {
  GreyImage g;
  g.width = depth.width;
  g.height = depth.height;
  g.bits = 16;
  g.value.resize(depth.depth.size());
  for (std::size_t i = 0; i < depth.depth.size(); ++i) {
    float d = depth.depth[i];
    g.value[i] = std::isfinite(d) ? std::uint16_t(std::lround(std::min(1.0, std::max(0.0, d / distance)) * 65534.0))
                                  : std::uint16_t(65535);
  }
  return g;
}

std::string camera_header(const ResolvedView& v) {
  const Camera& c = v.camera;
  return nlohmann::json{
      {"x", c.x}, {"y", c.y}, {"z", c.z}, {"heading", c.heading_deg}, {"convergence", v.convergence_deg}}
      .dump();
}

double ms_between(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}

// The image format: format= when given, else the first of png/jpeg/webp the Accept header admits,
// else the configured default.
void negotiate_format(ServerContext& ctx, const httplib::Request& req, httplib::Response& res, RenderRequest& r) {
  if (r.depth) return;
  if (!r.format) {
    res.set_header("Vary", "Accept");
    auto f = req.has_header("Accept") ? codec::format_from_accept(req.get_header_value("Accept")) : std::nullopt;
    // The config's loader admits only png, jpeg and webp.
    r.format = f ? f : codec::format_from_name(ctx.config.output.default_format);
  }
  if (r.format == codec::ImageFormat::jpeg && !r.image_quality) r.image_quality = ctx.config.output.jpeg_quality;
  if (r.format == codec::ImageFormat::webp && !r.image_quality) r.image_quality = ctx.config.output.webp_quality;
}

[[noreturn]] void refuse_busy(ServerContext& ctx, httplib::Response& res, const std::string& what) {
  ctx.metrics.count_rejected();
  res.set_header("Retry-After", "1");
  throw HttpError(503, "", "server busy: " + what + "; retry after 1 s");
}

void handle_render(ServerContext& ctx, const httplib::Request& req, httplib::Response& res) {
  const auto t_arrival = Clock::now();
  QueryReader query(req.params, req.target);
  RenderRequest request = parse_render_request(query, ctx.config.limits);
  negotiate_format(ctx, req, res, request);
  auto dataset = ctx.catalog->get(request.dataset);
  CostModel* model = nullptr;          // budget_ms: preset and tolerance from the models, before the ETag names them
  std::optional<double> predicted_ms;  // the model's time for the choice (X-Voxel-Predicted-Ms)
  if (request.budget_ms) {
    if (!request.has_quality) {  // no preset named: the budget picks it (voxel/render/budget.hpp)
      const BudgetChoice choice = choose_preset_and_tolerance(ctx.cost_models, request.dataset, request.width,
                                                              request.height, *request.budget_ms);
      request.quality = quality_preset(choice.preset);
      request.quality.tolerance = choice.tolerance;
      predicted_ms = choice.predicted_ms;
    }
    model = &ctx.cost_models.at(cost_model_key(request.dataset, request.width, request.height, request.quality.name));
    if (request.has_quality) {
      request.quality.tolerance = model->choose(*request.budget_ms);
      predicted_ms = model->predict(*request.quality.tolerance);
    }
  }

  // A budget paces the sweep by the clock (RenderOptions::pace_ms): its bytes depend on the
  // machine, not on the URL alone, so its tag is the bytes' own (set after encoding), not stored.
  const bool paced = request.budget_ms.has_value();
  std::string etag = strong_etag(request.canonical(), dataset->terrain->info().version, ctx.render_settings());
  if (!paced) {
    res.set_header("ETag", etag);
    res.set_header("Cache-Control", "public, max-age=" + std::to_string(ctx.config.cache_max_age_s));
    if (req.has_header("If-None-Match") && if_none_match_matches(req.get_header_value("If-None-Match"), etag)) {
      res.status = 304;
      return;
    }
  }

  ResolvedView view = resolve_view(request, *dataset, ctx.config.limits.max_distance);
  const overlay::Spec overlays = overlay_spec(request.overlays, *dataset, view.camera, ctx.config.output.font);
  const LaneConfig& lane = ctx.lane_config(request.quality);
  const auto deadline = t_arrival + std::chrono::milliseconds(lane.deadline_ms);
  RenderOptions options;
  options.want_depth = request.depth || overlays.any();  // labels and the scale bar read depth
  options.threads = lane.render_threads > 0 ? lane.render_threads : ctx.config.render_threads;
  options.limits = camera_limits(ctx.config.limits);
  options.deadline = deadline;
  // The heavy lane's renders yield the cores to interactive ones (low-priority workers).
  options.background = &lane == &ctx.config.lanes.heavy;
  options.pace_ms = request.budget_ms;
  auto watch = std::make_shared<ClientWatch>(req.local_addr, req.local_port, req.remote_addr, req.remote_port);
  options.cancelled = [watch] { return watch->gone(); };

  // The lane (by cost) first, then the server-wide count; queue time is both waits.
  const double cost = ServerContext::render_cost(request.quality, view.camera.width, view.camera.height);
  auto lane_permit = ctx.lane_gate(request.quality).try_enter(cost, deadline);
  const bool interactive = &lane == &ctx.config.lanes.interactive;
  if (!lane_permit && !(ctx.config.degrade && interactive))
    refuse_busy(ctx, res,
                std::string(interactive ? "the interactive" : "the heavy") + " lane (" + request.quality.name +
                    ") is full and its wait queue too");
  if (!lane_permit) {  // degrade: a coarser render now, past the lane (the server-wide gate still counts it)
    request.quality.tolerance = std::max(kDegradeTolerancePx, request.quality.tolerance.value_or(0) * 4);
    res.headers.erase("ETag");  // set_header adds: the tag and caching of the full render go
    res.headers.erase("Cache-Control");
    if (!paced)
      res.set_header("ETag", strong_etag(request.canonical(), dataset->terrain->info().version, ctx.render_settings()));
    res.set_header("Cache-Control", "no-store");  // not the URL's image: a later request gets the full one
    ctx.metrics.count_degraded();
  }
  auto permit = ctx.gate.try_enter(1, deadline);
  if (!permit)
    refuse_busy(
        ctx, res,
        std::to_string(ctx.config.limits.max_concurrent_renders) + " renders running and the wait queue is full");
  const auto t_render = Clock::now();
  const double queue_ms = ms_between(t_arrival, t_render);
  ctx.metrics.observe_queue(queue_ms / 1000);
  RenderOutput out;
  try {
    out = render(*dataset->terrain, view.camera, view.scene, request.quality, options);
  } catch (const RenderCancelled& e) {
    ctx.metrics.count_cancelled(e.deadline_passed);
    res.set_header("Retry-After", "1");
    if (e.deadline_passed)
      throw HttpError(504, "",
                      "render deadline of " + std::to_string(lane.deadline_ms) +
                          " ms passed (lanes deadline_ms); the render was stopped");
    throw HttpError(503, "", "the client went away; the render was stopped");
  }
  ctx.metrics.observe_render(out.stats.ms / 1000);
  // A paced render learns at the mean tolerance it swept with, and says the widest it used.
  if (paced) request.quality.tolerance = out.stats.tolerance_mean;
  if (model) model->observe(*request.quality.tolerance, out.stats.ms);
  const std::string tolerance = paced ? number_text(out.stats.tolerance_widest) : tolerance_text(request.quality);
  permit.reset();  // encoding overlaps the next render
  lane_permit.reset();
  std::vector<std::string> warnings = view_warnings(out.stats);
  if (overlays.any() && !request.depth) {
    try {
      const overlay::Geometry g =
          overlay::apply(out.image, *dataset->terrain, view.camera, view.scene, out.depth, overlays);
      warnings.insert(warnings.end(), g.warnings.begin(), g.warnings.end());
    } catch (const Error& e) {  // the configured font (output.font) is missing: the server's fault
      throw HttpError(500, "", std::string("overlay: ") + e.what());
    }
  }

  const auto t_encode = Clock::now();
  std::vector<std::uint8_t> bytes;
  const char* mime = "image/png";
  // The still's pose (docs/api.md): a function of the request, the dataset's version and the
  // server's version, which the ETag hashes, so equal ETags still mean equal bytes.
  const std::string pose =
      pose_json(request.dataset, dataset->terrain->info(), view.camera, view.scene, request.quality).dump();
  if (request.depth) {
    codec::PngOptions png = ctx.png;
    png.pose = pose;
    bytes = codec::encode_png(depth_codes(out.depth, view.camera.distance), png);
  } else {
    const codec::ImageFormat format = *request.format;
    codec::EncodeOptions eo;
    eo.png_encoder = ctx.png.encoder;
    eo.png_level = ctx.png.level;
    eo.quality = request.image_quality.value_or(85);
    eo.threads = options.threads;  // as many strips at once as the render had threads
    eo.pose = pose;
    bytes = codec::encode(out.image, format, eo);
    mime = codec::mime_type(format);
  }
  const double encode_ms = ms_between(t_encode, Clock::now());
  if (paced) {  // the bytes' own tag: equal tags still mean equal bytes
    res.set_header("ETag", strong_etag(std::string(bytes.begin(), bytes.end()), "", ""));
    res.headers.erase("Cache-Control");  // (degrade may have set it)
    res.set_header("Cache-Control", "no-store");
  }
  ctx.metrics.observe_encode(encode_ms / 1000);

  res.set_header("X-Voxel-Camera", camera_header(view));
  res.set_header("X-Voxel-Render-Ms", fixed_text(out.stats.ms, 3));
  res.set_header("X-Voxel-Queue-Ms", fixed_text(queue_ms, 3));
  res.set_header("X-Voxel-Encode-Ms", fixed_text(encode_ms, 3));
  res.set_header("X-Voxel-Tolerance", tolerance);
  res.set_header("X-Voxel-Quality", request.quality.name);  // the preset: budget_ms may have chosen it
  if (predicted_ms) res.set_header("X-Voxel-Predicted-Ms", fixed_text(*predicted_ms, 3));
  // A view that shows nothing is still a 200 (RFC 7234's miscellaneous warning, 199), one
  // header per warning (docs/api.md).
  for (const std::string& w : warnings) res.set_header("Warning", "199 voxel \"" + w + "\"");
  if (request.depth) res.set_header("X-Voxel-Depth-Scale", number_text(view.camera.distance / 65534.0));
  res.set_content(reinterpret_cast<const char*>(bytes.data()), bytes.size(), mime);
}

}  // namespace

void add_render_routes(Router& router) {
  ServerContext& ctx = router.context();
  router.get("/v1/render", "/v1/render",
             [&ctx](const httplib::Request& req, httplib::Response& res) { handle_render(ctx, req, res); });
}

}  // namespace voxel::server
