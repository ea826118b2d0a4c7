// GET /: the web viewer, server/web/index.html compiled into the binary (viewer_page.cpp is
// generated from it by CMake, so the page cannot go missing from an installed server).
#include <string>

#include "router.hpp"
#include "voxel/render/params.hpp"

namespace voxel::server {

const char* viewer_page();  // generated: viewer_page.cpp

namespace {

// The page with the camera defaults of the parameter table (heading, pitch, fov, distance) between
// its /*camera-defaults*/ and /*end*/ markers, so that the viewer starts where GET /v1/render's
// defaults are instead of keeping a copy of them.
std::string page_with_defaults() {
  std::string page = viewer_page();
  nlohmann::json defaults = nlohmann::json::object();
  for (const RenderParam& p : render_params())
    if (p.name == "heading" || p.name == "pitch" || p.name == "fov" || p.name == "distance")
      defaults[p.name] = p.default_value;
  const std::string begin = "/*camera-defaults*/", end = "/*end*/";
  const std::size_t a = page.find(begin), b = a == std::string::npos ? a : page.find(end, a);
  if (b != std::string::npos) page.replace(a + begin.size(), b - a - begin.size(), defaults.dump());
  return page;
}

}  // namespace

void add_viewer_routes(Router& router) {
  router.get("/", "/", [](const httplib::Request& req, httplib::Response& res) {
    (void)req;  // the page reads its own query string (the camera); the server ignores it
    res.set_header("Cache-Control", "no-cache");
    res.set_header(
        "Content-Security-Policy",
        "default-src 'self'; script-src 'unsafe-inline'; style-src 'unsafe-inline'; img-src 'self' data: blob:");
    static const std::string page = page_with_defaults();
    res.set_content(page, "text/html; charset=utf-8");
  });
}

}  // namespace voxel::server
