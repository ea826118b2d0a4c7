// The query parser and the render request: the input is a request target's query string, split
// and percent-decoded as httplib does, then read as GET /v1/render reads it. Every refusal must
// be an HttpError whose JSON error body can be written (valid UTF-8, no cut at a NUL).
#include <cstdint>
#include <map>
#include <string>

#include "http_error.hpp"
#include "query.hpp"
#include "render_request.hpp"
#include "voxel/core/error.hpp"

namespace {

std::string decode(const std::string& s) {
  std::string out;
  for (std::size_t i = 0; i < s.size(); ++i) {
    auto hex = [](char c) {
      return c >= '0' && c <= '9'   ? c - '0'
             : c >= 'a' && c <= 'f' ? c - 'a' + 10
             : c >= 'A' && c <= 'F' ? c - 'A' + 10
                                    : -1;
    };
    if (s[i] == '+') {
      out += ' ';
    } else if (s[i] == '%' && i + 2 < s.size() && hex(s[i + 1]) >= 0 && hex(s[i + 2]) >= 0) {
      out += char(hex(s[i + 1]) * 16 + hex(s[i + 2]));
      i += 2;
    } else {
      out += s[i];
    }
  }
  return out;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string query(reinterpret_cast<const char*>(data), size);
  std::multimap<std::string, std::string> params;
  std::size_t start = 0;
  while (start <= query.size()) {
    auto amp = query.find('&', start);
    std::string pair = query.substr(start, amp == std::string::npos ? std::string::npos : amp - start);
    if (!pair.empty()) {
      auto eq = pair.find('=');
      params.emplace(decode(pair.substr(0, eq)), eq == std::string::npos ? "" : decode(pair.substr(eq + 1)));
    }
    if (amp == std::string::npos) break;
    start = amp + 1;
  }
  voxel::ServerLimits limits;
  try {
    voxel::server::QueryReader reader(params, "/v1/render?" + query);
    auto request = voxel::server::parse_render_request(reader, limits);
    reader.refuse_unknown();
    (void)request.canonical();
  } catch (const voxel::server::HttpError& e) {
    (void)voxel::server::error_body(e.status, e.param, e.what()).dump();  // throws on invalid UTF-8
  } catch (const voxel::Error&) {
  }
  return 0;
}
