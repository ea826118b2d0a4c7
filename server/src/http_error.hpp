#pragma once
// A request that cannot be answered as asked: the status and the parameter it is about.
// Routes throw it; the route wrapper turns it into {"error": {"status", "param", "message"}}.
#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>

namespace voxel::server {

struct HttpError : std::runtime_error {
  int status;
  std::string param;  // query parameter, header or path segment; "" when about the whole request
  HttpError(int status_code, std::string parameter, const std::string& message)
      : std::runtime_error(message), status(status_code), param(std::move(parameter)) {}
};

inline nlohmann::json error_body(int status, const std::string& param, const std::string& message) {
  nlohmann::json e = {{"status", status}, {"message", message}};
  e["param"] = param.empty() ? nlohmann::json(nullptr) : nlohmann::json(param);
  return {{"error", e}};
}

}  // namespace voxel::server
