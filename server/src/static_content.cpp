// Static responses with strong ETags and gzip made once (see static_content.hpp).
#include "static_content.hpp"

#include <zlib.h>

#include <cctype>
#include <cstdlib>
#include <stdexcept>
#include <utility>

#include "etag.hpp"

namespace voxel::server {
namespace {

// The gzip stream of `in` at level 9 (RFC 1952: zlib's deflate with windowBits 15 + 16).
std::string gzip_bytes(const std::string& in) {
  z_stream z{};
  if (deflateInit2(&z, 9, Z_DEFLATED, 15 + 16, 9, Z_DEFAULT_STRATEGY) != Z_OK)
    throw std::runtime_error("deflateInit2 failed");
  std::string out(deflateBound(&z, in.size()), '\0');
  z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(in.data()));
  z.avail_in = static_cast<uInt>(in.size());
  z.next_out = reinterpret_cast<Bytef*>(out.data());
  z.avail_out = static_cast<uInt>(out.size());
  const int rc = deflate(&z, Z_FINISH);
  out.resize(z.total_out);
  deflateEnd(&z);
  if (rc != Z_STREAM_END) throw std::runtime_error("deflate did not finish");
  return out;
}

std::string lower_trimmed(const std::string& s) {
  std::size_t b = s.find_first_not_of(" \t"), e = s.find_last_not_of(" \t");
  std::string out = b == std::string::npos ? "" : s.substr(b, e - b + 1);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

// Sends `bytes` (alive as long as `content`) through a fixed-length provider: httplib compresses
// set_content bodies and chunked providers, never these.
void send_bytes(httplib::Response& res, const std::shared_ptr<const StaticContent>& content, const std::string& bytes) {
  res.set_content_provider(bytes.size(), content->mime(),
                           [content, &bytes](std::size_t offset, std::size_t length, httplib::DataSink& sink) {
                             return sink.write(bytes.data() + offset, length);
                           });
}

}  // namespace

StaticContent::StaticContent(std::string body, std::string mime, std::string cache_control)
    : body_(std::move(body)), mime_(std::move(mime)), cache_control_(std::move(cache_control)) {
  etag_ = strong_etag(body_, "static", mime_);
  gzip_etag_ = strong_etag(body_, "static gzip", mime_);
}

const std::string& StaticContent::gzip() const {
  std::call_once(gzip_once_, [this] { gzip_ = gzip_bytes(body_); });
  return gzip_;
}

bool accepts_gzip(const std::string& accept_encoding) {
  std::size_t start = 0;
  while (start <= accept_encoding.size()) {
    const std::size_t comma = accept_encoding.find(',', start);
    const std::string item =
        accept_encoding.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    const std::size_t semi = item.find(';');
    const std::string coding = lower_trimmed(item.substr(0, semi));
    if (coding == "gzip" || coding == "x-gzip") {
      if (semi == std::string::npos) return true;
      const std::string params = lower_trimmed(item.substr(semi + 1));
      const std::size_t q = params.find("q=");
      return q == std::string::npos || std::strtod(params.c_str() + q + 2, nullptr) > 0;
    }
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return false;
}

void send_static(const httplib::Request& req, httplib::Response& res,
                 const std::shared_ptr<const StaticContent>& content) {
  const bool gzip = accepts_gzip(req.get_header_value("Accept-Encoding"));
  const std::string& etag = gzip ? content->gzip_etag() : content->etag();
  res.set_header("ETag", etag);
  res.set_header("Cache-Control", content->cache_control());
  res.set_header("Vary", "Accept-Encoding");
  if (req.has_header("If-None-Match") && if_none_match_matches(req.get_header_value("If-None-Match"), etag)) {
    res.status = 304;
    return;
  }
  if (gzip) res.set_header("Content-Encoding", "gzip");
  send_bytes(res, content, gzip ? content->gzip() : content->body());
}

}  // namespace voxel::server
