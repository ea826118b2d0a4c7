// RenderServer: the httplib server, its limits and timeouts, logs and metrics per request.
#include "voxel/server/server.hpp"

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <mutex>
#include <optional>
#include <ostream>
#include <thread>

#include "cors.hpp"
#include "descriptor_budget.hpp"
#include "http_front.hpp"
#include "idle_trim.hpp"
#include "listen_urls.hpp"
#include "router.hpp"
#include "voxel/core/error.hpp"
#include "voxel/overlay/overlay.hpp"

namespace voxel {

using namespace voxel::server;

namespace {

using Clock = std::chrono::steady_clock;

// When the request on this thread reached routing (headers read); unset for requests httplib
// refused before routing (malformed, too long).
std::optional<Clock::time_point>& request_start() {
  thread_local std::optional<Clock::time_point> start;
  return start;
}

// config.instance, or host:port (port: the one bound, once bind() knows it).
std::string default_instance(const ServerConfig& c, int port) {
  if (!c.instance.empty()) return c.instance;
  char host[256] = {0};
  if (gethostname(host, sizeof host - 1) != 0) std::snprintf(host, sizeof host, "voxel");
  return std::string(host) + ":" + std::to_string(port);
}

std::string default_error_message(const httplib::Request& req, int status) {
  switch (status) {
    case 404:
      return "no route " + req.method + " " + req.path;
    case 413:
      return "request body over the server limit max_body_bytes";
    case 414:
      return "request URI too long";
    case 408:
      return "request timed out";
    case 400:
      return "malformed request";
    default:
      return "HTTP status " + std::to_string(status);
  }
}

// The front's limits; lowers c's connection cap to what RLIMIT_NOFILE can hold (a notice).
FrontLimits front_limits(ServerConfig& c) {
  std::string notice;
  c.limits.max_connections = fit_connections_to_descriptors(c.limits.max_connections, notice);
  if (!notice.empty()) c.notices.push_back(notice);
  FrontLimits f;
  f.workers = c.threads;
  f.max_head_bytes = std::size_t(c.limits.max_header_bytes);
  f.head_ms = c.timeouts.read_s * 1000;
  f.read_ms = c.timeouts.read_s * 1000;
  f.write_ms = c.timeouts.write_s * 1000;
  f.keep_alive_ms = c.timeouts.keep_alive_s * 1000;
  f.body_ms = c.timeouts.body_ms;
  f.max_body_bytes = c.limits.max_body_bytes;
  f.max_connections = c.limits.max_connections;
  f.max_connections_per_client = c.limits.max_connections_per_client;
  return f;
}

}  // namespace

struct RenderServer::Impl {
  ServerContext ctx;
  FrontServer http;
  Router router;
  int port = -1;
  // After stop(): streams (flyover ZIPs) are cut when 80% of drain_s has passed, so that the
  // drain ends within drain_s and the process exits 0.
  std::mutex drain_mutex;
  std::condition_variable drain_cv;
  bool served = false;
  std::thread drain_timer;
  // Freed memory back to the OS after 1 s without a request (issue 31, docs/hardening.md).
  IdleTrim idle_trim{std::chrono::milliseconds(1000)};

  Impl(ServerConfig config, std::ostream* log)
      : ctx(config, default_instance(config, config.port), log), http(front_limits(ctx.config)), router(http, ctx) {
    // The overlays' font is the server's (GET /v1/render and POST /v1/flyover name none): a
    // missing or unreadable one is a bad config, refused at start, not a 500 on the first label.
    try {
      overlay::check_font(ctx.config.output.font);
    } catch (const Error& e) {
      throw Error("output.font", e.what());
    }
    configure();
    for (const std::string& notice : ctx.config.notices) ctx.logger.log(LogLevel::warn, {{"msg", notice}});
    add_render_routes(router);
    add_dataset_view_routes(router);
    add_tile_routes(router);
    add_dataset_routes(router);
    add_flyover_routes(router);
    add_ops_routes(router);
    add_openapi_route(router);
    add_viewer_routes(router);
    add_docs_routes(router);
    add_maplibre_routes(router);
    add_cors_preflight(router, http);
  }

  // The instance name in every response's headers and in the log.
  void apply_instance(std::string instance) {
    ctx.instance = std::move(instance);
    ctx.logger.set_instance(ctx.instance);
    // Access-Control-Allow-Origin is apply_cors's alone (cors.allowed_origins), on every reply.
    httplib::Headers defaults = {
        {"X-Voxel-Instance", ctx.instance},
        {"Access-Control-Expose-Headers",
         "ETag, X-Voxel-Camera, X-Voxel-Render-Ms, X-Voxel-Queue-Ms, X-Voxel-Encode-Ms, "
         "X-Voxel-Depth-Scale, X-Voxel-Tolerance, X-Voxel-Quality, X-Voxel-Predicted-Ms, X-Voxel-Instance, Warning"}};
    http.set_default_headers(defaults);
    http.early_reply_headers = defaults;
  }

  void configure() {
    // Timeouts, keep-alive, body and header limits are the front's (http_front.hpp).
    apply_instance(ctx.instance);
    // Replies the front gives before any route (431, 413, 408, 503 over the connection caps).
    http.on_early_reply = [this](const EarlyReply& r) {
      ctx.metrics.observe_request("unmatched", r.status, 0);
      ctx.logger.log(
          LogLevel::warn,
          {{"msg", "request refused by the front"}, {"status", r.status}, {"remote", r.remote}, {"error", r.message}});
    };
    http.early_reply_hook = [this](const httplib::Request& req, httplib::Response& res) {
      apply_cors(ctx.config.cors, req, res);
    };
    http.on_warning = [this](const std::string& message) { ctx.logger.log(LogLevel::warn, {{"msg", message}}); };
    http.set_pre_routing_handler([](const httplib::Request&, httplib::Response&) {
      request_start() = Clock::now();
      current_route() = "unmatched";
      return httplib::Server::HandlerResponse::Unhandled;
    });
    // Every error without a body (unknown route, body too large, ...) becomes the JSON error.
    http.set_error_handler(
        httplib::Server::HandlerWithResponse([](const httplib::Request& req, httplib::Response& res) {
          if (!res.body.empty()) return httplib::Server::HandlerResponse::Unhandled;
          send_error(res, res.status, "", default_error_message(req, res.status));
          return httplib::Server::HandlerResponse::Handled;
        }));
    http.set_exception_handler([this](const httplib::Request&, httplib::Response& res, std::exception_ptr ep) {
      std::string what = "unknown";
      try {
        std::rethrow_exception(ep);
      } catch (const std::exception& e) {
        what = e.what();
      } catch (...) {
      }
      ctx.logger.log(LogLevel::error, {{"msg", "unhandled exception"}, {"what", what}});
      send_error(res, 500, "", "internal error");
    });
    // Runs for every response just before it is written (after the error handler): counting here
    // rather than in httplib's logger, which runs after the write, means a client that has its
    // answer already sees it in /metrics.
    http.set_response_hook([this](const httplib::Request& req, httplib::Response& res) {
      apply_cors(ctx.config.cors, req, res);
      log_request(req, res);
    });
  }

  // A streamed response is counted when its stream ends: its status when whole, the status
  // stream_cut_status() gives when cut (not the 200 its head said).
  void count_when_streamed(httplib::Response& res, const std::string& route, Clock::time_point start) {
    res.content_provider_ = [this, inner = std::move(res.content_provider_), route, start, status = res.status](
                                std::size_t offset, std::size_t length, httplib::DataSink& sink) {
      bool finished = false;
      auto done = sink.done;
      sink.done = [&finished, &done] {
        finished = true;
        done();
      };
      stream_cut_status() = 0;
      const bool ok = inner(offset, length, sink);
      sink.done = done;
      if (ok && !finished) return true;  // more chunks to come
      // Whole: done() was called and every write, the last chunk's too, succeeded. Not asked
      // of is_writable(): a client that has read the last chunk may close at once, and the
      // socket then looks gone, so a whole stream was counted 499 when the client was quick.
      const bool whole = ok && !current_response_write_failed();
      const int cut = stream_cut_status()     ? stream_cut_status()
                      : ctx.cut_streams       ? 503
                      : current_client_gone() ? 499
                                              : 500;
      ctx.metrics.observe_request(route, whole ? status : cut,
                                  std::chrono::duration<double>(Clock::now() - start).count());
      return ok;
    };
  }

  void log_request(const httplib::Request& req, httplib::Response& res) {
    idle_trim.note_request();
    double ms =
        request_start() ? std::chrono::duration<double, std::milli>(Clock::now() - *request_start()).count() : 0.0;
    std::string route = request_start() ? current_route() : "unmatched";
    const auto start = request_start();
    request_start().reset();
    if (res.content_provider_ && res.is_chunked_content_provider_)
      count_when_streamed(res, route, start.value_or(Clock::now()));
    else
      ctx.metrics.observe_request(route, res.status, ms / 1000);
    LogLevel level = res.status >= 500 ? LogLevel::error : res.status >= 400 ? LogLevel::warn : LogLevel::info;
    if (!ctx.logger.enabled(level)) return;
    nlohmann::json line = {{"msg", "request"},         {"method", req.method},     {"path", req.path},
                           {"route", route},           {"status", res.status},     {"ms", std::round(ms * 1000) / 1000},
                           {"bytes", res.body.size()}, {"remote", req.remote_addr}};
    if (!req.params.empty()) line["query"] = req.target.substr(req.target.find('?') + 1);
    if (res.status >= 400 && res.body.size() < 2048) {
      auto body = nlohmann::json::parse(res.body, nullptr, false);
      if (body.is_object() && body.contains("error")) line["error"] = body["error"];
    }
    ctx.logger.log(level, line);
  }
};

RenderServer::RenderServer(ServerConfig config, std::ostream* log)
    : impl_(std::make_unique<Impl>(std::move(config), log)) {}

RenderServer::~RenderServer() {
  {
    std::lock_guard lock(impl_->drain_mutex);
    impl_->served = true;
  }
  impl_->drain_cv.notify_all();
  if (impl_->drain_timer.joinable()) impl_->drain_timer.join();
}

int RenderServer::bind() {
  const auto& c = impl_->ctx.config;
  int port = c.port;
  port = impl_->http.bind_front(c.bind, port);
  if (port <= 0)
    throw Error("port", "cannot listen on " + c.bind + ":" + std::to_string(c.port) + " (in use, or a bad address)");
  impl_->port = port;
  if (c.instance.empty() && port != c.port) impl_->apply_instance(default_instance(c, port));  // port 0: the one bound
  return port;
}

void RenderServer::run() {
  auto& ctx = impl_->ctx;
  ctx.ready = true;
  ctx.logger.log(LogLevel::info, {{"msg", "listening"},
                                  {"bind", ctx.config.bind},
                                  {"port", impl_->port},
                                  {"urls", urls()},
                                  {"datasets", ctx.catalog->names()}});
  impl_->http.run_front();  // returns after stop(), once the worker threads have finished
  ctx.ready = false;
  {
    std::lock_guard lock(impl_->drain_mutex);
    impl_->served = true;
  }
  impl_->drain_cv.notify_all();
  if (impl_->drain_timer.joinable()) impl_->drain_timer.join();
  ctx.logger.event(LogLevel::info, "stopped: every in-flight request answered");
}

void RenderServer::stop() {
  impl_->ctx.ready = false;
  {
    std::lock_guard lock(impl_->drain_mutex);
    if (!impl_->drain_timer.joinable() && !impl_->served) {
      // The one line of a drain's start (SIGTERM in `voxel serve`), with ts and instance like
      // every other line (issue 29).
      impl_->ctx.logger.log(LogLevel::info,
                            {{"msg", "stop requested: draining"}, {"drain_s", impl_->ctx.config.timeouts.drain_s}});
      auto cut_after = std::chrono::milliseconds(impl_->ctx.config.timeouts.drain_s * 800);
      impl_->drain_timer = std::thread([impl = impl_.get(), cut_after] {
        std::unique_lock lock(impl->drain_mutex);
        if (!impl->drain_cv.wait_for(lock, cut_after, [impl] { return impl->served; })) impl->ctx.cut_streams = true;
      });
    }
  }
  impl_->http.stop_front();
}

bool RenderServer::running() const { return impl_->http.front_running(); }
int RenderServer::port() const { return impl_->port; }
const std::string& RenderServer::instance() const { return impl_->ctx.instance; }
int RenderServer::open_connections() const { return impl_->http.open_connections(); }
std::int64_t RenderServer::evicted_connections() const { return impl_->http.evicted_connections(); }

std::vector<std::string> RenderServer::urls() const { return server::listen_urls(impl_->http.bound_address()); }

std::vector<ServedRoute> RenderServer::routes() const {
  std::vector<ServedRoute> out;
  for (auto& r : impl_->router.routes()) out.push_back({r.method, r.path});
  return out;
}

}  // namespace voxel
