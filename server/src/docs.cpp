// GET /docs: the OpenAPI document for people, rendered in the browser by Redoc. The bundle is
// vendored (server/web/redoc) and compiled in: the machines that run this have no internet.
#include <memory>

#include "router.hpp"
#include "static_content.hpp"

namespace voxel::server {

const char* docs_page();     // generated: docs_page.cpp
const char* redoc_script();  // generated: docs_page.cpp

void add_docs_routes(Router& router) {
  auto page = std::make_shared<const StaticContent>(docs_page(), "text/html; charset=utf-8", "no-cache");
  auto script = std::make_shared<const StaticContent>(redoc_script(), "application/javascript; charset=utf-8",
                                                      "public, max-age=86400");
  router.get("/docs", "/docs", [page](const httplib::Request& req, httplib::Response& res) {
    // Redoc builds its search index in a worker made from a blob: URL.
    res.set_header("Content-Security-Policy",
                   "default-src 'self'; script-src 'self'; style-src 'self' 'unsafe-inline'; img-src 'self' data:; "
                   "worker-src 'self' blob:; font-src 'self' data:");
    send_static(req, res, page);
  });
  router.get("/docs/redoc.standalone.js", "/docs/redoc\\.standalone\\.js",
             [script](const httplib::Request& req, httplib::Response& res) { send_static(req, res, script); });
}

}  // namespace voxel::server
