// One-line JSON logs (see access_log.hpp).
#include "access_log.hpp"

#include "voxel/core/utc_timestamp.hpp"

namespace voxel::server {
namespace {

const char* level_name(LogLevel l) {
  switch (l) {
    case LogLevel::debug:
      return "debug";
    case LogLevel::info:
      return "info";
    case LogLevel::warn:
      return "warn";
    case LogLevel::error:
      return "error";
    default:
      return "off";
  }
}

}  // namespace

LogLevel parse_log_level(const std::string& name) {
  if (name == "debug") return LogLevel::debug;
  if (name == "warn") return LogLevel::warn;
  if (name == "error") return LogLevel::error;
  if (name == "off") return LogLevel::off;
  return LogLevel::info;
}

void Logger::log(LogLevel level, nlohmann::json fields) {
  if (!enabled(level)) return;
  fields["ts"] = utc_timestamp_ms();
  fields["level"] = level_name(level);
  fields["instance"] = instance_;
  // Invalid UTF-8 in a client's path must not throw out of the logger.
  std::string line = fields.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  std::lock_guard lock(mutex_);
  *out_ << line << '\n' << std::flush;
}

}  // namespace voxel::server
