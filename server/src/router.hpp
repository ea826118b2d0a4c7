#pragma once
// Route registration: every handler runs inside one wrapper that records the route pattern for
// metrics and logs and turns exceptions into JSON errors. The registered list is what the
// OpenAPI test compares the document against.
#include <functional>
#include <string>
#include <vector>

#include <httplib.h>

#include "context.hpp"

namespace voxel::server {

struct RouteInfo {
  std::string method;  // "GET", "POST"
  std::string path;    // OpenAPI form: "/v1/datasets/{name}"
};

// The route pattern of the request being handled on this thread (for the access log).
std::string& current_route();
// A streamed response that ends cut (no last chunk) sets the status /metrics counts it under on
// the thread that streamed it: 499 client gone, 503 drain, 504 deadline, 500 otherwise.
int& stream_cut_status();

class Router {
 public:
  using Handler = std::function<void(const httplib::Request&, httplib::Response&)>;
  Router(httplib::Server& http, ServerContext& ctx) : http_(http), ctx_(ctx) {}

  // `regex` is httplib's pattern; `path` the OpenAPI path it implements.
  void get(const std::string& path, const std::string& regex, Handler handler);
  void post(const std::string& path, const std::string& regex, Handler handler);
  // POST whose body the handler reads itself (size and time limits while reading).
  void post_streaming(
      const std::string& path, const std::string& regex,
      std::function<void(const httplib::Request&, httplib::Response&, const httplib::ContentReader&)> handler);
  const std::vector<RouteInfo>& routes() const { return routes_; }
  ServerContext& context() { return ctx_; }

 private:
  httplib::Server& http_;
  ServerContext& ctx_;
  std::vector<RouteInfo> routes_;
};

// Fills `res` with the JSON error (clearing headers set before the error, except Retry-After).
void send_error(httplib::Response& res, int status, const std::string& param, const std::string& message);
// Runs `body`, mapping HttpError / voxel::Error / anything else to JSON errors 4xx / 400 / 500.
void guarded(ServerContext& ctx, httplib::Response& res, const std::function<void()>& body);

void add_render_routes(Router& router);
void add_dataset_routes(Router& router);
void add_dataset_view_routes(Router& router);  // preview.png and point (before add_dataset_routes)
// Web maps: XYZ colour tiles, Terrain-RGB and TileJSON (routes_tiles.cpp; before add_dataset_routes).
void add_tile_routes(Router& router);
void add_ops_routes(Router& router);
void add_flyover_routes(Router& router);
void add_viewer_routes(Router& router);
// GET /v1/openapi.json, built from the registered routes' documentation (openapi.cpp).
void add_openapi_route(Router& router);
nlohmann::json openapi_document();
nlohmann::json openapi_document(const ServerConfig& config);  // limits and port from the config
// GET /docs: the OpenAPI document rendered by the vendored Redoc bundle (docs_page.cpp).
void add_docs_routes(Router& router);
// GET /web/maplibre-gl.js and .css: the vendored MapLibre GL JS (maplibre.cpp).
void add_maplibre_routes(Router& router);

}  // namespace voxel::server
