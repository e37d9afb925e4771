#include "service/server.h"

#include <arpa/inet.h>
#include <fcntl.h>
#include <httplib.h>
#include <netdb.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdint>
#include <ctime>
#include <filesystem>
#include <list>
#include <map>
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
#include "service/tcp_bytes.h"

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
  std::string error;    // an error reply's message, for the log line (a client that hung up reads no reply)
  int fd = -1;          // the connection's socket, found by the pre-routing hook (-1: not found)
  uint64_t cookie = 0;  // its SO_COOKIE, unique among the sockets since boot (0: none)
};
thread_local RequestLog current_log;
// Whether the last reply on this thread closed its connection (close_after), for handle_bytes.
thread_local bool last_reply_closed = false;

// httplib's server, with its one-request step (protected there) reachable for handle_bytes.
class HttpServer : public httplib::Server {
 public:
  using httplib::Server::process_request;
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

// The two ends of a connected socket and its cookie; false for anything else.
struct Ends {
  std::string peer;
  int peer_port = -1, local_port = -1;
  uint64_t cookie = 0;
};
bool ends_of(int fd, Ends& e) {
  sockaddr_storage peer{}, local{};
  socklen_t pl = sizeof peer, ll = sizeof local;
  if (getpeername(fd, reinterpret_cast<sockaddr*>(&peer), &pl) != 0) return false;
  if (getsockname(fd, reinterpret_cast<sockaddr*>(&local), &ll) != 0) return false;
  e.peer = address_of(peer, pl, e.peer_port);
  address_of(local, ll, e.local_port);
  socklen_t cl = sizeof e.cookie;
  if (getsockopt(fd, SOL_SOCKET, SO_COOKIE, &e.cookie, &cl) != 0) e.cookie = 0;
  return true;
}

// The descriptors open in this process (only those: a container's limit can be 2^20).
std::vector<int> open_descriptors() {
  std::vector<int> out;
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator("/proc/self/fd", ec)) {
    try {
      out.push_back(std::stoi(entry.path().filename().string()));
    } catch (const std::exception&) {
    }
  }
  return out;
}

// The connection's socket, found by its two ends: httplib hands handlers the addresses, not the descriptor,
// and a hang-up is only seen on the socket. Called on the connection's own thread, which holds it open.
int socket_of(const httplib::Request& req, uint64_t* cookie = nullptr) {
  for (const int fd : open_descriptors()) {
    Ends e;
    if (!ends_of(fd, e)) continue;
    if (e.peer_port == req.remote_port && e.local_port == req.local_port && e.peer == req.remote_addr) {
      if (cookie) *cookie = e.cookie;
      return fd;
    }
  }
  return -1;
}

// Whether the peer has closed its end (an orderly shutdown reads as 0 bytes).
bool hung_up(int fd) {
  char c;
  const ssize_t n = recv(fd, &c, 1, MSG_PEEK | MSG_DONTWAIT);
  return n == 0 || (n < 0 && errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR);
}

// Ends a connection whose request was refused before its body was read: the reply is already sent; the
// write side is closed (FIN after the reply), then what the client still sends is read and dropped for a
// moment, so that closing with unread bytes (which sends a reset, and may destroy the reply at the
// client before it is read) is unlikely; then both sides are shut and httplib closes the socket.
void close_after_reply(int fd) {
  if (fd < 0) return;
  shutdown(fd, SHUT_WR);
  const Clock::time_point until = Clock::now() + std::chrono::milliseconds(500);
  char buf[16384];
  size_t drained = 0;
  while (Clock::now() < until && drained < (size_t{8} << 20)) {
    timeval wait{0, 50000};
    setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &wait, sizeof wait);
    const ssize_t n = recv(fd, buf, sizeof buf, 0);
    if (n == 0) break;
    if (n < 0 && errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR) break;
    if (n > 0) drained += static_cast<size_t>(n);
  }
  shutdown(fd, SHUT_RDWR);
}

// The connections of the listening port as the kernel has them, each through a duplicate of its descriptor
// taken before its ends are read: the watcher acts on the socket it looked at even if httplib has closed
// the original meanwhile and the number now belongs to a new connection (review of issue 31: a shutdown()
// by number could cut that new, healthy one). The duplicates are closed with the listing.
struct Connection {
  int dup;
  Ends ends;
};
class Listing {
 public:
  explicit Listing(int local_port) {
    std::set<uint64_t> seen;
    for (const int fd : open_descriptors()) {
      const int d = fcntl(fd, F_DUPFD_CLOEXEC, 0);
      if (d < 0) continue;
      Ends e;
      if (ends_of(d, e) && e.local_port == local_port && e.cookie != 0 && seen.insert(e.cookie).second)
        list_.push_back({d, std::move(e)});
      else
        close(d);
    }
  }
  ~Listing() {
    for (const Connection& c : list_) close(c.dup);
  }
  Listing(const Listing&) = delete;
  Listing& operator=(const Listing&) = delete;
  const std::vector<Connection>& connections() const { return list_; }

 private:
  std::vector<Connection> list_;
};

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

  // Request deadlines (issue 31): httplib's read timeout restarts with every byte, so a client sending one
  // byte every few seconds held a connection thread for ever. The watcher ends a connection whose request
  // line and headers have not all arrived within request_timeout_s of its start (or of its last reply);
  // the body has its own deadline in read_body. Connections are known by their socket's cookie, which no
  // later socket reuses (neither its descriptor number nor its peer's address and port are unique in time).
  struct Tracked {
    bool busy = false;            // the headers are in and the request is being handled
    bool answered = false;        // a reply was sent (and busy is off since)
    uint64_t bytes_at_reply = 0;  // the socket's bytes received when it was
    Clock::time_point since;      // the connection's start or its last reply: the header deadline counts from here
    Clock::time_point touched;    // the last change by a request's hook
  };
  std::mutex connections_mutex;
  std::map<uint64_t, Tracked> tracked;  // by SO_COOKIE

  explicit Impl(ServeOptions o) : opt(std::move(o)) {}

  // First come, first served: a request that must wait takes a ticket, and the tickets enter in order.
  bool enter() {
    std::unique_lock<std::mutex> lock(gate_mutex);
    if (running < opt.workers && waiting == 0) {
      ++running;
      return true;
    }
    if (waiting >= opt.queue) return false;
    const uint64_t ticket = next_ticket++;
    ++waiting;
    gate_free.wait(lock, [&] { return running < opt.workers && now_serving == ticket; });
    ++now_serving;
    --waiting;
    ++running;
    lock.unlock();
    gate_free.notify_all();  // the next ticket may fit too
    return true;
  }
  void leave() {
    {
      std::lock_guard<std::mutex> lock(gate_mutex);
      --running;
    }
    gate_free.notify_all();
  }

  // The pre-routing hook: the request's headers are in.
  void request_started() {
    if (current_log.cookie == 0) return;
    const Clock::time_point now = Clock::now();
    std::lock_guard<std::mutex> lock(connections_mutex);
    auto [it, fresh] = tracked.try_emplace(current_log.cookie);
    if (fresh) it->second.since = now;
    it->second.busy = true;
    it->second.answered = false;
    it->second.touched = now;
  }
  // The after-reply hook: the connection is between requests, and a new one's headers are due from now.
  void request_answered(const RequestLog& log) {
    if (log.cookie == 0) return;
    const Clock::time_point now = Clock::now();
    const uint64_t bytes = tcp_bytes_received(log.fd);
    std::lock_guard<std::mutex> lock(connections_mutex);
    Tracked& t = tracked[log.cookie];
    t.busy = false;
    t.answered = true;
    t.bytes_at_reply = bytes;
    t.since = t.touched = now;
  }

  // Every 0.1 s: hang-ups of solves under way. Every 0.5 s: connections whose headers are overdue (and,
  // once stopping, every 0.1 s, the connections idle after a reply, so that a stop does not wait for them).
  void watch_loop() {
    for (int tick = 0; !listening_done.load(); ++tick) {
      {
        std::lock_guard<std::mutex> lock(watch_mutex);
        for (Watched& w : watched)
          if (w.fd >= 0 && hung_up(w.fd)) w.cancel->store(true);
      }
      if (tick % 5 == 0 || stopping.load()) reap_overdue();
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
  }
  void reap_overdue() {
    const Clock::time_point listed_at = Clock::now();
    const Listing open(opt.port);
    if (opt.test.after_listing) opt.test.after_listing();
    const Clock::time_point now = Clock::now();
    const bool stop = stopping.load();
    std::lock_guard<std::mutex> lock(connections_mutex);
    std::map<uint64_t, Tracked> next;
    for (const Connection& c : open.connections()) {
      auto it = tracked.find(c.ends.cookie);
      Tracked t = it != tracked.end() ? it->second : Tracked{false, false, 0, now, now};
      if (!t.busy) {
        const bool overdue = now - t.since > std::chrono::duration<double>(opt.request_timeout_s);
        // While stopping, only a connection idle since its reply goes at once: one whose request is on its
        // way, queued or being parsed is answered (review of issue 31: it got EOF).
        const bool idle = t.answered && tcp_bytes_received(c.dup) == t.bytes_at_reply;
        if (overdue || (stop && idle)) {
          shutdown(c.dup, SHUT_RDWR);  // httplib's read fails at once and its thread closes the socket
          continue;
        }
      }
      next[c.ends.cookie] = t;
    }
    // What is not listed has closed (an after-reply hook that never ran leaves nothing behind: review of
    // issue 31), unless a hook touched it after the listing (accepted since).
    for (const auto& [cookie, t] : tracked)
      if (!next.count(cookie) && t.touched >= listed_at) next[cookie] = t;
    tracked = std::move(next);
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
    const Clock::time_point start = Clock::now();
    Clock::time_point last = start;
    bool too_large = false, overdue = false;
    const bool ok = reader([&](const char* data, size_t n) {
      last = Clock::now();
      if (body.size() + n > opt.max_body_bytes) return !(too_large = true);
      const double allowed = opt.request_timeout_s + static_cast<double>(body.size() + n) / opt.min_body_bytes_per_s;
      if (last - start > std::chrono::duration<double>(allowed)) return !(overdue = true);
      body.append(data, n);
      return true;
    });
    if (ok) return true;
    current_log.close_after = true;
    const std::string declared = req.get_header_value("Content-Length");
    const bool stalled = Clock::now() - last >= std::chrono::duration<double>(opt.read_timeout_s * 0.9);
    const bool encoded = req.has_header("Content-Encoding") || req.get_header_value("Transfer-Encoding") == "chunked";
    if (too_large || res.status == 413)  // counted here, or a Content-Length over the limit (httplib's check)
      send(res, error_reply(413, "too_large",
                            "the body is larger than the service's limit of " + std::to_string(opt.max_body_bytes) +
                                " bytes (decoded)"));
    else if (overdue)
      send(res, error_reply(408, "timeout",
                            "the body" + (declared.empty() ? std::string() : " (" + declared + " bytes declared)") +
                                " did not arrive in " + detail::fmtnum(opt.request_timeout_s) + " s plus 1 s per " +
                                detail::fmtnum(opt.min_body_bytes_per_s / 1024) + " KiB (" +
                                std::to_string(body.size()) + " bytes had arrived)"));
    else if (stalled)
      send(res, error_reply(408, "timeout",
                            "the body" + (declared.empty() ? std::string() : " (" + declared + " bytes declared)") +
                                " stopped arriving: nothing came for " + detail::fmtnum(opt.read_timeout_s) + " s"));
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
    static const std::set<std::string> endpoints = {"/check", "/solve", "/evaluate", "/replan", "/report"};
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
  const int threads = std::max(m.opt.connection_threads, m.opt.workers + m.opt.queue + 2);
  m.http.new_task_queue = [threads] { return new httplib::ThreadPool(static_cast<size_t>(threads)); };
  m.http.set_payload_max_length(m.opt.max_body_bytes);
  m.http.set_read_timeout(m.opt.read_timeout_s, 0);
  m.http.set_write_timeout(10, 0);
  m.http.set_keep_alive_timeout(1);
  // SO_REUSEADDR only: httplib's default adds SO_REUSEPORT, with which a second server on the same port
  // starts too and takes half the connections. The listening socket is kept to widen its backlog in bind().
  m.http.set_socket_options([&m](int sock) {
    const int yes = 1;
    setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
    m.listen_fd = sock;
  });
  m.http.set_tcp_nodelay(true);  // a reply's header and body go out at once (Nagle + delayed ACK cost 40 ms)  // an
                                 // idle kept-alive connection does not hold up a shutdown for long
  // Only the log's clock here: auth is checked in the handlers, once httplib has read the body, so that a
  // refused request leaves nothing unread on a kept-alive connection.
  // Methods other than GET, HEAD and POST are refused here, before httplib would wait for a body it has no
  // handler for (TRACE or CONNECT with a body were answered 408 after 10 s).
  m.http.set_pre_routing_handler([&m](const httplib::Request& req, httplib::Response& res) {
    current_log = RequestLog{};
    current_log.start = Clock::now();
    current_log.fd = socket_of(req, &current_log.cookie);
    m.request_started();
    // A Range header is ignored, as RFC 9110 allows: every reply is whole. httplib cut a body to the range and
    // kept the status the handler set (200 with 11 bytes of a JSON document; a multipart/byteranges body for
    // two ranges; found by fuzz_request). The request is httplib's own, not const: clearing its ranges is
    // what ignoring the header takes.
    const_cast<httplib::Request&>(req).ranges.clear();
    if (req.method == "GET" || req.method == "HEAD" || req.method == "POST")
      return httplib::Server::HandlerResponse::Unhandled;
    current_log.close_after = true;
    res.set_header("Allow", "GET, HEAD, POST");
    m.send(res, error_reply(405, "method_not_allowed", "method " + req.method + " is not allowed (GET, HEAD, POST)"));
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
    if (m.authorized(req, res)) m.send(res, methods_reply());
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
    if (status == 413) current_log.close_after = true;
    m.send(res, error_reply(status, kind, message));
    res.status = status;
  });
  // A refusal that closes the connection says so (review of issue 31: it sent Keep-Alive). httplib calls this
  // after adding its own Connection or Keep-Alive header and before writing them.
  m.http.set_post_routing_handler([](const httplib::Request&, httplib::Response& res) {
    if (!current_log.close_after) return;
    res.headers.erase("Keep-Alive");
    res.headers.erase("Connection");
    res.set_header("Connection", "close");
  });
  // Called on the connection's thread once the reply is sent.
  m.http.set_logger([&m](const httplib::Request& req, const httplib::Response& res) {
    const RequestLog log = std::exchange(current_log, RequestLog{});  // the next request starts afresh
    last_reply_closed = log.close_after;
    if (m.opt.test.skip_after_reply && m.opt.test.skip_after_reply(req.path)) return;
    m.request_answered(log);
    if (log.close_after) close_after_reply(log.fd);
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
