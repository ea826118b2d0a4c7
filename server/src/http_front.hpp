#pragma once
// The connection front of the server: httplib parses, routes and writes, but its own accept loop
// gives each connection a worker thread for its whole life, so slow or idle clients (slowloris,
// idle keep-alive, byte-a-time headers) hold every worker. Here one poll() thread owns every
// connection that is waiting for a request head; a worker only gets a connection whose whole head
// has arrived, and gives it back after the response. What the front enforces
// (docs/hardening.md):
//   - a whole-head deadline (head_ms from the first byte or from accept; 408 when it passes with
//     a partial head, silent close when nothing arrived) and a head size cap (431);
//   - a cap on open connections in all and per client address (503 and close); at the cap in all,
//     the oldest connection waiting in the poll set with no request in progress (idle keep-alive
//     or a head still arriving) is closed to make room, so idle floods cannot shut clients out;
//   - RLIMIT_NOFILE changed while running, the cap is fitted to it again at the next accept;
//   - out of descriptors (EMFILE/ENFILE), the cap comes down to leave a few descriptors for
//     files and the oldest such connections close to meet it, or else a spare descriptor is spent
//     to accept and refuse one connection and accepting pauses for a moment, so a readable
//     listening socket cannot make the poll thread spin;
//   - Content-Length over the body limit answered 413 at once, the body never read; a body
//     waits in the poll thread (no worker) until it is whole, for at most body_ms and at no less
//     than min_body_bytes_per_s (408 otherwise), up to max_buffered_body_bytes in all (beyond, a
//     worker reads the rest); a chunked one reserves max_body_bytes and its framing is checked
//     as it arrives (400 for framing httplib could read differently, 413 past the limit);
//   - idle keep-alive connections wait in the poll set (no worker) for at most keep_alive_ms;
//   - pipelined requests: bytes after a request stay buffered and are served in order;
//   - an error reply that leaves the stream in an unknown state closes the connection.
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <httplib.h>

#include "chunked_body.hpp"

namespace voxel::server {

struct FrontLimits {
  int workers = 16;                       // threads running requests
  std::size_t max_head_bytes = 65536;     // request line + headers
  int head_ms = 5000;                     // whole head deadline
  int read_ms = 5000;                     // each body read
  int write_ms = 10000;                   // each write
  int keep_alive_ms = 5000;               // idle time between requests
  int body_ms = 10000;                    // whole body deadline (from the end of the head)
  std::int64_t max_body_bytes = 1 << 20;  // Content-Length above: 413 without reading
  int max_connections = 512;              // open connections, in all (fds stay < FD_SETSIZE)
                                          // (see descriptor_budget.hpp)
  int max_connections_per_client = 128;   // open connections from one client address
  int max_requests_per_connection = 1000;
  // A body waiting in the poll thread must arrive within min(body_ms, 1 s + length at this rate).
  std::int64_t min_body_bytes_per_s = 8192;
  std::int64_t max_buffered_body_bytes = std::int64_t(64) << 20;  // bodies waiting in the poll thread, in all
};

// An answer the front gives itself (no route ran): status, header or parameter, message.
struct EarlyReply {
  int status;
  std::string param, message, remote;
};

class FrontServer : public httplib::Server {
 public:
  explicit FrontServer(FrontLimits limits);
  ~FrontServer() override;

  // Listens on host:port (0: any free port); returns the port or -1.
  int bind_front(const std::string& host, int port);
  // The address bind_front bound (family AF_UNSPEC before).
  const sockaddr_storage& bound_address() const { return bound_; }
  // Serves until stop_front(); returns after every worker has finished its connection.
  void run_front();
  // Stops accepting, closes idle connections, lets in-flight requests finish. Any thread.
  void stop_front();
  bool front_running() const { return running_; }

  // Called for each response the routes or httplib produced, before it is written (in place of
  // httplib's post-routing handler, which the front uses itself).
  void set_response_hook(std::function<void(const httplib::Request&, httplib::Response&)> hook);
  // Observes each early reply (metrics, log); set before bind_front. Runs on the poll thread.
  std::function<void(const EarlyReply&)> on_early_reply;
  // Observes the front's own warnings (the cap lowered out of descriptors); set before bind_front.
  std::function<void(const std::string&)> on_warning;
  // Headers every early reply carries besides Content-Type, Content-Length, Connection.
  httplib::Headers early_reply_headers;
  // Called for each early reply, before it is written, with the request's Origin header when the
  // head got that far (the only header it holds) and the reply's headers to change (CORS, which
  // must follow the rule of every other reply). Set before bind_front. Runs on the poll thread.
  std::function<void(const httplib::Request&, httplib::Response&)> early_reply_hook;

  // Open connections (for tests and /metrics).
  int open_connections() const;
  // Connections closed to make room (at the cap or out of descriptors), since start.
  std::int64_t evicted_connections() const { return evicted_; }

 private:
  struct Conn;
  class ConnStream;
  enum class HeadState { Partial, Ready, Answered };
  void poll_loop();
  void worker_loop();
  void accept_ready(std::vector<std::unique_ptr<Conn>>& conns);
  // RLIMIT_NOFILE changed under the running server (prlimit): the cap is fitted to it again, as
  // at start, and connections over it close, oldest waiting first. Poll thread, before accepting.
  void follow_descriptor_limit(std::vector<std::unique_ptr<Conn>>& conns);
  // Closes the connection of `conns` that has waited longest with no request in progress
  // (idle, a partial head, or lingering after an early reply); false when there is none.
  bool evict_oldest(std::vector<std::unique_ptr<Conn>>& conns);
  // Out of descriptors: accepts one connection on the spare descriptor, refuses it with 503.
  void refuse_without_descriptor();
  // Whether c's buffer holds a whole request head; answers 400/413/431 itself (Answered: the
  // connection is lingering then).
  HeadState check_head(Conn& c);
  // After check_head said Ready: whether the body still has to arrive (then the connection waits
  // in the poll set, its length reserved) or the connection can go to a worker. Poll thread only.
  // (true also when the body's chunked framing is bad: answered 400, the connection lingering).
  bool wait_for_body(Conn& c);
  // Whether the body has arrived whole (More/Whole/Bad: chunked framing is scanned as it comes).
  ChunkedScan body_state(Conn& c);
  bool body_complete(Conn& c);
  // When a body waiting in the poll thread must have arrived (body_ms and min_body_bytes_per_s).
  std::chrono::steady_clock::time_point body_deadline(const Conn& c) const;
  void answer_bad_chunking(Conn& c);
  void release_body(Conn& c);
  void serve(std::unique_ptr<Conn> c);
  // Sends the reply, half-closes and marks the connection lingering (its unread input is
  // drained for a moment so that closing does not reset the reply away).
  void answer_early(Conn& c, EarlyReply reply);
  void give_back(std::unique_ptr<Conn> c);  // worker -> poller (keep-alive or lingering)
  void close_conn(std::unique_ptr<Conn> c);
  void wake();

  FrontLimits limits_;
  std::function<void(const httplib::Request&, httplib::Response&)> hook_;
  int listen_fd_ = -1;
  int spare_fd_ = -1;      // /dev/null, given up to accept-and-refuse when out of descriptors
  int cap_;                // max_connections, lowered when accept meets EMFILE below it (poll thread)
  long long nofile_ = -1;  // RLIMIT_NOFILE (soft) the cap was last fitted to; -1 unlimited
  std::chrono::steady_clock::time_point accept_paused_until_{};  // poll thread only
  std::atomic<std::int64_t> evicted_{0};
  sockaddr_storage bound_{};
  int wake_fds_[2] = {-1, -1};
  std::atomic<bool> stopping_{false}, running_{false};

  mutable std::mutex mutex_;
  std::condition_variable ready_cv_;
  std::deque<std::unique_ptr<Conn>> ready_;      // whole head buffered: for a worker
  std::vector<std::unique_ptr<Conn>> returned_;  // keep-alive, back from a worker: for the poller
  std::map<std::string, int> per_client_;
  std::int64_t buffered_bodies_ = 0;  // lengths reserved by connections in body_wait (poll thread)
  int open_ = 0;
  bool workers_exit_ = false, poller_exited_ = false;
  std::vector<std::thread> workers_;
};

// Whether the client of the request running on this thread has gone (closed or reset its
// connection). Long work (flyover planning and frames) polls it to stop early. False when the
// thread is not serving a request.
bool current_client_gone();
// Whether a write of the response on this thread has failed (the client gone, or a write over
// write_ms) since its request began. A streamed response is whole when done() was called and
// this is false. False when the thread is not serving a request.
bool current_response_write_failed();

}  // namespace voxel::server
