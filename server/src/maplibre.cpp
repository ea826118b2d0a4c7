// GET /web/maplibre-gl.js and /web/maplibre-gl.css: MapLibre GL JS, vendored (server/web/maplibre)
// and compiled in like Redoc, so that a web map of the tiles (and the browser test) needs nothing
// beyond this server.
#include <memory>

#include "router.hpp"
#include "static_content.hpp"

namespace voxel::server {

const char* maplibre_script();  // generated: maplibre_bundle.cpp
const char* maplibre_style();   // generated: maplibre_bundle.cpp

void add_maplibre_routes(Router& router) {
  // The URLs name no version, so a day's max-age rather than immutable; the ETag makes the
  // revalidation after it a 304.
  auto script = std::make_shared<const StaticContent>(maplibre_script(), "application/javascript; charset=utf-8",
                                                      "public, max-age=86400");
  auto style =
      std::make_shared<const StaticContent>(maplibre_style(), "text/css; charset=utf-8", "public, max-age=86400");
  router.get("/web/maplibre-gl.js", "/web/maplibre-gl\\.js",
             [script](const httplib::Request& req, httplib::Response& res) { send_static(req, res, script); });
  router.get("/web/maplibre-gl.css", "/web/maplibre-gl\\.css",
             [style](const httplib::Request& req, httplib::Response& res) { send_static(req, res, style); });
}

}  // namespace voxel::server
