#pragma once
// The front of `nctd serve` (issue 31): holds every client connection while its request arrives, on one
// thread (epoll), and hands it to a thread only once it is in. cpp-httplib 0.11 gives each connection a
// thread of a fixed pool from accept() on and reads the request there with a timeout that restarts with
// every byte: more trickling clients than threads held every thread, and `/health` waited for one. Here a
// client that trickles costs a descriptor and its bytes so far, not a thread, and is cut at its deadline.
//
// What "in" means: the request line and headers, and a body of a declared Content-Length up to
// max_front_body_bytes (while the bytes the front holds stay within front_budget_bytes). A larger, chunked or
// Expect: 100-continue body is read on the lane's thread, with its deadline counted from the headers' arrival.
//
// Two lanes of threads serve the connections: a small one for requests without a body (GET and HEAD without
// Content-Length or Transfer-Encoding: `/health`, `/methods`), and the main one for the rest. After a reply
// a kept-alive connection comes back to the front to wait for its next request.
//
// The front knows nothing of HTTP beyond where a header block ends and what body it announces.
#include <chrono>
#include <cstddef>
#include <functional>
#include <memory>
#include <string>

namespace nctd::service {

// A client connection between the front and a lane.
struct ClientConnection {
  using Clock = std::chrono::steady_clock;
  int fd = -1;
  // Bytes read from the socket but not yet parsed: the request the front has read, and whatever the client
  // sent after it (a next request sent before the last reply).
  std::string buffered;
  Clock::time_point since;       // accepted, or its last reply: the header deadline counts from here
  Clock::time_point headers_at;  // when the current request's headers were all in: its body's deadline counts
                                 // from here (the epoch: not yet)
  int requests = 0;              // served so far (counted by the server)
  bool body_read = false;        // the current request's whole body is in `buffered` (read by the front)
  size_t body_in_front = 0;      // bytes of it (or more: the next request's) the front had read
  // Reply bytes the socket did not take at once: the front sends them (a lane thread never waits for a client
  // to read), within write_timeout_s.
  std::string outgoing;
  // What follows the reply (set by the server): the next request, or a close after the refusal's linger
  // (what the client still sends is dropped for 0.5 s), or a close.
  enum class After { Read, Linger, Close };
  After after = After::Read;
};

// Why the front refused a request's body itself.
struct BodyRefusal {
  bool stalled = false;      // nothing came for read_timeout_s (else: the deadline passed)
  size_t received = 0;       // body bytes that had arrived
  std::string declared;      // its Content-Length
  std::string request_line;  // for the access log
  double seconds = 0;        // since the headers were in
  bool stopping = false;     // the stop's grace passed (then: not the deadline, nor a stall)
};

struct FrontOptions {
  // A request's line and headers must all arrive within this of the connection's start or of its last
  // reply, else the connection is closed (without a reply, as nothing of a request can be answered).
  double header_timeout_s = 10;
  // A body read by the front must arrive within header_timeout_s of the headers plus 1 s per
  // min_body_bytes_per_s bytes received so far, and never stop for read_timeout_s (the server's rule, which
  // a lane applies to the bodies it reads).
  double read_timeout_s = 10;
  double min_body_bytes_per_s = 64 * 1024;
  // A connection that has sent nothing at all this long since its start or its last reply is closed.
  double idle_timeout_s = 1;
  // Once drain() has begun, a request still arriving at the front has this long more (or its own deadline,
  // when sooner): its headers, else the connection is closed; its body, else on_body_refused (stopping).
  double stop_grace_s = 2;
  double write_timeout_s = 10;         // a reply the client does not read within this is dropped, with its connection
  int threads = 64;                    // the main lane: requests with a body
  size_t max_queued = 256;             // requests waiting for a main-lane thread; one more is answered 503 (on_busy)
  int fast_threads = 2;                // the lane of requests without a body
  size_t max_connections = 4096;       // held at once (front and lanes); beyond, the front sheds
  size_t max_header_bytes = 64 << 10;  // a header block this long without its end is refused
  size_t max_front_body_bytes = 1 << 20;          // declared bodies up to this are read by the front
  size_t front_budget_bytes = size_t{256} << 20;  // bytes the front holds in all; beyond, a body goes to a lane
  // Called on the front's thread to write a refusal (best effort, without blocking): the header block passed
  // max_header_bytes; a body the front was reading stalled or passed its deadline. The connection's write
  // side is closed after it, what the client still sends is dropped for 0.5 s, and it is closed.
  std::function<void(int fd)> on_headers_too_large;
  std::function<void(int fd, const BodyRefusal&)> on_body_refused;
  std::function<void(int fd, const std::string& request_line)> on_busy;
};

class ConnectionFront {
 public:
  // Serves one request of the connection on a lane's thread; true: the connection stays open for another.
  using Serve = std::function<bool(ClientConnection&)>;
  ConnectionFront(FrontOptions options, Serve serve);
  ~ConnectionFront();  // drain()
  ConnectionFront(const ConnectionFront&) = delete;
  ConnectionFront& operator=(const ConnectionFront&) = delete;

  // A newly accepted socket; the front owns it from now. Over max_connections, the front closes the
  // kept-alive connection idle longest, else the one whose request has been arriving longest, else the new one.
  void add(int fd);
  // Thread-safe. Takes no new connection; closes those idle (no byte of a request since their start or last
  // reply) and every kept-alive one once answered; returns when every other has been answered (or has passed
  // its deadline). Idempotent.
  void drain();
  // Connections held (arriving, queued or being served); for tests.
  size_t held() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Where the header block of the request starting at `bytes` ends (one past its blank line), or npos.
size_t header_block_end(const std::string& bytes);
// What a complete header block announces of its body, as httplib reads it: a body only for POST, PUT, PATCH,
// PRI and DELETE (a GET's Content-Length is not read there: what follows is the next request), a header name
// exactly as written before its colon.
struct BodyAnnounced {
  bool none = false;        // a method httplib reads no body for: served on the lane without bodies
  bool has_length = false;  // a Content-Length of digits, no Transfer-Encoding, no Expect
  size_t length = 0;
  std::string declared;  // the Content-Length as written
};
BodyAnnounced body_announced(const std::string& header_block);

}  // namespace nctd::service
