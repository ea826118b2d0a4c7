// GET /v1/render: parse, look up, ETag / 304, admission, render, encode.
#include <chrono>
#include <cmath>
#include <cstdio>

#include "camera_resolve.hpp"
#include "etag.hpp"
#include "http_error.hpp"
#include "router.hpp"
#include "voxel/render/png.hpp"
#include "voxel/render/render.hpp"

namespace voxel::server {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

std::string number(double v, const char* format = "%.17g") {
  char buf[40];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}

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
  return nlohmann::json{{"x", c.x}, {"y", c.y}, {"z", c.z}, {"heading", c.heading_deg},
                        {"convergence", v.convergence_deg}}.dump();
}

void handle_render(ServerContext& ctx, const httplib::Request& req, httplib::Response& res) {
  QueryReader query(req.params, req.target);
  RenderRequest request = parse_render_request(query, ctx.config.limits, ctx.defaults);
  auto dataset = ctx.catalog->get(request.dataset);

  std::string etag = strong_etag(request.canonical(), dataset->terrain->info().version, ctx.render_settings());
  res.set_header("ETag", etag);
  res.set_header("Cache-Control", "public, max-age=" + std::to_string(ctx.config.cache_max_age_s));
  if (req.has_header("If-None-Match") && if_none_match_matches(req.get_header_value("If-None-Match"), etag)) {
    res.status = 304;
    return;
  }

  ResolvedView view = resolve_view(request, *dataset);
  RenderOptions options;
  options.want_depth = request.depth;
  options.threads = ctx.config.render_threads;
  options.limits.max_pixels = ctx.config.limits.max_pixels;
  options.limits.max_side = std::max(ctx.config.limits.max_width, ctx.config.limits.max_height);
  options.limits.max_distance = ctx.config.limits.max_distance;

  auto permit = ctx.gate.try_enter();
  if (!permit) {
    ctx.metrics.count_rejected();
    res.set_header("Retry-After", "1");
    throw HttpError(503, "", "server busy: " + std::to_string(ctx.config.limits.max_concurrent_renders) +
                                 " renders running and the wait queue is full; retry after 1 s");
  }
  auto t_render = Clock::now();
  RenderOutput out = render(*dataset->terrain, view.camera, view.scene, quality_preset(request.quality), options);
  ctx.metrics.observe_render(seconds_since(t_render));
  permit.reset();  // encoding overlaps the next render

  auto t_encode = Clock::now();
  std::vector<std::uint8_t> png = request.depth ? encode_png(depth_codes(out.depth, view.camera.distance), ctx.png)
                                                : encode_png(out.image, ctx.png);
  double encode_s = seconds_since(t_encode);
  ctx.metrics.observe_encode(encode_s);

  res.set_header("X-Voxel-Camera", camera_header(view));
  res.set_header("X-Voxel-Render-Ms", number(out.stats.ms, "%.3f"));
  res.set_header("X-Voxel-Encode-Ms", number(encode_s * 1000, "%.3f"));
  if (request.depth) res.set_header("X-Voxel-Depth-Scale", number(view.camera.distance / 65534.0));
  res.set_content(reinterpret_cast<const char*>(png.data()), png.size(), "image/png");
}

}  // namespace

void add_render_routes(Router& router) {
  ServerContext& ctx = router.context();
  router.get("/v1/render", "/v1/render", [&ctx](const httplib::Request& req, httplib::Response& res) {
    handle_render(ctx, req, res);
  });
}

}  // namespace voxel::server
