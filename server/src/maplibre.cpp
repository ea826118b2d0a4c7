// GET /web/maplibre-gl.js and /web/maplibre-gl.css: MapLibre GL JS, vendored (server/web/maplibre)
// and compiled in like Redoc, so that a web map of the tiles (and the browser test) needs nothing
// beyond this server.
#include "router.hpp"

namespace voxel::server {

const char* maplibre_script();  // generated: maplibre_bundle.cpp
const char* maplibre_style();   // generated: maplibre_bundle.cpp

void add_maplibre_routes(Router& router) {
  router.get("/web/maplibre-gl.js", "/web/maplibre-gl\\.js", [](const httplib::Request&, httplib::Response& res) {
    res.set_header("Cache-Control", "public, max-age=86400");
    res.set_content(maplibre_script(), "application/javascript; charset=utf-8");
  });
  router.get("/web/maplibre-gl.css", "/web/maplibre-gl\\.css", [](const httplib::Request&, httplib::Response& res) {
    res.set_header("Cache-Control", "public, max-age=86400");
    res.set_content(maplibre_style(), "text/css; charset=utf-8");
  });
}

}  // namespace voxel::server
