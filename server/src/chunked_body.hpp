#pragma once
// Where a chunked request body ends (RFC 9112 7.1), read as cpp-httplib 0.11 reads it, so that the
// front can wait for a whole chunked body in the poll thread and agree with httplib on its end.
// Strict: a chunk-size line is 1 to 15 hex digits and an optional ";extension", ended by CRLF;
// each chunk's data is followed by CRLF; the last chunk ("0") by CRLF at once (no trailer fields,
// which httplib does not read). Anything else is Bad: two parsers could end it differently (a
// "+5" or "0x5" size, a bare LF, a trailer), and the front refuses it.
#include <cstddef>
#include <string_view>

namespace voxel::server {

enum class ChunkedScan { More, Whole, Bad };

// Scans `body` (the bytes after the request head) from `at`, the start of a chunk-size line (0
// at first, then what the last call left). Whole: `at` is just past the body's last byte. More:
// `at` is at the first chunk not yet whole, where the next call resumes, so that each byte is
// scanned about once however the body arrives.
ChunkedScan scan_chunked(std::string_view body, std::size_t& at);

}  // namespace voxel::server
