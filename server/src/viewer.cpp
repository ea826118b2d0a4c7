// GET /: the web viewer, server/web/index.html compiled into the binary (viewer_page.cpp is
// generated from it by CMake, so the page cannot go missing from an installed server).
#include "router.hpp"

namespace voxel::server {

const char* viewer_page();  // generated: viewer_page.cpp

void add_viewer_routes(Router& router) {
  router.get("/", "/", [](const httplib::Request& req, httplib::Response& res) {
    (void)req;  // the page reads its own query string (the camera); the server ignores it
    res.set_header("Cache-Control", "no-cache");
    res.set_header(
        "Content-Security-Policy",
        "default-src 'self'; script-src 'unsafe-inline'; style-src 'unsafe-inline'; img-src 'self' data: blob:");
    res.set_content(viewer_page(), "text/html; charset=utf-8");
  });
}

}  // namespace voxel::server
