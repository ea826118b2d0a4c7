// CORS (see cors.hpp). The preflight answers 204 with the route's methods; an unknown path is the
// usual JSON 404. Requested headers are allowed when they are among those the API reads.
#include "cors.hpp"

#include <algorithm>
#include <cctype>
#include <map>
#include <regex>
#include <set>

namespace voxel::server {
namespace {

constexpr const char* kAllowedHeaders = "Content-Type, If-None-Match, Accept";

// "/v1/datasets/{name}/point" -> a regex matching that path ({...} is one segment).
std::string path_regex(const std::string& path) {
  std::string out;
  for (std::size_t i = 0; i < path.size(); ++i) {
    if (path[i] == '{') {
      i = path.find('}', i);
      out += "[^/]+";
    } else if (std::string(".+*?()[]^$|\\").find(path[i]) != std::string::npos) {
      out += std::string("\\") + path[i];
    } else {
      out += path[i];
    }
  }
  return out;
}

bool origin_allowed(const CorsConfig& cors, const std::string& origin) {
  for (const auto& o : cors.allowed_origins)
    if (o == "*" || o == origin) return true;
  return false;
}

}  // namespace

void apply_cors(const CorsConfig& cors, const httplib::Request& req, httplib::Response& res) {
  res.headers.erase("Access-Control-Allow-Origin");
  const bool any =
      std::find(cors.allowed_origins.begin(), cors.allowed_origins.end(), "*") != cors.allowed_origins.end();
  if (any) {
    res.set_header("Access-Control-Allow-Origin", "*");
    return;
  }
  res.set_header("Vary", "Origin");
  const std::string origin = req.get_header_value("Origin");
  if (!origin.empty() && origin_allowed(cors, origin)) res.set_header("Access-Control-Allow-Origin", origin);
}

void add_cors_preflight(Router& router, httplib::Server& http) {
  // path -> methods, in registration order of the router.
  std::vector<std::pair<std::regex, std::pair<std::string, std::set<std::string>>>> routes;
  std::map<std::string, std::size_t> index;
  for (const auto& r : router.routes()) {
    auto it = index.find(r.path);
    if (it == index.end()) {
      index[r.path] = routes.size();
      routes.push_back({std::regex(path_regex(r.path)), {r.path, {}}});
      it = index.find(r.path);
    }
    routes[it->second].second.second.insert(r.method);
  }
  ServerContext& ctx = router.context();
  http.Options(".*", [routes, &ctx](const httplib::Request& req, httplib::Response& res) {
    for (const auto& [re, route] : routes) {
      if (!std::regex_match(req.path, re)) continue;
      current_route() = route.first;
      std::string methods;
      for (const auto& m : route.second) methods += m + ", ";
      if (route.second.count("GET")) methods += "HEAD, ";
      methods += "OPTIONS";
      res.status = 204;
      res.set_header("Allow", methods);
      res.set_header("Access-Control-Allow-Methods", methods);
      res.set_header("Access-Control-Allow-Headers", kAllowedHeaders);
      res.set_header("Access-Control-Max-Age", "600");
      res.set_header("Cache-Control", "no-store");
      (void)ctx;
      return;
    }
    send_error(res, 404, "", "no route " + req.path);
  });
}

}  // namespace voxel::server
