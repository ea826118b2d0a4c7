// GET /docs: the OpenAPI document for people, rendered in the browser by Redoc. The bundle is
// vendored (server/web/redoc) and compiled in: the machines that run this have no internet.
#include "router.hpp"

namespace voxel::server {

const char* docs_page();     // generated: docs_page.cpp
const char* redoc_script();  // generated: docs_page.cpp

void add_docs_routes(Router& router) {
  router.get("/docs", "/docs", [](const httplib::Request&, httplib::Response& res) {
    res.set_header("Cache-Control", "no-cache");
    // Redoc builds its search index in a worker made from a blob: URL.
    res.set_header("Content-Security-Policy",
                   "default-src 'self'; script-src 'self'; style-src 'self' 'unsafe-inline'; img-src 'self' data:; "
                   "worker-src 'self' blob:; font-src 'self' data:");
    res.set_content(docs_page(), "text/html; charset=utf-8");
  });
  router.get("/docs/redoc.standalone.js", "/docs/redoc\\.standalone\\.js",
             [](const httplib::Request&, httplib::Response& res) {
               res.set_header("Cache-Control", "public, max-age=86400");
               res.set_content(redoc_script(), "application/javascript; charset=utf-8");
             });
}

}  // namespace voxel::server
