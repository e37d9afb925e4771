#pragma once
// `nctd serve` (issue 15): the endpoints of service/handlers.h over HTTP
// (Debian's cpp-httplib), with what a service facing other software needs:
//   - bound to 127.0.0.1 unless told otherwise;
//   - a body size limit (413), a cap on every solve's time limit;
//   - at most `workers` POST requests (solves, and checks, evaluations and
//     reports, which build the whole day) at once and `queue` waiting,
//     beyond which a request is refused at once with 503 and Retry-After;
//   - a solve whose client hangs up is stopped through its stop token;
//   - optional bearer-token auth (401; GET /health stays open);
//   - stop(): the solves under way are stopped with their best plan so far
//     and every accepted request is answered before run() returns;
//   - one JSON line per request in the access log;
//   - async jobs (POST /jobs, GET and DELETE /jobs/ID) on the same workers, and GET /openapi.json, whose
//     table of paths gives a known path asked with another method 405 and Allow.
#include <atomic>
#include <cstddef>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "service/handlers.h"

namespace nctd::service {

struct ServeOptions {
  std::string host = "127.0.0.1";
  int port = 8080;  // 0: any free port (bind() returns it)
  int workers = 2;  // POST requests handled at once
  int queue = 8;    // POST requests waiting for a worker; one more is refused (503)
  size_t max_body_bytes = 8 << 20;
  Limits limits;  // the sync solves' cap (--max-time-limit) and the models directory (--models-dir)
  // Async jobs (service/jobs.h): their time limit is capped here instead (--job-time-limit); finished jobs
  // are kept at most jobs_kept of them and job_kept_s seconds.
  double job_time_limit_s = 600;
  size_t jobs_kept = 100;
  double job_kept_s = 3600;
  std::string token;  // "": no auth
  // Connections are held by a front thread (epoll) while their request line and headers arrive, and only
  // then served on a thread: requests without a body (GET /health, /methods) on a lane of 2 threads of their
  // own, the rest on `connection_threads` (bodies are read there, up to their deadline). A trickling client
  // costs a descriptor, not a thread (service/connection_front.h).
  int connection_threads = 64;
  // Requests with a body waiting for one of those threads; one more is answered 503 with Retry-After (the
  // bytes they hold are bounded by this times 1 MiB, besides the front's own 256 MiB).
  size_t connection_queue = 256;
  // Connections held at once; beyond, the one idle longest, else the one sending its headers longest, is
  // closed (capped by the descriptor limit, which start-up raises to its hard limit, at most 65 536).
  size_t max_connections = 4096;
  size_t max_header_bytes = 64 << 10;  // a longer request line and headers: 431
  int backlog = 512;                   // connections the kernel queues for accept() (capped by net.core.somaxconn)
  int read_timeout_s = 10;             // a body that stops arriving this long is answered 408
  // A request's line and headers must all arrive within this of the connection's start (or of its last
  // reply), else the connection is closed; its body must arrive within this of the headers plus 1 s per
  // min_body_bytes_per_s bytes received so far (else 408), so that a large body sent steadily is read
  // whole. A client sending one byte at a time cannot extend either. (`nctd serve --request-timeout`.)
  // A connection that sends nothing for 1 s after its start or its last reply is closed.
  double request_timeout_s = 10;
  double min_body_bytes_per_s = 64 * 1024;
  // Where the access log goes, one JSON object per line (default: none).
  std::function<void(const std::string&)> log;
};

class Server {
 public:
  explicit Server(ServeOptions options);
  ~Server();
  Server(const Server&) = delete;
  Server& operator=(const Server&) = delete;

  // Binds the socket; returns the port. InputError("--port", ...) when it cannot.
  int bind();
  // Serves until stop(); returns once every accepted request has been answered.
  void run();
  // Thread-safe, also from a signal-watching thread: stops the solves under way and ends run().
  void stop();
  int in_flight() const;

  // The bytes of one connection handled as a connection's thread handles them, without a socket: request
  // line and headers, the hooks (methods, deadlines, auth), the body with its limits and encodings, the
  // endpoints, the access log; up to 8 requests one after the other while the connection stays open. Returns
  // what was written back, one string per reply. Needs no bind(); for the fuzz target
  // (fuzz/fuzz_request.cpp) and tests. A connection that sends nothing more reads as closed.
  std::vector<std::string> handle_bytes(const std::string& bytes);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace nctd::service
