#pragma once
// A request that cannot be answered as asked: the status and the parameter it is about.
// Routes throw it; the route wrapper turns it into {"error": {"status", "param", "message"}}.
#include <cstdint>
#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>

namespace voxel::server {

// `s` with every byte that is not printable UTF-8 (controls, NUL, DEL, invalid or overlong
// sequences) written as \xNN: client text quoted in an error stays whole (a NUL would end
// what()) and valid JSON (an invalid sequence would make the JSON writer throw).
inline std::string printable(const std::string& s) {
  static const char* hex = "0123456789ABCDEF";
  std::string out;
  auto escape = [&](unsigned char b) { out += {'\\', 'x', hex[b >> 4], hex[b & 15]}; };
  for (std::size_t i = 0; i < s.size();) {
    const auto b = static_cast<unsigned char>(s[i]);
    std::size_t n = b < 0x80 ? 1 : (b >> 5) == 6 ? 2 : (b >> 4) == 14 ? 3 : (b >> 3) == 30 ? 4 : 0;
    bool ok = n > 0 && i + n <= s.size();
    for (std::size_t k = 1; ok && k < n; ++k) ok = (static_cast<unsigned char>(s[i + k]) >> 6) == 2;
    if (ok && n > 1) {  // refuse overlong forms, surrogates and code points past U+10FFFF
      std::uint32_t cp = b & (0x7F >> n);
      for (std::size_t k = 1; k < n; ++k) cp = (cp << 6) | (static_cast<unsigned char>(s[i + k]) & 0x3F);
      const std::uint32_t min[5] = {0, 0, 0x80, 0x800, 0x10000};
      ok = cp >= min[n] && cp <= 0x10FFFF && !(cp >= 0xD800 && cp <= 0xDFFF);
    }
    if (n == 1 && (b < 0x20 || b == 0x7F)) ok = false;
    if (!ok) {
      escape(b);
      ++i;
    } else {
      out.append(s, i, n);
      i += n;
    }
  }
  return out;
}

struct HttpError : std::runtime_error {
  int status;
  std::string param;  // query parameter, header or path segment; "" when about the whole request
  HttpError(int status_code, std::string parameter, const std::string& message)
      : std::runtime_error(printable(message)), status(status_code), param(printable(parameter)) {}
};

inline nlohmann::json error_body(int status, const std::string& param, const std::string& message) {
  nlohmann::json e = {{"status", status}, {"message", message}};
  e["param"] = param.empty() ? nlohmann::json(nullptr) : nlohmann::json(param);
  return {{"error", e}};
}

}  // namespace voxel::server
