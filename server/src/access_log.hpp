#pragma once
// Structured logs: one JSON object per line on the given stream (stderr in `voxel serve`).
// Requests log at info (2xx/3xx), warn (4xx) or error (5xx); events at the level given.
#include <mutex>
#include <ostream>
#include <string>

#include <nlohmann/json.hpp>

namespace voxel::server {

enum class LogLevel { debug = 0, info = 1, warn = 2, error = 3, off = 4 };
LogLevel parse_log_level(const std::string& name);  // names as in the config

class Logger {
 public:
  Logger(std::ostream* out, LogLevel level, std::string instance)
      : out_(out), level_(level), instance_(std::move(instance)) {}
  bool enabled(LogLevel level) const { return out_ && level >= level_ && level_ != LogLevel::off; }
  // Adds "ts", "level", "instance" to `fields` and writes it as one line.
  void log(LogLevel level, nlohmann::json fields);
  void event(LogLevel level, const std::string& message) { log(level, {{"msg", message}}); }
  // Before serving only (log() reads it unlocked): the name once the port is bound.
  void set_instance(std::string instance) { instance_ = std::move(instance); }

 private:
  std::ostream* out_;
  LogLevel level_;
  std::string instance_;
  std::mutex mutex_;
};

}  // namespace voxel::server
