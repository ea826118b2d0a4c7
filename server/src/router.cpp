// The route wrapper: route labels, JSON errors (see router.hpp).
#include "router.hpp"

#include <algorithm>

#include "http_error.hpp"
#include "voxel/core/error.hpp"
#include "voxel/render/params.hpp"

namespace voxel::server {

std::string& current_route() {
  thread_local std::string route;
  return route;
}

int& stream_cut_status() {
  thread_local int status = 0;
  return status;
}

void send_error(httplib::Response& res, int status, const std::string& param, const std::string& message) {
  // Headers of the success path (ETag, Cache-Control, ...) must not describe an error; the
  // replica name and Retry-After stay.
  httplib::Headers kept;
  for (const char* name : {"Retry-After", "X-Voxel-Instance", "Access-Control-Allow-Origin"})
    if (res.has_header(name)) kept.emplace(name, res.get_header_value(name));
  res.headers = std::move(kept);
  res.status = status;
  res.set_header("Cache-Control", "no-store");
  res.set_content(error_body(status, printable(param), printable(message)).dump() + "\n", "application/json");
}

void guarded(ServerContext& ctx, httplib::Response& res, const std::function<void()>& body) {
  try {
    body();
  } catch (const HttpError& e) {
    send_error(res, e.status, e.param, e.what());
  } catch (const Error& e) {
    // A dataset file that cannot be read (a damaged tile, mode 000, a vanished folder) is the
    // server's fault: 500, the path shown relative to the datasets folder, the full one logged.
    if (ctx.catalog && ctx.catalog->is_data_file(e.subject())) {
      const std::string what = e.what();
      ctx.logger.log(LogLevel::error, {{"msg", "dataset file cannot be read"}, {"what", what}});
      send_error(res, 500, "",
                 "dataset file " + ctx.catalog->shown_path(e.subject()) +
                     " cannot be read: " + what.substr(std::min(what.size(), e.subject().size() + 2)));
      return;
    }
    // The renderer names its own fields ("camera.fov_deg"): the parameter table gives the query
    // parameter ("fov"). A field no parameter sets is the server's fault.
    if (auto names = names_of_field(e.subject())) {
      send_error(res, 400, names->param, e.message());
      return;
    }
    if (internal_field(e.subject())) {
      ctx.logger.log(LogLevel::error, {{"msg", "renderer refused a field the server sets"}, {"what", e.what()}});
      send_error(res, 500, "", std::string("internal error: ") + e.what());
      return;
    }
    send_error(res, 400, e.subject(), e.what());
  } catch (const std::exception& e) {
    ctx.logger.log(LogLevel::error, {{"msg", "unexpected exception"}, {"what", e.what()}});
    send_error(res, 500, "", std::string("internal error: ") + e.what());
  }
}

void Router::get(const std::string& path, const std::string& regex, Handler handler) {
  routes_.push_back({"GET", path});
  http_.Get(regex, [this, path, handler](const httplib::Request& req, httplib::Response& res) {
    current_route() = path;
    guarded(ctx_, res, [&] { handler(req, res); });
  });
}

void Router::post(const std::string& path, const std::string& regex, Handler handler) {
  routes_.push_back({"POST", path});
  http_.Post(regex, [this, path, handler](const httplib::Request& req, httplib::Response& res) {
    current_route() = path;
    guarded(ctx_, res, [&] { handler(req, res); });
  });
}

void Router::post_streaming(
    const std::string& path, const std::string& regex,
    std::function<void(const httplib::Request&, httplib::Response&, const httplib::ContentReader&)> handler) {
  routes_.push_back({"POST", path});
  http_.Post(regex, [this, path, handler](const httplib::Request& req, httplib::Response& res,
                                          const httplib::ContentReader& reader) {
    current_route() = path;
    guarded(ctx_, res, [&] { handler(req, res, reader); });
  });
}

}  // namespace voxel::server
