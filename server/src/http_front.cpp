// The connection front (see http_front.hpp): one poll() thread for connections waiting for a
// request head, a fixed pool of workers for whole heads, httplib's process_request for the rest.
#include "http_front.hpp"

#include <fcntl.h>
#include <netdb.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/resource.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <optional>
#include <string_view>

#include "chunked_body.hpp"
#include "descriptor_budget.hpp"
#include "http_error.hpp"

namespace voxel::server {
namespace {

using Clock = std::chrono::steady_clock;
using std::chrono::milliseconds;

constexpr std::size_t kRecvChunk = 16384;
constexpr milliseconds kLinger{1000};          // drain time of a connection answered early
constexpr std::size_t kLingerBytes = 1 << 20;  // at most this much is drained before closing
constexpr std::size_t kChunkFraming = 65536;   // allowance for chunk-size lines in a body
constexpr milliseconds kAcceptPause{100};      // out of descriptors, none to free: accept waits
constexpr int kFilesHeadroom = 24;             // descriptors left for files when EMFILE lowers the cap

long long soft_nofile() {
  rlimit r{};
  if (getrlimit(RLIMIT_NOFILE, &r) != 0 || r.rlim_cur == RLIM_INFINITY) return -1;
  return static_cast<long long>(r.rlim_cur);
}

int ms_until(Clock::time_point t) {
  auto d = std::chrono::duration_cast<milliseconds>(t - Clock::now()).count();
  return int(std::clamp<long long>(d, 0, 1 << 30));
}

// Waits for `events` on fd for at most timeout_ms; true when ready.
bool wait_fd(int fd, short events, int timeout_ms) {
  pollfd p{fd, events, 0};
  int r;
  do r = ::poll(&p, 1, timeout_ms);
  while (r < 0 && errno == EINTR);
  return r > 0 && (p.revents & (events | POLLHUP | POLLERR));
}

std::string numeric_host(const sockaddr_storage& a, socklen_t len, int& port) {
  char host[NI_MAXHOST] = {0}, serv[NI_MAXSERV] = {0};
  if (getnameinfo(reinterpret_cast<const sockaddr*>(&a), len, host, sizeof host, serv, sizeof serv,
                  NI_NUMERICHOST | NI_NUMERICSERV) != 0)
    return "?";
  port = std::atoi(serv);
  return host;
}

const char* reason(int status) {
  switch (status) {
    case 400:
      return "Bad Request";
    case 408:
      return "Request Timeout";
    case 413:
      return "Payload Too Large";
    case 431:
      return "Request Header Fields Too Large";
    case 501:
      return "Not Implemented";
    case 503:
      return "Service Unavailable";
    default:
      return "Error";
  }
}

std::string lower(std::string s) {
  for (char& ch : s) ch = char(std::tolower(static_cast<unsigned char>(ch)));
  return s;
}

std::string trim(const std::string& s) {
  auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t\r") - b + 1);
}

// The first Origin header among the whole header lines of `in` (a head, complete or not), read as
// check_head reads names: a line with whitespace before its colon is no Origin. Stops at the
// head's end; a line not yet ended by its LF is not read.
std::optional<std::string> origin_in_head(std::string_view in) {
  std::size_t start = in.find('\n');  // past the request line
  while (start != std::string_view::npos) {
    const std::size_t next = in.find('\n', start + 1);
    if (next == std::string_view::npos) break;
    std::string_view line = in.substr(start + 1, next - start - 1);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    if (line.empty()) break;
    const auto colon = line.find(':');
    if (colon == 6 && lower(std::string(line.substr(0, 6))) == "origin") return trim(std::string(line.substr(7)));
    start = next;
  }
  return std::nullopt;
}

// Whether a Range value is one the server honours: "bytes=" and at most kMaxRanges ranges; with
// several, each "A-B" or "A-" in ascending order, none overlapping the one before (a suffix range
// "-N" only alone: its start depends on the length). Anything else is served whole (RFC 9110
// 14.2 lets a server ignore Range), so no multipart body is built from thousands of ranges.
constexpr int kMaxRanges = 4;
bool honoured_range(const std::string& value) {
  if (value.rfind("bytes=", 0) != 0) return false;
  std::string_view rest(value);
  rest.remove_prefix(6);
  int count = 0;
  std::optional<std::uint64_t> previous_end;  // inclusive end of the range before; nullopt: open
  bool previous_open = false, suffix = false;
  while (true) {
    if (++count > kMaxRanges) return false;
    const auto comma = rest.find(',');
    std::string_view spec = rest.substr(0, comma);
    while (!spec.empty() && (spec.front() == ' ' || spec.front() == '\t')) spec.remove_prefix(1);
    while (!spec.empty() && (spec.back() == ' ' || spec.back() == '\t')) spec.remove_suffix(1);
    const auto dash = spec.find('-');
    if (dash == std::string_view::npos) return false;
    auto number = [](std::string_view d, std::uint64_t& v) {
      if (d.empty() || d.size() > 18) return false;
      v = 0;
      for (char ch : d) {
        if (ch < '0' || ch > '9') return false;
        v = v * 10 + std::uint64_t(ch - '0');
      }
      return true;
    };
    std::uint64_t a = 0, b = 0;
    const bool has_a = number(spec.substr(0, dash), a), has_b = number(spec.substr(dash + 1), b);
    if (!has_a && !(dash == 0 && has_b)) return false;
    if (!has_a) suffix = true;
    if (has_a && !has_b && dash + 1 != spec.size()) return false;
    if (has_a && has_b && b < a) return false;
    if (count > 1 && (suffix || previous_open || !has_a || (previous_end && a <= *previous_end))) return false;
    previous_open = has_a && !has_b;
    previous_end = has_b ? std::optional<std::uint64_t>(b) : std::nullopt;
    if (comma == std::string_view::npos) break;
    rest.remove_prefix(comma + 1);
  }
  return true;
}

}  // namespace

struct FrontServer::Conn {
  int fd = -1;
  std::string ip, local_ip;
  int port = 0, local_port = 0;
  std::string in;  // bytes received and not yet consumed start at `pos`
  std::size_t pos = 0;
  std::size_t head_len = 0;  // of the whole head at `pos` (when ready)
  std::uint64_t content_length = 0;
  bool has_body = false;
  bool chunked = false;
  std::size_t chunk_at = 0;  // chunked: the scan's offset in the body (chunked_body.hpp)
  bool body_wait = false;    // head ready, its body arriving in the poll thread (`reserved` bytes)
  std::int64_t reserved = 0;
  Clock::time_point body_start;  // the body began to wait in the poll thread
  Clock::time_point deadline;
  Clock::time_point waiting_since;  // entered the poll set (accepted, or given back by a worker)
  bool head_started = false;        // a byte of the next head has arrived
  bool lingering = false;
  std::size_t drained = 0;  // bytes dropped while lingering
  int requests = 0;

  std::size_t unread() const { return in.size() - pos; }
  void compact() {
    if (pos == 0) return;
    in.erase(0, pos);
    pos = 0;
  }
};

// What the response hook and current_client_gone() need of the stream on this thread.
class FrontStreamHandle {
 public:
  virtual ~FrontStreamHandle() = default;
  virtual bool client_gone() const = 0;
  bool close_after = false;
  bool write_failed = false;  // a write returned -1 (set once, never cleared for this request)
};

namespace {
thread_local FrontStreamHandle* current_stream = nullptr;
}

// httplib's view of one request on a connection: buffered bytes first, then the socket, every
// read bounded by read_ms and by the body deadline, at most `budget` bytes in all.
class FrontServer::ConnStream : public httplib::Stream, public FrontStreamHandle {
 public:
  ConnStream(Conn& c, const FrontLimits& l, std::size_t budget, Clock::time_point body_deadline)
      : c_(c), limits_(l), budget_(budget), deadline_(body_deadline) {}

  bool is_readable() const override { return c_.unread() > 0 || wait_fd(c_.fd, POLLIN, limits_.read_ms); }
  bool is_writable() const override { return !client_gone() && wait_fd(c_.fd, POLLOUT, limits_.write_ms); }

  ssize_t read(char* ptr, size_t size) override {
    if (budget_ == 0) return -1;
    if (c_.unread() == 0 && !fill()) return -1;
    std::size_t n = std::min({size, c_.unread(), budget_});
    std::memcpy(ptr, c_.in.data() + c_.pos, n);
    c_.pos += n;
    budget_ -= n;
    return ssize_t(n);
  }

  ssize_t write(const char* ptr, size_t size) override {
    std::size_t sent = 0;
    while (sent < size) {
      ssize_t n = ::send(c_.fd, ptr + sent, size - sent, MSG_NOSIGNAL | MSG_DONTWAIT);
      if (n > 0) {
        sent += std::size_t(n);
      } else if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) {
        if (!wait_fd(c_.fd, POLLOUT, limits_.write_ms)) return write_failed = true, -1;
      } else if (n < 0 && errno == EINTR) {
        continue;
      } else {
        peer_gone = write_failed = true;
        return -1;
      }
    }
    return ssize_t(size);
  }

  void get_remote_ip_and_port(std::string& ip, int& port) const override {
    ip = c_.ip;
    port = c_.port;
  }
  void get_local_ip_and_port(std::string& ip, int& port) const override {
    ip = c_.local_ip;
    port = c_.local_port;
  }
  socket_t socket() const override { return c_.fd; }

  // Closed or reset by the peer (a half-close counts: HTTP clients do not half-close while
  // waiting for a response).
  bool client_gone() const override {
    if (peer_gone) return true;
    pollfd p{c_.fd, POLLIN, 0};
    if (::poll(&p, 1, 0) <= 0) return false;
    if (p.revents & (POLLHUP | POLLERR)) return true;
    char b;
    return ::recv(c_.fd, &b, 1, MSG_PEEK | MSG_DONTWAIT) == 0;
  }

  bool peer_gone = false, timed_out = false;

 private:
  bool fill() {
    const auto now = Clock::now();
    if (now >= deadline_) return !(timed_out = true);
    int wait_ms = std::min(limits_.read_ms, ms_until(deadline_));
    if (!wait_fd(c_.fd, POLLIN, std::max(wait_ms, 1))) {
      if (Clock::now() >= deadline_) timed_out = true;
      return false;
    }
    c_.compact();
    std::size_t old = c_.in.size();
    c_.in.resize(old + kRecvChunk);
    ssize_t n;
    do n = ::recv(c_.fd, c_.in.data() + old, kRecvChunk, MSG_DONTWAIT);
    while (n < 0 && errno == EINTR);
    c_.in.resize(old + std::size_t(std::max<ssize_t>(n, 0)));
    if (n <= 0) {
      if (n == 0 || (errno != EAGAIN && errno != EWOULDBLOCK)) peer_gone = true;
      return false;
    }
    return true;
  }

  Conn& c_;
  const FrontLimits& limits_;
  std::size_t budget_;
  Clock::time_point deadline_;
};

bool current_client_gone() { return current_stream && current_stream->client_gone(); }
bool current_response_write_failed() { return current_stream && current_stream->write_failed; }

FrontServer::FrontServer(FrontLimits limits) : limits_(limits), cap_(limits.max_connections), nofile_(soft_nofile()) {
  if (::pipe2(wake_fds_, O_NONBLOCK | O_CLOEXEC) != 0) throw std::runtime_error("pipe2 failed");
  spare_fd_ = ::open("/dev/null", O_RDONLY | O_CLOEXEC);
  set_keep_alive_timeout(std::max(1, limits_.keep_alive_ms / 1000));
  set_keep_alive_max_count(std::size_t(limits_.max_requests_per_connection));
  set_payload_max_length(std::size_t(limits_.max_body_bytes));
  Server::set_post_routing_handler([this](const httplib::Request& req, httplib::Response& res) {
    // The stream is in an unknown state after a malformed request or an error before the body
    // was read: the connection ends with this response.
    const int s = res.status;
    const bool body = req.has_header("Content-Length") ? req.get_header_value("Content-Length") != "0"
                                                       : req.has_header("Transfer-Encoding");
    const bool close =
        req.method.empty() || s == 408 || s == 413 || s == 414 || s == 431 || (s >= 400 && body) || stopping_;
    if (close) {
      res.headers.erase("Keep-Alive");
      res.headers.erase("Connection");
      res.set_header("Connection", "close");
      if (current_stream) current_stream->close_after = true;
    }
    if (hook_) hook_(req, res);
  });
}

FrontServer::~FrontServer() {
  stop_front();
  if (listen_fd_ >= 0) ::close(listen_fd_);
  ::close(wake_fds_[0]);
  ::close(wake_fds_[1]);
  if (spare_fd_ >= 0) ::close(spare_fd_);
}

void FrontServer::set_response_hook(std::function<void(const httplib::Request&, httplib::Response&)> hook) {
  hook_ = std::move(hook);
}

int FrontServer::open_connections() const {
  std::lock_guard lock(mutex_);
  return open_;
}

int FrontServer::bind_front(const std::string& host, int port) {
  addrinfo hints{}, *res = nullptr;
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_STREAM;
  hints.ai_flags = AI_PASSIVE | AI_NUMERICSERV;
  if (getaddrinfo(host.c_str(), std::to_string(port).c_str(), &hints, &res) != 0) return -1;
  int fd = -1;
  for (addrinfo* ai = res; ai && fd < 0; ai = ai->ai_next) {
    fd = ::socket(ai->ai_family, ai->ai_socktype | SOCK_NONBLOCK | SOCK_CLOEXEC, ai->ai_protocol);
    if (fd < 0) continue;
    int yes = 1;
    setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
    if (::bind(fd, ai->ai_addr, ai->ai_addrlen) != 0 || ::listen(fd, 511) != 0) {
      ::close(fd);
      fd = -1;
    }
  }
  freeaddrinfo(res);
  if (fd < 0) return -1;
  sockaddr_storage a{};
  socklen_t len = sizeof a;
  getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len);
  int bound = 0;
  numeric_host(a, len, bound);
  bound_ = a;
  listen_fd_ = fd;
  svr_sock_ = fd;  // httplib's streaming writers stop when this is INVALID_SOCKET
  return bound;
}

void FrontServer::wake() {
  char b = 1;
  [[maybe_unused]] auto n = ::write(wake_fds_[1], &b, 1);
}

void FrontServer::stop_front() {
  stopping_ = true;
  wake();
}

void FrontServer::run_front() {
  running_ = true;
  for (int i = 0; i < limits_.workers; ++i) workers_.emplace_back([this] { worker_loop(); });
  poll_loop();
  {
    std::lock_guard lock(mutex_);
    workers_exit_ = true;
  }
  ready_cv_.notify_all();
  for (auto& t : workers_) t.join();
  workers_.clear();
  svr_sock_ = INVALID_SOCKET;
  running_ = false;
}

void FrontServer::close_conn(std::unique_ptr<Conn> c) {
  ::close(c->fd);
  std::lock_guard lock(mutex_);
  --open_;
  if (--per_client_[c->ip] <= 0) per_client_.erase(c->ip);
}

void FrontServer::answer_early(Conn& c, EarlyReply reply) {
  reply.remote = c.ip;
  std::string body = error_body(reply.status, reply.param, reply.message).dump() + "\n";
  std::string text = "HTTP/1.1 " + std::to_string(reply.status) + " " + reason(reply.status) + "\r\n";
  httplib::Response res;
  res.headers = early_reply_headers;
  if (early_reply_hook) {
    httplib::Request req;
    if (auto origin = origin_in_head(std::string_view(c.in).substr(std::min(c.pos, c.in.size()))))
      req.headers.emplace("Origin", *origin);
    early_reply_hook(req, res);
  }
  for (auto& [k, v] : res.headers) text += k + ": " + v + "\r\n";
  if (reply.status == 503) text += "Retry-After: 1\r\n";
  text +=
      "Cache-Control: no-store\r\nContent-Type: application/json\r\nContent-Length: " + std::to_string(body.size()) +
      "\r\nConnection: close\r\n\r\n" + body;
  // Small enough for the socket buffer; a client that does not read loses it.
  [[maybe_unused]] auto n = ::send(c.fd, text.data(), text.size(), MSG_NOSIGNAL | MSG_DONTWAIT);
  ::shutdown(c.fd, SHUT_WR);
  c.lingering = true;
  c.deadline = Clock::now() + kLinger;
  c.in.clear();
  c.pos = 0;
  if (on_early_reply) on_early_reply(reply);
}

FrontServer::HeadState FrontServer::check_head(Conn& c) {
  // Empty lines before a request line are ignored (RFC 9112 2.2).
  while (c.unread() > 0 && (c.in[c.pos] == '\r' || c.in[c.pos] == '\n')) ++c.pos;
  const std::string_view u(c.in.data() + c.pos, c.unread());
  std::size_t end = std::string_view::npos, term = 0;
  for (std::size_t i = u.find('\n'); i != std::string_view::npos; i = u.find('\n', i + 1)) {
    if (i + 1 < u.size() && u[i + 1] == '\n') {
      end = i;
      term = 2;
      break;
    }
    if (i + 2 < u.size() && u[i + 1] == '\r' && u[i + 2] == '\n') {
      end = i;
      term = 3;
      break;
    }
  }
  if (end == std::string_view::npos) {
    if (u.size() <= limits_.max_head_bytes) return HeadState::Partial;
    end = u.size();
  }
  if (end + term > limits_.max_head_bytes) {
    answer_early(c, {431, "",
                     "request headers over the server limit max_header_bytes = " +
                         std::to_string(limits_.max_head_bytes) + " bytes",
                     ""});
    return HeadState::Answered;
  }
  c.head_len = end + term;
  // The request line: httplib answers a malformed one with 400 but would keep the connection
  // (it never reads its Connection header); answered here, the connection ends.
  const std::string_view request_line = u.substr(0, std::min(u.find('\n'), end));
  const auto sp1 = request_line.find(' '), sp2 = request_line.rfind(' ');
  const std::string_view method = request_line.substr(0, std::min(sp1, request_line.size()));
  std::string_view version = sp2 == std::string_view::npos ? "" : request_line.substr(sp2 + 1);
  if (!version.empty() && version.back() == '\r') version.remove_suffix(1);
  {
    static const std::string_view methods[] = {"GET", "HEAD", "POST", "PUT", "DELETE", "OPTIONS", "PATCH"};
    const bool known = std::find(std::begin(methods), std::end(methods), method) != std::end(methods);
    if (sp1 == std::string_view::npos || sp1 == sp2 || !known || (version != "HTTP/1.1" && version != "HTTP/1.0")) {
      answer_early(c, {400, "",
                       "malformed request line (METHOD TARGET HTTP/1.1 expected, methods GET HEAD POST "
                       "PUT DELETE OPTIONS PATCH)",
                       ""});
      return HeadState::Answered;
    }
  }
  // The framing of the body: what the front must know to answer 413 without reading it. The
  // front and httplib must agree on where the body ends, or the rest is read as a second request
  // (smuggling, RFC 9112 11.2): every header line that two parsers could read differently is
  // refused here, and so is a body on any method but POST, which httplib would not read.
  std::string_view head = u.substr(0, end);
  std::optional<std::uint64_t> length;
  bool chunked = false, bad_length = false;
  std::string transfer_encoding;
  std::vector<std::pair<std::size_t, std::size_t>> ranges;  // Range lines (offset, length) in u
  bool honour_range = true;
  std::size_t line_start = head.find('\n');
  while (line_start != std::string_view::npos && line_start < head.size()) {
    std::size_t next = head.find('\n', line_start + 1);
    const std::size_t line_offset = line_start + 1;
    std::string line(
        head.substr(line_start + 1, (next == std::string_view::npos ? head.size() : next) - line_start - 1));
    line_start = next;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    const auto colon = line.find(':');
    const char* fault = nullptr;
    if (line[0] == ' ' || line[0] == '\t')
      fault = "a folded header line (obs-fold, RFC 9112 5.2) is not accepted";
    else if (colon == std::string::npos)
      fault = "a header line without a colon";
    else if (colon == 0 || line.find_first_of(" \t") < colon)
      fault = "whitespace in a header field name or before its colon (RFC 9112 5.1)";
    if (fault) {
      answer_early(c, {400, "", fault, ""});
      return HeadState::Answered;
    }
    std::string name = lower(line.substr(0, colon)), value = trim(line.substr(colon + 1));
    if (name == "content-length") {
      std::uint64_t v = 0;
      bool digits = !value.empty() && value.size() <= 19 &&
                    std::all_of(value.begin(), value.end(), [](char ch) { return ch >= '0' && ch <= '9'; });
      if (digits) v = std::stoull(value);
      if (!digits || (length && *length != v)) bad_length = true;
      length = v;
    } else if (name == "range") {
      // with its newline (the last line's is at `end`, outside `head`)
      ranges.emplace_back(line_offset, (next == std::string_view::npos ? end : next) + 1 - line_offset);
      honour_range = honour_range && ranges.size() == 1 && honoured_range(value);
    } else if (name == "transfer-encoding") {
      chunked = true;
      if (!transfer_encoding.empty()) transfer_encoding += ", ";
      transfer_encoding += lower(value);
    }
  }
  if (bad_length || (length && chunked)) {
    answer_early(c,
                 {400, "Content-Length", "Content-Length must be one decimal number, without Transfer-Encoding", ""});
    return HeadState::Answered;
  }
  if (chunked && version == "HTTP/1.0") {
    answer_early(c, {400, "Transfer-Encoding", "Transfer-Encoding is not allowed on an HTTP/1.0 request", ""});
    return HeadState::Answered;
  }
  if (chunked && transfer_encoding != "chunked") {
    answer_early(
        c, {501, "Transfer-Encoding",
            "Transfer-Encoding must be exactly \"chunked\" (got \"" + transfer_encoding.substr(0, 64) + "\")", ""});
    return HeadState::Answered;
  }
  if (method != "POST" && (chunked || length.value_or(0) > 0)) {
    answer_early(c, {400, "body", std::string(method) + " requests carry no body (only POST reads one)", ""});
    return HeadState::Answered;
  }
  if (length && *length > std::uint64_t(limits_.max_body_bytes)) {
    answer_early(c, {413, "body",
                     "request body of " + std::to_string(*length) +
                         " bytes exceeds the server limit max_body_bytes = " + std::to_string(limits_.max_body_bytes),
                     ""});
    return HeadState::Answered;
  }
  c.content_length = length.value_or(0);
  c.has_body = chunked || c.content_length > 0;
  c.chunked = chunked;
  c.chunk_at = 0;
  if (!honour_range)  // the head without its Range lines: httplib then serves the whole body
    for (auto it = ranges.rbegin(); it != ranges.rend(); ++it) {
      c.in.erase(c.pos + it->first, it->second);
      c.head_len -= it->second;
    }
  return HeadState::Ready;
}

ChunkedScan FrontServer::body_state(Conn& c) {
  if (!c.has_body) return ChunkedScan::Whole;
  if (!c.chunked) return c.unread() >= c.head_len + c.content_length ? ChunkedScan::Whole : ChunkedScan::More;
  return scan_chunked(std::string_view(c.in).substr(c.pos + c.head_len), c.chunk_at);
}

bool FrontServer::body_complete(Conn& c) { return body_state(c) == ChunkedScan::Whole; }

Clock::time_point FrontServer::body_deadline(const Conn& c) const {
  // Content-Length: the whole length at the rate. Chunked (no length): the bytes so far, so the
  // deadline moves on as they arrive, at no less than the rate on average.
  const std::int64_t bytes = c.chunked ? std::int64_t(c.unread() - c.head_len) : std::int64_t(c.content_length);
  const std::int64_t rate_ms = 1000 + bytes * 1000 / std::max<std::int64_t>(1, limits_.min_body_bytes_per_s);
  return c.body_start + milliseconds(std::min<std::int64_t>(limits_.body_ms, rate_ms));
}

void FrontServer::answer_bad_chunking(Conn& c) {
  answer_early(c, {400, "body",
                   "malformed chunked body (each chunk size 1 to 15 hex digits with an optional ;extension and "
                   "CRLF, each chunk's data and the last chunk followed by CRLF, no trailer fields)",
                   ""});
}

bool FrontServer::wait_for_body(Conn& c) {
  const ChunkedScan state = body_state(c);
  if (state == ChunkedScan::Bad) {
    answer_bad_chunking(c);
    return true;
  }
  // A chunked body reserves the most it may take; bodies past the poller's budget go to a worker.
  const std::int64_t reserve =
      c.chunked ? limits_.max_body_bytes + std::int64_t(kChunkFraming) : std::int64_t(c.content_length);
  if (state == ChunkedScan::Whole || buffered_bodies_ + reserve > limits_.max_buffered_body_bytes) return false;
  c.body_wait = true;
  c.reserved = reserve;
  buffered_bodies_ += reserve;
  c.body_start = Clock::now();
  c.deadline = body_deadline(c);
  return true;
}

void FrontServer::release_body(Conn& c) {
  if (!c.body_wait) return;
  c.body_wait = false;
  buffered_bodies_ -= c.reserved;
  c.reserved = 0;
}

bool FrontServer::evict_oldest(std::vector<std::unique_ptr<Conn>>& conns) {
  // Connections in body_wait have a request in progress; those on workers are not in `conns`.
  std::unique_ptr<Conn>* oldest = nullptr;
  for (auto& c : conns)
    if (c && !c->body_wait && (!oldest || c->waiting_since < (*oldest)->waiting_since)) oldest = &c;
  if (!oldest) return false;
  ++evicted_;
  close_conn(std::move(*oldest));
  return true;
}

void FrontServer::refuse_without_descriptor() {
  if (spare_fd_ < 0) return;
  ::close(spare_fd_);
  spare_fd_ = -1;
  int fd = ::accept4(listen_fd_, nullptr, nullptr, SOCK_NONBLOCK | SOCK_CLOEXEC);
  if (fd >= 0) {
    static constexpr std::string_view reply =
        "HTTP/1.1 503 Service Unavailable\r\nRetry-After: 1\r\nContent-Length: 0\r\nConnection: close\r\n\r\n";
    [[maybe_unused]] auto n = ::send(fd, reply.data(), reply.size(), MSG_NOSIGNAL | MSG_DONTWAIT);
    ::close(fd);
    if (on_early_reply) on_early_reply({503, "", "out of file descriptors (RLIMIT_NOFILE)", ""});
  }
  spare_fd_ = ::open("/dev/null", O_RDONLY | O_CLOEXEC);
}

void FrontServer::follow_descriptor_limit(std::vector<std::unique_ptr<Conn>>& conns) {
  const long long nofile = soft_nofile();
  if (nofile == nofile_) return;
  nofile_ = nofile;
  // Fitted before accept reaches EMFILE: at EMFILE no descriptor is left for anything (a tile
  // file; under UBSan, the pipe its vptr check probes memory with, whose failure aborted the
  // sanitizer build's server in OutOfDescriptorsThePollThreadDoesNotSpin).
  std::string notice;
  int fitted = 1;
  try {
    fitted = fit_connections_to_descriptors(limits_.max_connections, notice);
  } catch (const std::exception&) {  // no room at all: one connection at a time
  }
  if (fitted != cap_ && on_warning)
    on_warning("RLIMIT_NOFILE is now " + (nofile < 0 ? std::string("unlimited") : std::to_string(nofile)) +
               ": connection cap " + std::to_string(cap_) + " -> " + std::to_string(fitted) + " (" +
               std::to_string(kDescriptorReserve) + " descriptors kept for files)");
  cap_ = fitted;
  while (open_connections() > cap_ && evict_oldest(conns)) {
  }
}

void FrontServer::accept_ready(std::vector<std::unique_ptr<Conn>>& conns) {
  follow_descriptor_limit(conns);
  while (true) {
    sockaddr_storage a{};
    socklen_t len = sizeof a;
    int fd = ::accept4(listen_fd_, reinterpret_cast<sockaddr*>(&a), &len, SOCK_NONBLOCK | SOCK_CLOEXEC);
    if (fd < 0) {
      if (errno != EMFILE && errno != ENFILE) return;  // EAGAIN: the backlog is empty
      // Out of descriptors while the listening socket stays readable: the cap comes down to
      // leave kFilesHeadroom descriptors for the requests' files, the oldest waiting connections
      // close to get there; with none to close, one connection is refused and accepting pauses.
      const int open = open_connections();
      if (open - kFilesHeadroom < cap_) {
        cap_ = std::max(1, open - kFilesHeadroom);
        if (on_warning)
          on_warning("out of file descriptors (RLIMIT_NOFILE) at " + std::to_string(open) +
                     " connections: connection cap lowered to " + std::to_string(cap_));
      }
      bool freed = false;
      while (open_connections() >= cap_ && evict_oldest(conns)) freed = true;
      if (freed) continue;
      refuse_without_descriptor();
      accept_paused_until_ = Clock::now() + kAcceptPause;
      return;
    }
    auto c = std::make_unique<Conn>();
    c->fd = fd;
    c->ip = numeric_host(a, len, c->port);
    sockaddr_storage l{};
    socklen_t llen = sizeof l;
    getsockname(fd, reinterpret_cast<sockaddr*>(&l), &llen);
    c->local_ip = numeric_host(l, llen, c->local_port);
    int yes = 1;
    setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &yes, sizeof yes);
    c->waiting_since = Clock::now();
    c->deadline = c->waiting_since + milliseconds(limits_.head_ms);
    // At the cap, the oldest connection with no request in progress makes room.
    if (open_connections() >= cap_) evict_oldest(conns);
    bool over_client = false, over_total = false;
    {
      std::lock_guard lock(mutex_);
      over_total = open_ >= cap_;
      over_client = per_client_[c->ip] >= limits_.max_connections_per_client;
      if (!over_total) {
        ++open_;
        ++per_client_[c->ip];
      } else if (per_client_[c->ip] == 0) {
        per_client_.erase(c->ip);
      }
    }
    if (over_total) {  // every connection has a request in progress: no room even to linger
      ::close(fd);
      if (on_early_reply) on_early_reply({503, "", "connection limit max_connections reached", c->ip});
      continue;
    }
    if (over_client)
      answer_early(*c, {503, "",
                        "too many connections from " + c->ip + " (limit max_connections_per_client = " +
                            std::to_string(limits_.max_connections_per_client) + ")",
                        ""});
    conns.push_back(std::move(c));
  }
}

void FrontServer::poll_loop() {
  std::vector<std::unique_ptr<Conn>> conns;
  std::vector<pollfd> fds;
  bool listening = true;
  while (true) {
    std::vector<std::unique_ptr<Conn>> back;
    {
      std::lock_guard lock(mutex_);
      back.swap(returned_);
    }
    const auto now = Clock::now();
    for (auto& c : back) {
      c->waiting_since = now;
      if (c->lingering) {
        c->deadline = now + kLinger;
      } else {
        c->head_started = c->unread() > 0;
        c->deadline = now + milliseconds(c->head_started ? limits_.head_ms : limits_.keep_alive_ms);
        // A pipelined head whose body has not all arrived (serve() gave it back): its body waits here.
        if (c->head_started && c->head_len > 0 && check_head(*c) == HeadState::Ready && !wait_for_body(*c)) {
          {
            std::lock_guard lock(mutex_);
            ready_.push_back(std::move(c));
          }
          ready_cv_.notify_one();
          continue;
        }
      }
      conns.push_back(std::move(c));
    }
    if (stopping_) {
      if (listening) ::close(listen_fd_), listen_fd_ = -1, listening = false;
      for (auto& c : conns) {
        release_body(*c);
        close_conn(std::move(c));
      }
      conns.clear();
      std::lock_guard lock(mutex_);
      if (returned_.empty()) {
        poller_exited_ = true;
        return;
      }
      continue;
    }

    fds.clear();
    fds.push_back({wake_fds_[0], POLLIN, 0});
    // At the cap, accepting goes on while a waiting connection can make room (evict_oldest).
    const bool room = open_connections() < cap_ ||
                      std::any_of(conns.begin(), conns.end(), [](const auto& c) { return !c->body_wait; });
    const bool paused = Clock::now() < accept_paused_until_;
    fds.push_back({listening && room && !paused ? listen_fd_ : -1, POLLIN, 0});
    int timeout = paused ? std::max(1, ms_until(accept_paused_until_)) : 1000;
    for (auto& c : conns) {
      fds.push_back({c->fd, POLLIN, 0});
      timeout = std::min(timeout, ms_until(c->deadline));
    }
    int r = ::poll(fds.data(), fds.size(), timeout);
    if (r < 0 && errno != EINTR) continue;
    if (fds[0].revents & POLLIN) {
      char buf[64];
      while (::read(wake_fds_[0], buf, sizeof buf) > 0) {
      }
    }
    const std::size_t polled = conns.size();
    for (std::size_t i = 0; i < polled; ++i) {
      Conn& c = *conns[i];
      const short ev = fds[i + 2].revents;
      if (ev == 0) continue;
      char sink[kRecvChunk];
      if (c.lingering) {  // drain and drop until the peer closes or the time is up
        ssize_t n = ::recv(c.fd, sink, sizeof sink, MSG_DONTWAIT);
        c.drained += std::size_t(std::max<ssize_t>(n, 0));
        if (n == 0 || (n < 0 && errno != EAGAIN && errno != EINTR) || c.drained >= kLingerBytes)
          close_conn(std::move(conns[i]));
        continue;
      }
      std::size_t room =
          c.body_wait
              ? std::size_t(std::max<std::int64_t>(0, std::int64_t(c.head_len) + c.reserved - std::int64_t(c.unread())))
              : limits_.max_head_bytes + 1 - std::min(limits_.max_head_bytes, c.unread()) + 4;
      if (c.body_wait && room == 0) {  // a chunked body that has not ended within its reservation
        release_body(c);
        answer_early(c, {413, "body",
                         "chunked request body exceeds the server limit max_body_bytes = " +
                             std::to_string(limits_.max_body_bytes),
                         ""});
        continue;
      }
      ssize_t n = ::recv(c.fd, sink, std::min(sizeof sink, room), MSG_DONTWAIT);
      if (n == 0 || (n < 0 && errno != EAGAIN && errno != EINTR)) {
        release_body(c);
        close_conn(std::move(conns[i]));
        continue;
      }
      if (n < 0) continue;
      c.in.append(sink, std::size_t(n));
      if (c.body_wait) {
        const ChunkedScan state = body_state(c);
        if (state == ChunkedScan::More) {
          if (c.chunked) c.deadline = body_deadline(c);
          continue;
        }
        release_body(c);
        if (state == ChunkedScan::Bad) {
          answer_bad_chunking(c);
          continue;
        }
        {
          std::lock_guard lock(mutex_);
          ready_.push_back(std::move(conns[i]));
        }
        ready_cv_.notify_one();
        continue;
      }
      if (!c.head_started) {
        c.head_started = true;
        c.deadline = Clock::now() + milliseconds(limits_.head_ms);
      }
      HeadState s = check_head(c);
      if (s == HeadState::Ready && !wait_for_body(c)) {
        {
          std::lock_guard lock(mutex_);
          ready_.push_back(std::move(conns[i]));
        }
        ready_cv_.notify_one();
      }
    }
    if (fds[1].revents & POLLIN) accept_ready(conns);
    const auto after = Clock::now();
    for (auto& c : conns) {
      if (!c || after < c->deadline) continue;
      if (c->lingering || !c->head_started) {
        close_conn(std::move(c));  // done lingering, or idle: nothing to answer
      } else if (c->body_wait) {
        release_body(*c);
        answer_early(*c, {408, "body",
                          "request body did not arrive within body_ms = " + std::to_string(limits_.body_ms) +
                              " ms or at " + std::to_string(limits_.min_body_bytes_per_s) + " bytes/s",
                          ""});
      } else {
        answer_early(
            *c,
            {408, "", "request headers did not arrive within read_s = " + std::to_string(limits_.head_ms / 1000) + " s",
             ""});
      }
    }
    conns.erase(std::remove(conns.begin(), conns.end(), nullptr), conns.end());
  }
}

void FrontServer::give_back(std::unique_ptr<Conn> c) {
  {
    std::lock_guard lock(mutex_);
    if (!poller_exited_) {
      returned_.push_back(std::move(c));
    }
  }
  if (c) {
    close_conn(std::move(c));
    return;
  }
  wake();
}

void FrontServer::worker_loop() {
  while (true) {
    std::unique_ptr<Conn> c;
    {
      std::unique_lock lock(mutex_);
      ready_cv_.wait(lock, [this] { return !ready_.empty() || workers_exit_; });
      if (ready_.empty()) return;
      c = std::move(ready_.front());
      ready_.pop_front();
    }
    serve(std::move(c));
  }
}

void FrontServer::serve(std::unique_ptr<Conn> c) {
  while (true) {
    // The whole body must arrive within body_ms; the grace second lets a route's own body
    // deadline (which starts a little later) be the one that answers 408.
    auto deadline = Clock::now() + milliseconds(limits_.body_ms) + milliseconds(1000);
    std::size_t budget = c->head_len + std::size_t(limits_.max_body_bytes) + kChunkFraming;
    ConnStream stream(*c, limits_, budget, deadline);
    current_stream = &stream;
    ++c->requests;
    bool close_connection = stopping_ || c->requests >= limits_.max_requests_per_connection;
    bool connection_closed = false;
    bool ok = process_request(stream, close_connection, connection_closed, nullptr);
    current_stream = nullptr;
    if (!ok || stream.peer_gone) return close_conn(std::move(c));
    if (connection_closed || close_connection || stream.close_after || stream.timed_out || stopping_) {
      ::shutdown(c->fd, SHUT_WR);
      c->lingering = true;
      c->in.clear();
      c->pos = 0;
      return give_back(std::move(c));
    }
    c->compact();
    c->head_len = 0;
    HeadState s = check_head(*c);
    if (s == HeadState::Ready && body_complete(*c)) continue;  // pipelined: the next request is here already
    return give_back(std::move(c));                            // the poller waits for the rest of the head or body
  }
}

}  // namespace voxel::server
