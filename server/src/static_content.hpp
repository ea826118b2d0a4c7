#pragma once
// The server's static responses (the viewer, the API docs page, the Redoc and MapLibre bundles):
// the bytes are fixed for the process's life, so their strong ETags are made once and a reload
// revalidates with If-None-Match and gets 304 without the body. A client that takes gzip gets the
// bytes deflated once (on the first such request) rather than per response: httplib compresses
// set_content bodies itself, with brotli at quality 11 when the client offers br (Chromium does),
// which costs more than the transfer it saves on 127.0.0.1 (docs/api.md, "The viewer").
#include <memory>
#include <mutex>
#include <string>

#include <httplib.h>

namespace voxel::server {

class StaticContent {
 public:
  // cache_control: "no-cache" (revalidate each load) or "public, max-age=N".
  StaticContent(std::string body, std::string mime, std::string cache_control);
  const std::string& body() const { return body_; }
  const std::string& etag() const { return etag_; }            // of the identity bytes
  const std::string& gzip_etag() const { return gzip_etag_; }  // of the gzip'd bytes
  const std::string& gzip() const;                             // deflated on first use
  const std::string& mime() const { return mime_; }
  const std::string& cache_control() const { return cache_control_; }

 private:
  std::string body_, mime_, cache_control_, etag_, gzip_etag_;
  mutable std::once_flag gzip_once_;
  mutable std::string gzip_;
};

// True when an Accept-Encoding value admits gzip (the token gzip or x-gzip, q absent or > 0).
bool accepts_gzip(const std::string& accept_encoding);

// 304 (no body) when If-None-Match names the tag of the representation the client would get, else
// 200 with it (gzip'd when accepted); ETag, Cache-Control and Vary: Accept-Encoding on both.
void send_static(const httplib::Request& req, httplib::Response& res,
                 const std::shared_ptr<const StaticContent>& content);

}  // namespace voxel::server
