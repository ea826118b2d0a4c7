// GET /: the web viewer, server/web/index.html compiled into the binary (viewer_page.cpp is
// generated from it by CMake, so the page cannot go missing from an installed server).
#include <memory>
#include <string>

#include "router.hpp"
#include "static_content.hpp"
#include "voxel/codec/codec.hpp"
#include "voxel/render/params.hpp"

namespace voxel::server {

const char* viewer_page();  // generated: viewer_page.cpp

namespace {

// Replaces the text between /*NAME*/ and the next /*end*/ with `value`.
void write_between_markers(std::string& page, const std::string& name, const nlohmann::json& value) {
  const std::string begin = "/*" + name + "*/", end = "/*end*/";
  const std::size_t a = page.find(begin), b = a == std::string::npos ? a : page.find(end, a);
  if (b != std::string::npos) page.replace(a + begin.size(), b - a - begin.size(), value.dump());
}

// The page with what it would otherwise fetch before its first frame written in: the camera
// defaults of the parameter table (heading, pitch, fov, distance: the viewer starts where GET
// /v1/render's defaults are instead of keeping a copy of them), and the server's size limits and
// image formats (the same as the API document's, which the page then need not wait for).
std::string page_with_server_values(const ServerConfig& config) {
  std::string page = viewer_page();
  nlohmann::json defaults = nlohmann::json::object();
  for (const RenderParam& p : render_params())
    if (p.name == "heading" || p.name == "pitch" || p.name == "fov" || p.name == "distance")
      defaults[p.name] = p.default_value;
  write_between_markers(page, "camera-defaults", defaults);
  nlohmann::json formats = nlohmann::json::array();
  for (codec::ImageFormat f : {codec::ImageFormat::png, codec::ImageFormat::jpeg, codec::ImageFormat::webp})
    formats.push_back(codec::format_name(f));
  write_between_markers(page, "server-limits",
                        {{"width", config.limits.max_width},
                         {"height", config.limits.max_height},
                         {"pixels", config.limits.max_pixels},
                         {"formats", formats}});
  return page;
}

}  // namespace

void add_viewer_routes(Router& router) {
  // One page per server (its limits are the config's); revalidated on each load (no-cache), so a
  // reload costs a 304 and a new server version is seen at once.
  auto page = std::make_shared<const StaticContent>(page_with_server_values(router.context().config),
                                                    "text/html; charset=utf-8", "no-cache");
  router.get("/", "/", [page](const httplib::Request& req, httplib::Response& res) {
    // (the page reads its own query string, the camera; the server ignores it)
    res.set_header(
        "Content-Security-Policy",
        "default-src 'self'; script-src 'unsafe-inline'; style-src 'unsafe-inline'; img-src 'self' data: blob:");
    send_static(req, res, page);
  });
}

}  // namespace voxel::server
