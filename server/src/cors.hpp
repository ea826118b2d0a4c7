#pragma once
// Cross-origin requests (CORS, the Fetch standard): an OPTIONS preflight answered for every route
// with the methods that route has, and Access-Control-Allow-Origin on every response whose Origin
// the config allows (cors.allowed_origins: "*" or exact origins).
#include <httplib.h>

#include "router.hpp"

namespace voxel::server {

// Registers OPTIONS for every path the router knows (call after every route is registered).
void add_cors_preflight(Router& router, httplib::Server& http);
// Sets Access-Control-Allow-Origin (and Vary: Origin when not "*") for the request's Origin.
void apply_cors(const CorsConfig& cors, const httplib::Request& req, httplib::Response& res);

}  // namespace voxel::server
