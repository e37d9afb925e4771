#include "service/server.h"

#include <arpa/inet.h>
#include <fcntl.h>
#include <httplib.h>
#include <netdb.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/resource.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdint>
#include <ctime>
#include <list>
#include <mutex>
#include <nlohmann/json.hpp>
#include <set>
#include <thread>
#include <utility>
#include <vector>

#include "core/errors.h"
#include "core/fmt_detail.h"
#include "core/timestamp.h"
#include "io/json_text.h"
#include "service/connection_front.h"
#include "service/jobs.h"
#include "service/openapi.h"

namespace nctd::service {

namespace {

using Clock = std::chrono::steady_clock;

// What the access log needs of the request being handled on this thread
// (httplib calls the logger on the handler's thread, after it). Reset after each reply, so that a request
// httplib answers without our pre-routing hook (a bad request line) sees none of the last one's.
struct RequestLog {
  Clock::time_point start;
  std::string instance;
  int users = -1;
  // The request was answered before its body was read (415, 405, 413, 408, POST 404): the connection is
  // closed after the reply, since what is left of the body cannot be parsed as the next request.
  bool close_after = false;
  std::string error;  // an error reply's message, for the log line (a client that hung up reads no reply)
  int fd = -1;        // the connection's socket (-1: none, as in handle_bytes)
};
thread_local RequestLog current_log;
// The socket of the connection this lane thread serves (-1: none).
thread_local int current_fd = -1;
// When its request's headers were all in (the epoch: unknown, as in handle_bytes): a body's deadline counts
// from here.
thread_local Clock::time_point current_headers_at;
// Whether the front has read its whole body (it kept the deadline then; here the body comes from memory).
thread_local bool current_body_read = false;
thread_local size_t current_body_in_front = 0;
// Whether the lane's stream stopped a read at the body's deadline (SocketStream::overdue).
thread_local const bool* current_overdue = nullptr;
// Requests served on one kept-alive connection before it is closed.
constexpr int kKeepAliveRequests = 100;
// Whether the last reply on this thread closed its connection (close_after), for handle_bytes.
thread_local bool last_reply_closed = false;

// httplib's server, with its one-request step (protected there) reachable for the lanes and handle_bytes, and
// every accepted socket handed to the connection front instead of a thread of httplib's pool.
class HttpServer : public httplib::Server {
 public:
  using httplib::Server::process_request;
  std::function<void(int)> accepted;

 private:
  // (Private and virtual in httplib: its accept loop calls it, through its task queue, for each connection.)
  bool process_and_close_socket(socket_t sock) override {
    accepted(sock);
    return true;
  }
};

// httplib's task queue, run at once on its accept thread: the task hands the socket to the front (above).
// httplib calls shutdown() once its accept loop has ended: the front drains then.
class InlineQueue : public httplib::TaskQueue {
 public:
  explicit InlineQueue(std::function<void()> on_shutdown) : on_shutdown_(std::move(on_shutdown)) {}
  void enqueue(std::function<void()> fn) override { fn(); }
  void shutdown() override { on_shutdown_(); }

 private:
  std::function<void()> on_shutdown_;
};

// A connection without a socket for handle_bytes: reads the given bytes, then end of stream; keeps what is
// written. Its ends are 127.0.0.1 port 0, which no socket of the process has, so no socket is found for it.
class BytesStream : public httplib::Stream {
 public:
  explicit BytesStream(const std::string& in) : in_(in) {}
  bool is_readable() const override { return true; }
  bool is_writable() const override { return true; }
  ssize_t read(char* ptr, size_t size) override {
    const size_t n = std::min(size, in_.size() - pos_);
    in_.copy(ptr, n, pos_);
    pos_ += n;
    return static_cast<ssize_t>(n);
  }
  ssize_t write(const char* ptr, size_t size) override {
    out_.append(ptr, size);
    return static_cast<ssize_t>(size);
  }
  void get_remote_ip_and_port(std::string& ip, int& port) const override {
    ip = "127.0.0.1";
    port = 0;
  }
  void get_local_ip_and_port(std::string& ip, int& port) const override {
    ip = "127.0.0.1";
    port = 0;
  }
  socket_t socket() const override { return INVALID_SOCKET; }
  bool exhausted() const { return pos_ >= in_.size(); }
  const std::string& written() const { return out_; }

 private:
  const std::string& in_;
  size_t pos_ = 0;
  std::string out_;
};

// An address as httplib writes a request's remote_addr: getnameinfo with NI_NUMERICHOST, which gives an IPv6
// link-local address its scope ("fe80::1%eth0"). (inet_ntop does not: the two never matched, and such a
// connection was never found; review of issue 31.)
std::string address_of(const sockaddr_storage& a, socklen_t len, int& port) {
  port = -1;
  if (a.ss_family == AF_INET)
    port = ntohs(reinterpret_cast<const sockaddr_in*>(&a)->sin_port);
  else if (a.ss_family == AF_INET6)
    port = ntohs(reinterpret_cast<const sockaddr_in6*>(&a)->sin6_port);
  else
    return "";
  char host[NI_MAXHOST] = {0};
  if (getnameinfo(reinterpret_cast<const sockaddr*>(&a), len, host, sizeof host, nullptr, 0, NI_NUMERICHOST) != 0)
    return "";
  return host;
}

// Waits until the socket can be read (POLLIN) or written (POLLOUT), at most `seconds`.
bool wait_for(int fd, short events, double seconds) {
  pollfd p{fd, events, 0};
  const auto until = Clock::now() + std::chrono::duration<double>(seconds);
  for (;;) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(until - Clock::now()).count();
    const int n = poll(&p, 1, static_cast<int>(std::max<int64_t>(0, left)));
    if (n > 0) return true;
    if (n == 0 || errno != EINTR) return false;
  }
}

// A connection's socket as httplib reads and writes it on a lane's thread:
//   - reads come first from what the connection has buffered (the front hands over a connection whose request
//     may be read already) and leave there what was read ahead of the request served;
//   - every wait for the socket is bounded by the body's deadline (request_timeout_s of the headers plus 1 s
//     per min_body_bytes_per_s read; review of issue 31: a chunked body trickled inside its chunk-size line
//     was read byte by byte for ever), which `overdue` then says was passed;
//   - writes never wait: what the socket does not take at once goes to the connection's `outgoing`, which the
//     front sends as the client reads it (a client that did not read its replies held a thread 10 s a reply).
class SocketStream : public httplib::Stream {
 public:
  SocketStream(ClientConnection& c, double read_timeout_s, double deadline_base_s, double bytes_per_s)
      : c_(c), read_timeout_s_(read_timeout_s), deadline_base_s_(deadline_base_s), bytes_per_s_(bytes_per_s) {}
  ~SocketStream() override { c_.buffered.erase(0, offset_); }
  bool overdue = false;  // a read stopped at the body's deadline
  bool is_readable() const override { return offset_ < c_.buffered.size() || wait_for(c_.fd, POLLIN, read_timeout_s_); }
  bool is_writable() const override { return true; }
  ssize_t read(char* ptr, size_t size) override {
    if (offset_ >= c_.buffered.size()) {
      c_.buffered.clear();
      offset_ = 0;
      double wait = read_timeout_s_;
      if (c_.headers_at != Clock::time_point{} && bytes_per_s_ > 0) {
        const double allowed = deadline_base_s_ + static_cast<double>(consumed_) / bytes_per_s_;
        const double left = allowed - std::chrono::duration<double>(Clock::now() - c_.headers_at).count();
        if (left <= 0) {
          overdue = true;
          return -1;
        }
        wait = std::min(wait, left);
      }
      if (!wait_for(c_.fd, POLLIN, wait)) {
        overdue = wait < read_timeout_s_;
        return -1;
      }
      char chunk[16384];
      ssize_t n;
      do {
        n = recv(c_.fd, chunk, sizeof chunk, 0);
      } while (n < 0 && errno == EINTR);
      if (n <= 0) return n;
      c_.buffered.assign(chunk, static_cast<size_t>(n));
    }
    const size_t n = std::min(size, c_.buffered.size() - offset_);
    c_.buffered.copy(ptr, n, offset_);
    offset_ += n;
    consumed_ += n;
    return static_cast<ssize_t>(n);
  }
  ssize_t write(const char* ptr, size_t size) override {
    size_t sent = 0;
    while (c_.outgoing.empty() && sent < size) {
      const ssize_t n = send(c_.fd, ptr + sent, size - sent, MSG_NOSIGNAL | MSG_DONTWAIT);
      if (n > 0) {
        sent += static_cast<size_t>(n);
        continue;
      }
      if (n < 0 && errno == EINTR) continue;
      if (n < 0 && errno != EAGAIN && errno != EWOULDBLOCK) return -1;  // the client has gone
      break;
    }
    c_.outgoing.append(ptr + sent, size - sent);
    return static_cast<ssize_t>(size);
  }
  void get_remote_ip_and_port(std::string& ip, int& port) const override { end_of(getpeername, ip, port); }
  void get_local_ip_and_port(std::string& ip, int& port) const override { end_of(getsockname, ip, port); }
  socket_t socket() const override { return c_.fd; }

 private:
  // One end of the socket (getpeername or getsockname) as httplib writes addresses; "" and -1 when unknown.
  void end_of(int (*name_of)(int, sockaddr*, socklen_t*), std::string& ip, int& port) const {
    sockaddr_storage a{};
    socklen_t len = sizeof a;
    ip.clear();
    port = -1;
    if (name_of(c_.fd, reinterpret_cast<sockaddr*>(&a), &len) == 0) ip = address_of(a, len, port);
  }

  ClientConnection& c_;
  double read_timeout_s_, deadline_base_s_, bytes_per_s_;
  size_t offset_ = 0, consumed_ = 0;
};

// The soft limit of open descriptors raised to the hard one (at most 65 536): Debian's soft default is 1 024,
// which a few hundred trickling clients and their lanes' files would reach. Returns the soft limit now.
size_t raise_descriptor_limit() {
  rlimit r{};
  if (getrlimit(RLIMIT_NOFILE, &r) != 0) return 1024;
  const rlim_t wanted = std::min<rlim_t>(r.rlim_max, 65536);
  if (r.rlim_cur < wanted) {
    rlimit raised = r;
    raised.rlim_cur = wanted;
    if (setrlimit(RLIMIT_NOFILE, &raised) == 0) r = raised;
  }
  return static_cast<size_t>(r.rlim_cur);
}

// A reply of a JSON document.
Reply json_body(int status, const nlohmann::json& j) {
  Reply r;
  r.status = status;
  r.body = io::dump_json(j, 2) + "\n";
  return r;
}

// Whether the peer has closed its end (an orderly shutdown reads as 0 bytes).
bool hung_up(int fd) {
  char c;
  const ssize_t n = recv(fd, &c, 1, MSG_PEEK | MSG_DONTWAIT);
  return n == 0 || (n < 0 && errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR);
}

}  // namespace

struct Server::Impl {
  ServeOptions opt;
  HttpServer http;
  std::atomic<bool> stopping{false};

  // The gate of POST requests: running <= workers, waiting <= queue.
  std::mutex gate_mutex;
  std::condition_variable gate_free;
  int running = 0, waiting = 0;
  uint64_t next_ticket = 0, now_serving = 0;
  std::set<uint64_t> abandoned;  // tickets of jobs cancelled while they waited: skipped in turn

  // The solves under way: their sockets (-1: unknown) and cancel flags, polled by the watcher.
  struct Watched {
    int fd;
    std::atomic<bool>* cancel;
  };
  std::mutex watch_mutex;
  std::list<Watched> watched;
  std::thread watcher;
  std::atomic<bool> listening_done{false};
  int listen_fd = -1;

  // The async jobs (service/jobs.h): their threads use the gate above.
  std::unique_ptr<Jobs> jobs;

  // Last, so that it is destroyed first: its lanes' threads use everything above.
  std::unique_ptr<ConnectionFront> front;

  explicit Impl(ServeOptions o) : opt(std::move(o)) {
    JobOptions j;
    j.kept = opt.jobs_kept;
    j.kept_s = opt.job_kept_s;
    jobs = std::make_unique<Jobs>(j, [this] { wake_gate(); });
  }

  // POST /jobs: the request checked at once (a bad one is answered 4xx, as POST /solve's), a place taken in
  // the pool (503 when full) and the job started; 202 with its id and Location.
  void submit_job(const std::string& body, httplib::Response& res) {
    Reply r;
    try {
      Limits limits = opt.limits;
      limits.max_time_limit_s = opt.job_time_limit_s;
      PreparedSolve prepared = prepare_solve(body, limits);
      const Place place = admit();
      if (!place.ok) {
        res.set_header("Retry-After", "1");
        send(res, error_reply(503, "busy", "every worker is busy and the queue is full; retry later"));
        return;
      }
      r.instance = prepared.instance;
      r.users = prepared.users;
      JobSlot slot{[this, place](const std::atomic<bool>& cancel) {
                     return place.waiting ? wait_turn(place.ticket, &cancel) : true;
                   },
                   [this] { leave(); }};
      const std::string id = jobs->submit(std::move(prepared), std::move(slot));
      const Reply accepted = json_body(202, {{"id", id}, {"status", "queued"}});
      r.status = accepted.status;
      r.body = accepted.body;
      res.set_header("Location", "/jobs/" + id);
    } catch (...) {
      r = current_error_reply();
    }
    send(res, r);
  }

  // A place in the pool: at once (running), or a ticket to wait with (waiting); ok false: the queue is full.
  struct Place {
    bool ok = false, waiting = false;
    uint64_t ticket = 0;
  };
  Place admit() {
    std::lock_guard<std::mutex> lock(gate_mutex);
    if (running < opt.workers && waiting == 0) {
      ++running;
      return {true, false, 0};
    }
    if (waiting >= opt.queue) return {};
    ++waiting;
    return {true, true, next_ticket++};
  }
  // The next ticket in turn, past those given up (under gate_mutex).
  void next_in_turn() {
    ++now_serving;
    while (abandoned.erase(now_serving)) ++now_serving;
  }
  // First come, first served: the tickets enter in order. False when cancel (a job's) was set first: its place
  // is given up and the tickets behind it move on.
  bool wait_turn(uint64_t ticket, const std::atomic<bool>* cancel) {
    std::unique_lock<std::mutex> lock(gate_mutex);
    gate_free.wait(lock,
                   [&] { return (running < opt.workers && now_serving == ticket) || (cancel && cancel->load()); });
    --waiting;
    if (cancel && cancel->load()) {
      if (now_serving == ticket)
        next_in_turn();
      else
        abandoned.insert(ticket);
      lock.unlock();
      gate_free.notify_all();
      return false;
    }
    next_in_turn();
    ++running;
    lock.unlock();
    gate_free.notify_all();  // the next ticket may fit too
    return true;
  }
  bool enter() {
    const Place p = admit();
    if (!p.ok) return false;
    if (p.waiting) wait_turn(p.ticket, nullptr);
    return true;
  }
  // After a job's cancel flag is set: a job waiting for its turn sees it.
  void wake_gate() {
    { std::lock_guard<std::mutex> lock(gate_mutex); }
    gate_free.notify_all();
  }
  void leave() {
    {
      std::lock_guard<std::mutex> lock(gate_mutex);
      --running;
    }
    gate_free.notify_all();
  }

  // Serves one request of a connection whose headers are in, on a lane's thread; true: keep it open.
  bool serve_connection(ClientConnection& c) {
    SocketStream strm(c, opt.read_timeout_s, opt.request_timeout_s, opt.min_body_bytes_per_s);
    current_overdue = &strm.overdue;
    current_fd = c.fd;
    current_headers_at = c.headers_at;
    current_body_read = c.body_read;
    current_body_in_front = c.body_in_front;
    last_reply_closed = false;
    bool closed = false;
    // The reply says Connection: close when stopping or at the connection's last request.
    const bool last = stopping.load() || ++c.requests >= kKeepAliveRequests;
    const bool ok = http.process_request(strm, last, closed, [](httplib::Request&) {});
    current_fd = -1;
    current_headers_at = Clock::time_point{};
    current_body_read = false;
    current_body_in_front = 0;
    current_overdue = nullptr;
    const bool keep = ok && !closed && !last && !last_reply_closed && !stopping.load();
    // A refusal before the body was read lingers (on the front): what is left of the body cannot be read as
    // the next request, and closing with it unread would reset the connection before the reply is read.
    c.after = keep                ? ClientConnection::After::Read
              : last_reply_closed ? ClientConnection::After::Linger
                                  : ClientConnection::After::Close;
    return keep;
  }

  // Every 0.1 s: hang-ups of solves under way.
  void watch_loop() {
    while (!listening_done.load()) {
      {
        std::lock_guard<std::mutex> lock(watch_mutex);
        for (Watched& w : watched)
          if (w.fd >= 0 && hung_up(w.fd)) w.cancel->store(true);
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
  }

  // A body that did not arrive in time (408), as read_body and the front answer it.
  Reply body_timeout_reply(bool stalled, const std::string& declared, size_t received) const {
    const std::string what = "the body" + (declared.empty() ? std::string() : " (" + declared + " bytes declared)");
    if (stalled)
      return error_reply(408, "timeout",
                         what + " stopped arriving: nothing came for " + detail::fmtnum(opt.read_timeout_s) + " s");
    return error_reply(408, "timeout",
                       what + " did not arrive in " + detail::fmtnum(opt.request_timeout_s) + " s plus 1 s per " +
                           detail::fmtnum(opt.min_body_bytes_per_s / 1024) + " KiB (" + std::to_string(received) +
                           " bytes had arrived)");
  }
  // A refusal the front makes before httplib has read the request (431, 408): written by hand, and logged.
  // The request line (when the front has it) gives the log line its method and path.
  void refuse_early(int fd, int status, const char* reason, const Reply& r, const std::string& request_line = "",
                    double seconds = 0, const std::string& extra_header = "") {
    const std::string head =
        "HTTP/1.1 " + std::to_string(status) + " " + reason + "\r\nContent-Type: " + r.content_type +
        "\r\nContent-Length: " + std::to_string(r.body.size()) + "\r\n" + extra_header + "Connection: close\r\n\r\n";
    const std::string bytes = head + r.body;
    [[maybe_unused]] const ssize_t sent = ::send(fd, bytes.data(), bytes.size(), MSG_NOSIGNAL | MSG_DONTWAIT);
    if (!opt.log) return;
    const nlohmann::json j = nlohmann::json::parse(r.body, nullptr, false);
    const size_t space = request_line.find(' ');
    const std::string method = space == std::string::npos ? "" : request_line.substr(0, space);
    const std::string path =
        space == std::string::npos ? "" : request_line.substr(space + 1, request_line.find(' ', space + 1) - space - 1);
    nlohmann::json line = {{"time", utc_now()},
                           {"method", method},
                           {"path", path},
                           {"status", status},
                           {"ms", std::round(seconds * 10000) / 10}};
    if (j.is_object() && j.contains("error") && j["error"].contains("message")) line["error"] = j["error"]["message"];
    opt.log(io::dump_json(line));
  }

  // A header block longer than max_header_bytes: 431 (the front closes the connection).
  void refuse_headers(int fd) {
    refuse_early(
        fd, 431, "Request Header Fields Too Large",
        error_reply(431, "too_large",
                    "the request line and headers are longer than " + std::to_string(opt.max_header_bytes) + " bytes"));
  }

  void send(httplib::Response& res, const Reply& r) {
    res.status = r.status;
    res.set_content(r.body, r.content_type.c_str());
    current_log.instance = r.instance;
    current_log.users = r.users;
    if (r.status >= 400) {
      const nlohmann::json j = nlohmann::json::parse(r.body, nullptr, false);
      if (j.is_object() && j.contains("error") && j["error"].contains("message") && j["error"]["message"].is_string())
        current_log.error = j["error"]["message"].get<std::string>().substr(0, 300);
    }
  }

  // The bearer token, when one is set; false after answering 401.
  bool authorized(const httplib::Request& req, httplib::Response& res) {
    if (opt.token.empty() || req.get_header_value("Authorization") == "Bearer " + opt.token) return true;
    res.set_header("WWW-Authenticate", "Bearer");
    send(res, error_reply(401, "unauthorized", "a valid bearer token is required (Authorization: Bearer ...)"));
    return false;
  }

  // The body, read through httplib's content reader (which undoes chunked and gzip/deflate encodings) so
  // that its decoded size is counted as it arrives: httplib bounds only a declared Content-Length. It must
  // arrive within request_timeout_s of the headers plus 1 s per min_body_bytes_per_s bytes so far (a flat
  // deadline refused a 150 kB body sent steadily at 12 kB/s: review of issue 31). False after answering 413
  // (decoded size over the limit), 408 (the deadline passed, or the body stopped arriving) or 400 (cut
  // short, or a broken encoding).
  bool read_body(const httplib::Request& req, httplib::Response& res, const httplib::ContentReader& reader,
                 std::string& body) {
    // From the headers' arrival at the front (the front may have read some of the body already).
    const Clock::time_point start = current_headers_at == Clock::time_point{} ? Clock::now() : current_headers_at;
    Clock::time_point last = Clock::now();
    bool too_large = false, overdue = false;
    const bool ok = reader([&](const char* data, size_t n) {
      last = Clock::now();
      if (body.size() + n > opt.max_body_bytes) return !(too_large = true);
      // (What the front had read counts as arrived then: it comes first, from memory.)
      const double allowed =
          opt.request_timeout_s +
          static_cast<double>(std::max(body.size() + n, current_body_in_front)) / opt.min_body_bytes_per_s;
      if (!current_body_read && last - start > std::chrono::duration<double>(allowed)) return !(overdue = true);
      body.append(data, n);
      return true;
    });
    if (ok) return true;
    if (current_overdue && *current_overdue) overdue = true;
    current_log.close_after = true;
    const std::string declared = req.get_header_value("Content-Length");
    const bool stalled = Clock::now() - last >= std::chrono::duration<double>(opt.read_timeout_s * 0.9);
    const bool encoded = req.has_header("Content-Encoding") || req.get_header_value("Transfer-Encoding") == "chunked";
    if (too_large || res.status == 413)  // counted here, or a Content-Length over the limit (httplib's check)
      send(res, error_reply(413, "too_large",
                            "the body is larger than the service's limit of " + std::to_string(opt.max_body_bytes) +
                                " bytes (decoded)"));
    else if (overdue || stalled)
      send(res, body_timeout_reply(stalled && !overdue, declared, body.size()));
    else if (res.status == 415)
      send(res, error_reply(415, "unsupported_media_type",
                            "Content-Encoding \"" + req.get_header_value("Content-Encoding") +
                                "\" is not supported (gzip, deflate and br are)"));
    else if (!encoded && !declared.empty())  // the client closed its end before the declared length had arrived
      send(res, error_reply(400, "syntax",
                            "the body was cut short: " + std::to_string(body.size()) + " of the " + declared +
                                " bytes declared by Content-Length arrived before the client closed the connection"));
    else
      send(res,
           error_reply(400, "syntax", "the body could not be read: cut short, or a broken chunked or gzip encoding"));
    return false;
  }

  void post(const httplib::Request& req, httplib::Response& res, const httplib::ContentReader& reader) {
    static const std::set<std::string> endpoints = {"/check",  "/solve",  "/evaluate", "/replan",
                                                    "/report", "/import", "/export",   "/jobs"};
    if (!endpoints.count(req.path)) {
      current_log.close_after = true;
      send(res, error_reply(404, "not_found", "no endpoint POST " + req.path));
      return;
    }
    // Any content type is read as the JSON text it must be (curl's default is a form type), except a
    // multipart form, whose parts would have to be taken apart first.
    if (req.is_multipart_form_data()) {
      current_log.close_after = true;
      send(res, error_reply(415, "unsupported_media_type",
                            "a multipart form is not read; send the JSON document itself as the body "
                            "(Content-Type: application/json)"));
      return;
    }
    // A Content-Encoding that httplib does not undo: it decodes exactly "gzip" and "deflate" and any value
    // holding "br", and passes every other through as it came, so a "zstd" body was read as JSON text (and a
    // "GZIP" one answered "malformed JSON"). Found by the fuzz target's seeds.
    const std::string coding = req.get_header_value("Content-Encoding");
    if (!coding.empty() && coding != "identity" && coding != "gzip" && coding != "deflate" && coding != "br") {
      current_log.close_after = true;
      send(res, error_reply(415, "unsupported_media_type",
                            "Content-Encoding \"" + coding + "\" is not supported (gzip, deflate and br are)"));
      return;
    }
    // A declared length over the limit is refused before reading (httplib would read and drop it all, its
    // read timeout restarting with every byte).
    const std::string declared = req.get_header_value("Content-Length");
    if (declared.find_first_not_of("0123456789") != std::string::npos) {
      current_log.close_after = true;
      send(res, error_reply(400, "http", "Content-Length must be a whole number of bytes"));
      return;
    }
    if (!declared.empty() && (declared.size() > 18 || std::stoull(declared) > opt.max_body_bytes)) {
      current_log.close_after = true;
      send(res, error_reply(
                    413, "too_large",
                    "the body is larger than the service's limit of " + std::to_string(opt.max_body_bytes) + " bytes"));
      return;
    }
    std::string body;
    if (!read_body(req, res, reader, body)) return;
    if (!authorized(req, res)) return;
    if (stopping.load()) {
      res.set_header("Retry-After", "5");
      send(res, error_reply(503, "unavailable", "the service is shutting down"));
      return;
    }
    if (req.path == "/jobs") return submit_job(body, res);
    std::atomic<bool> cancel{false};
    std::list<Watched>::iterator entry;
    bool watching = false;
    // Only a request that passed its checks takes a place at the gate and is watched for a hang-up.
    Gate gate{[&] {
                if (!enter()) return false;
                const int fd = current_log.fd;
                std::lock_guard<std::mutex> lock(watch_mutex);
                entry = watched.insert(watched.end(), {fd, &cancel});
                cancel.store(stopping.load());  // under the lock stop() cancels with: no stop is missed
                watching = true;
                return true;
              },
              [&] {
                if (!watching) return;
                {
                  std::lock_guard<std::mutex> lock(watch_mutex);
                  watched.erase(entry);
                }
                watching = false;
                leave();
              }};
    Reply r;
    try {
      r = handle_post(req.path, body, opt.limits, &cancel, gate);
    } catch (...) {  // handle_post answers every error itself; this is the last guard
      r = error_reply(500, "internal", "unexpected failure");
    }
    if (r.busy) res.set_header("Retry-After", "1");
    send(res, r);
  }
};

Server::Server(ServeOptions options) : impl_(std::make_unique<Impl>(std::move(options))) {
  Impl& m = *impl_;
  // Connections go to the front (service/connection_front.h), which holds them until their headers are in.
  FrontOptions front;
  front.header_timeout_s = m.opt.request_timeout_s;
  front.read_timeout_s = m.opt.read_timeout_s;
  front.min_body_bytes_per_s = m.opt.min_body_bytes_per_s;
  front.idle_timeout_s = 1;
  front.threads = std::max(m.opt.connection_threads, m.opt.workers + m.opt.queue + 2);
  front.max_connections = std::max<size_t>(16, std::min(m.opt.max_connections, raise_descriptor_limit() - 64));
  front.max_header_bytes = m.opt.max_header_bytes;
  front.max_front_body_bytes = std::min<size_t>(1 << 20, m.opt.max_body_bytes);  // a larger one is 413 at once
  front.on_headers_too_large = [&m](int fd) { m.refuse_headers(fd); };
  front.on_body_refused = [&m](int fd, const BodyRefusal& r) {
    if (r.stopping)
      m.refuse_early(fd, 503, "Service Unavailable",
                     error_reply(503, "unavailable", "the service is shutting down (the body was still arriving)"),
                     r.request_line, r.seconds, "Retry-After: 5\r\n");
    else
      m.refuse_early(fd, 408, "Request Timeout", m.body_timeout_reply(r.stalled, r.declared, r.received),
                     r.request_line, r.seconds);
  };
  front.on_busy = [&m](int fd, const std::string& request_line) {
    m.refuse_early(fd, 503, "Service Unavailable",
                   error_reply(503, "unavailable",
                               "every connection thread is busy and " + std::to_string(m.opt.connection_queue) +
                                   " requests are waiting for one; retry"),
                   request_line, 0, "Retry-After: 1\r\n");
  };
  front.max_queued = m.opt.connection_queue;
  front.write_timeout_s = 10;
  m.front = std::make_unique<ConnectionFront>(front, [&m](ClientConnection& c) { return m.serve_connection(c); });
  m.http.accepted = [&m](int sock) {
    const int yes = 1;
    setsockopt(sock, IPPROTO_TCP, TCP_NODELAY, &yes, sizeof yes);  // a reply's head and body go out at once
    m.front->add(sock);
  };
  m.http.new_task_queue = [&m] { return new InlineQueue([&m] { m.front->drain(); }); };
  m.http.set_payload_max_length(m.opt.max_body_bytes);
  m.http.set_keep_alive_max_count(kKeepAliveRequests);  // what its Keep-Alive header says; serve_connection counts
  m.http.set_keep_alive_timeout(1);                     // likewise: the front closes a connection idle 1 s
  // SO_REUSEADDR only: httplib's default adds SO_REUSEPORT, with which a second server on the same port
  // starts too and takes half the connections. The listening socket is kept to widen its backlog in bind().
  m.http.set_socket_options([&m](int sock) {
    const int yes = 1;
    setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
    m.listen_fd = sock;
  });
  m.http.set_tcp_nodelay(true);  // a reply's header and body go out at once (Nagle + delayed ACK cost 40 ms)
  // Only the log's clock here: auth is checked in the handlers, once httplib has read the body, so that a
  // refused request leaves nothing unread on a kept-alive connection.
  // Methods other than GET, HEAD and POST are refused here, before httplib would wait for a body it has no
  // handler for (TRACE or CONNECT with a body were answered 408 after 10 s).
  m.http.set_pre_routing_handler([&m](const httplib::Request& req, httplib::Response& res) {
    current_log = RequestLog{};
    current_log.start = Clock::now();
    current_log.fd = current_fd;
    // A Range header is ignored, as RFC 9110 allows: every reply is whole. httplib cut a body to the range and
    // kept the status the handler set (200 with 11 bytes of a JSON document; a multipart/byteranges body for
    // two ranges; found by fuzz_request). The request is httplib's own, not const: clearing its ranges is
    // what ignoring the header takes.
    const_cast<httplib::Request&>(req).ranges.clear();
    // The document's table of paths and methods (service/openapi.h): a known path with another method is 405
    // with Allow, an unknown one 404; both before any body is read.
    const std::string allow = allowed_methods(req.path);
    const bool plain = req.method == "GET" || req.method == "HEAD" || req.method == "POST";
    if (allow.empty() && plain) return httplib::Server::HandlerResponse::Unhandled;  // 404 by the routes
    if (allow.empty()) {
      current_log.close_after = true;
      m.send(res, error_reply(404, "not_found", "no endpoint " + req.method + " " + req.path));
      return httplib::Server::HandlerResponse::Handled;
    }
    const bool allowed = (", " + allow + ",").find(", " + req.method + ",") != std::string::npos;
    if (allowed && req.method == "DELETE" &&
        ((req.has_header("Content-Length") && req.get_header_value("Content-Length") != "0") ||
         req.has_header("Transfer-Encoding"))) {
      current_log.close_after = true;
      m.send(res, error_reply(400, "http", "DELETE " + req.path + " takes no body"));
      return httplib::Server::HandlerResponse::Handled;
    }
    if (allowed) return httplib::Server::HandlerResponse::Unhandled;
    current_log.close_after = true;
    res.set_header("Allow", allow);
    m.send(res, error_reply(405, "method_not_allowed",
                            "method " + req.method + " is not allowed for " + req.path + " (" + allow + ")"));
    return httplib::Server::HandlerResponse::Handled;
  });
  m.http.Get("/health", [&m](const httplib::Request&, httplib::Response& res) {
    nlohmann::json j = {{"status", m.stopping.load() ? "stopping" : "ok"}, {"in_flight", 0}};
    {
      std::lock_guard<std::mutex> lock(m.gate_mutex);
      j["in_flight"] = m.running + m.waiting;
    }
    res.set_content(io::dump_json(j) + "\n", "application/json");
  });
  m.http.Get("/methods", [&m](const httplib::Request& req, httplib::Response& res) {
    if (m.authorized(req, res)) m.send(res, methods_reply(m.opt.limits.models_dir));
  });
  m.http.Get("/openapi.json", [&m](const httplib::Request& req, httplib::Response& res) {
    if (m.authorized(req, res)) m.send(res, json_body(200, openapi_document()));
  });
  m.http.Get(R"(/jobs/([^/]+))", [&m](const httplib::Request& req, httplib::Response& res) {
    if (!m.authorized(req, res)) return;
    const std::string id = req.matches[1];
    if (const auto view = m.jobs->view(id))
      m.send(res, json_body(200, *view));
    else
      m.send(res, error_reply(404, "not_found", "no job " + id + " (unknown, or finished and forgotten)"));
  });
  m.http.Delete(R"(/jobs/([^/]+))", [&m](const httplib::Request& req, httplib::Response& res) {
    if (!m.authorized(req, res)) return;
    const std::string id = req.matches[1];
    if (const auto done = m.jobs->cancel(id))
      m.send(res, json_body(done->first, done->second));
    else
      m.send(res, error_reply(404, "not_found", "no job " + id + " (unknown, or finished and forgotten)"));
  });
  // Every POST path takes the content-reader route, so that no body (of an unknown path either) is read by
  // httplib itself, unbounded when chunked.
  m.http.Post(".*", [&m](const httplib::Request& req, httplib::Response& res, const httplib::ContentReader& reader) {
    m.post(req, res, reader);
  });
  // httplib's own refusals (404, 405, 413, 400 for a bad request line) get a JSON body too.
  m.http.set_error_handler([&m](const httplib::Request& req, httplib::Response& res) {
    if (!res.body.empty()) return;
    const int status = res.status;
    // (A body that stops arriving is answered 408 by read_body; the path and method may hold any bytes:
    // error_reply's JSON replaces what is not UTF-8.)
    const std::string message = status == 413 ? "the body is larger than the service's limit of " +
                                                    std::to_string(m.opt.max_body_bytes) + " bytes"
                                : status == 404 ? "no endpoint " + req.method + " " + req.path
                                                : "request refused (HTTP " + std::to_string(status) + ")";
    const char* kind = status == 413 ? "too_large" : status == 404 ? "not_found" : "http";
    // After a 413, or a 400 or 414 for a request line or headers that could not be read, what follows on the
    // connection cannot be told apart from the rest of this request.
    if (status == 413 || status == 400 || status == 414) current_log.close_after = true;
    m.send(res, error_reply(status, kind, message));
    res.status = status;
  });
  // A refusal that closes the connection says so (review of issue 31: it sent Keep-Alive). httplib calls this
  // after adding its own Connection or Keep-Alive header and before writing them.
  m.http.set_post_routing_handler([&m](const httplib::Request&, httplib::Response& res) {
    // (While stopping, every reply closes its connection: review of issue 31, it said Keep-Alive.)
    if (!current_log.close_after && !m.stopping.load()) return;
    res.headers.erase("Keep-Alive");
    res.headers.erase("Connection");
    res.set_header("Connection", "close");
  });
  // Called on the connection's thread once the reply is sent.
  m.http.set_logger([&m](const httplib::Request& req, const httplib::Response& res) {
    const RequestLog log = std::exchange(current_log, RequestLog{});  // the next request starts afresh
    last_reply_closed = log.close_after;
    if (!m.opt.log) return;
    const double ms = log.start == Clock::time_point{}  // httplib answered before our hook ran (a bad request line)
                          ? 0.0
                          : std::chrono::duration<double, std::milli>(Clock::now() - log.start).count();
    nlohmann::json line = {{"time", utc_now()},
                           {"method", req.method},
                           {"path", req.path},
                           {"status", res.status},
                           {"ms", std::round(ms * 10) / 10}};
    if (!log.instance.empty()) line["instance"] = log.instance;
    if (log.users >= 0) line["n"] = log.users;
    if (!log.error.empty()) line["error"] = log.error;
    m.opt.log(io::dump_json(line));
  });
}

Server::~Server() {
  stop();
  if (impl_->watcher.joinable()) impl_->watcher.join();
}

int Server::bind() {
  Impl& m = *impl_;
  const int port = m.opt.port == 0 ? m.http.bind_to_any_port(m.opt.host)
                                   : (m.http.bind_to_port(m.opt.host, m.opt.port) ? m.opt.port : -1);
  if (port < 0)
    throw InputError("--port", "cannot listen on " + m.opt.host + ":" + std::to_string(m.opt.port) +
                                   " (in use, or not an address of this machine)");
  m.opt.port = port;
  // httplib listens with a backlog of 5 (a build-time constant): 64 clients connecting at once were reset.
  // listen() again on a listening socket only sets a new backlog (capped by net.core.somaxconn).
  if (m.listen_fd >= 0) ::listen(m.listen_fd, m.opt.backlog);
  return port;
}

void Server::run() {
  Impl& m = *impl_;
  if (m.stopping.load()) return;  // stopped before it started (a signal during start-up)
  m.watcher = std::thread([&m] { m.watch_loop(); });
  m.http.listen_after_bind();  // returns after stop(), once the pool has answered every accepted request
  m.stopping.store(true);
  m.jobs->stop_all();
  m.jobs->join_all();
  m.listening_done.store(true);
  if (m.watcher.joinable()) m.watcher.join();
}

void Server::stop() {
  Impl& m = *impl_;
  m.stopping.store(true);
  {
    std::lock_guard<std::mutex> lock(m.watch_mutex);
    for (Impl::Watched& w : m.watched) w.cancel->store(true);  // solves end now, with their best plan
  }
  m.jobs->stop_all();
  m.http.stop();
}

std::vector<std::string> Server::handle_bytes(const std::string& bytes) {
  BytesStream strm(bytes);
  std::vector<std::string> replies;
  bool closed = false;
  for (int i = 0; i < 8 && !closed && !strm.exhausted(); ++i) {
    const size_t before = strm.written().size();
    last_reply_closed = false;
    const bool ok = impl_->http.process_request(strm, i == 7, closed, [](httplib::Request&) {});
    if (strm.written().size() > before) replies.push_back(strm.written().substr(before));
    if (!ok || last_reply_closed) break;
  }
  return replies;
}

int Server::in_flight() const {
  std::lock_guard<std::mutex> lock(impl_->gate_mutex);
  return impl_->running + impl_->waiting;
}

}  // namespace nctd::service
