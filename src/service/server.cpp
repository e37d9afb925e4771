#include "service/server.h"

#include <arpa/inet.h>
#include <httplib.h>
#include <netinet/in.h>
#include <sys/socket.h>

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
#include <tuple>
#include <vector>

#include "core/errors.h"
#include "core/fmt_detail.h"
#include "core/timestamp.h"
#include "io/json_text.h"

namespace nctd::service {

namespace {

using Clock = std::chrono::steady_clock;

// What the access log needs of the request being handled on this thread
// (httplib calls the logger on the handler's thread, after it).
struct RequestLog {
  Clock::time_point start;
  std::string instance;
  int users = -1;
  // The request was answered before its body was read (415, 405, 413, 408): the connection is closed after
  // the reply, since what is left of the body cannot be parsed as the next request.
  bool close_after = false;
};
thread_local RequestLog current_log;

std::string address_of(const sockaddr_storage& a, int& port) {
  char text[INET6_ADDRSTRLEN] = {0};
  if (a.ss_family == AF_INET) {
    const auto* v4 = reinterpret_cast<const sockaddr_in*>(&a);
    inet_ntop(AF_INET, &v4->sin_addr, text, sizeof text);
    port = ntohs(v4->sin_port);
  } else if (a.ss_family == AF_INET6) {
    const auto* v6 = reinterpret_cast<const sockaddr_in6*>(&a);
    inet_ntop(AF_INET6, &v6->sin6_addr, text, sizeof text);
    port = ntohs(v6->sin6_port);
  }
  return text;
}

// The connection's socket, found by its two ends: httplib hands handlers the
// addresses, not the descriptor, and a hang-up is only seen on the socket.
int socket_of(const httplib::Request& req) {
  // Only the open descriptors (a container's limit can be 2^20; the open ones are a few dozen).
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator("/proc/self/fd", ec)) {
    int fd = -1;
    try {
      fd = std::stoi(entry.path().filename().string());
    } catch (const std::exception&) {
      continue;
    }
    sockaddr_storage peer{}, local{};
    socklen_t pl = sizeof peer, ll = sizeof local;
    if (getpeername(fd, reinterpret_cast<sockaddr*>(&peer), &pl) != 0) continue;
    if (getsockname(fd, reinterpret_cast<sockaddr*>(&local), &ll) != 0) continue;
    int peer_port = -1, local_port = -1;
    const std::string peer_addr = address_of(peer, peer_port);
    address_of(local, local_port);
    if (peer_port == req.remote_port && local_port == req.local_port && peer_addr == req.remote_addr) return fd;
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

// The connections of the listening port as the kernel has them: descriptor, peer address and port.
struct Connection {
  int fd;
  std::string peer;
  int peer_port;
  bool operator<(const Connection& o) const {
    return std::tie(fd, peer, peer_port) < std::tie(o.fd, o.peer, o.peer_port);
  }
};
std::vector<Connection> connections_on(int local_port) {
  std::vector<Connection> out;
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator("/proc/self/fd", ec)) {
    int fd = -1;
    try {
      fd = std::stoi(entry.path().filename().string());
    } catch (const std::exception&) {
      continue;
    }
    sockaddr_storage peer{}, local{};
    socklen_t pl = sizeof peer, ll = sizeof local;
    if (getpeername(fd, reinterpret_cast<sockaddr*>(&peer), &pl) != 0) continue;
    if (getsockname(fd, reinterpret_cast<sockaddr*>(&local), &ll) != 0) continue;
    int peer_port = -1, port = -1;
    const std::string addr = address_of(peer, peer_port);
    address_of(local, port);
    if (port == local_port) out.push_back({fd, addr, peer_port});
  }
  return out;
}

}  // namespace

struct Server::Impl {
  ServeOptions opt;
  httplib::Server http;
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
  // the body has its own deadline in read_body. "Busy": the headers are in, the request is being handled.
  std::mutex connections_mutex;
  std::map<std::pair<std::string, int>, bool> busy;  // by peer address and port
  std::map<Connection, Clock::time_point> waiting_since;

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

  void set_busy(const httplib::Request& req, bool on) {
    std::lock_guard<std::mutex> lock(connections_mutex);
    const auto key = std::make_pair(req.remote_addr, req.remote_port);
    if (on) {
      busy[key] = true;
      return;
    }
    busy.erase(key);
    for (auto& [c, since] : waiting_since)  // a new request starts now on this kept-alive connection
      if (c.peer == req.remote_addr && c.peer_port == req.remote_port) since = Clock::now();
  }

  // Every 0.1 s: hang-ups of solves under way. Every 0.5 s: connections whose headers are overdue (and,
  // once stopping, every connection between requests, so that a stop does not wait for idle clients).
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
    const std::vector<Connection> now_open = connections_on(opt.port);
    const Clock::time_point now = Clock::now();
    std::lock_guard<std::mutex> lock(connections_mutex);
    std::map<Connection, Clock::time_point> next;
    for (const Connection& c : now_open) {
      auto it = waiting_since.find(c);
      const Clock::time_point since = it == waiting_since.end() ? now : it->second;
      const bool handling = busy.count({c.peer, c.peer_port}) > 0;
      if (!handling && (stopping.load() || now - since > std::chrono::duration<double>(opt.request_timeout_s))) {
        shutdown(c.fd, SHUT_RDWR);  // httplib's read fails at once and the thread closes the socket
        continue;
      }
      next[c] = since;
    }
    waiting_since = std::move(next);
  }

  void send(httplib::Response& res, const Reply& r) {
    res.status = r.status;
    res.set_content(r.body, r.content_type.c_str());
    current_log.instance = r.instance;
    current_log.users = r.users;
  }

  // The bearer token, when one is set; false after answering 401.
  bool authorized(const httplib::Request& req, httplib::Response& res) {
    if (opt.token.empty() || req.get_header_value("Authorization") == "Bearer " + opt.token) return true;
    res.set_header("WWW-Authenticate", "Bearer");
    send(res, error_reply(401, "unauthorized", "a valid bearer token is required (Authorization: Bearer ...)"));
    return false;
  }

  // The body, read through httplib's content reader (which undoes chunked and gzip/deflate encodings) so
  // that its decoded size is counted as it arrives: httplib bounds only a declared Content-Length. False
  // after answering 413 (decoded size over the limit), 408 (the body's deadline passed, or it stopped
  // arriving) or 400 (a broken encoding).
  bool read_body(const httplib::Request& req, httplib::Response& res, const httplib::ContentReader& reader,
                 std::string& body) {
    const Clock::time_point start = Clock::now();
    Clock::time_point last = start;
    const auto deadline = std::chrono::duration<double>(opt.request_timeout_s);
    bool too_large = false, overdue = false;
    const bool ok = reader([&](const char* data, size_t n) {
      last = Clock::now();
      if (body.size() + n > opt.max_body_bytes) return !(too_large = true);
      if (last - start > deadline) return !(overdue = true);
      body.append(data, n);
      return true;
    });
    if (ok) return true;
    current_log.close_after = true;
    const std::string declared = req.get_header_value("Content-Length");
    const bool stalled = Clock::now() - last >= std::chrono::duration<double>(opt.read_timeout_s * 0.9);
    if (too_large || res.status == 413)  // counted here, or a Content-Length over the limit (httplib's check)
      send(res, error_reply(413, "too_large",
                            "the body is larger than the service's limit of " + std::to_string(opt.max_body_bytes) +
                                " bytes (decoded)"));
    else if (overdue || stalled)
      send(res, error_reply(408, "timeout",
                            "the body" + (declared.empty() ? std::string() : " (" + declared + " bytes declared)") +
                                " did not arrive in " +
                                detail::fmtnum(overdue ? opt.request_timeout_s : opt.read_timeout_s) + " s"));
    else if (res.status == 415)
      send(res, error_reply(415, "unsupported_media_type",
                            "Content-Encoding \"" + req.get_header_value("Content-Encoding") +
                                "\" is not supported (gzip and deflate are)"));
    else
      send(res, error_reply(400, "syntax", "the body could not be read (broken chunked or gzip encoding)"));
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
                const int fd = socket_of(req);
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
    current_log = RequestLog{Clock::now(), "", -1, false};
    m.set_busy(req, true);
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
  // Called on the connection's thread once the reply is sent.
  m.http.set_logger([&m](const httplib::Request& req, const httplib::Response& res) {
    m.set_busy(req, false);
    if (current_log.close_after) {
      current_log.close_after = false;
      close_after_reply(socket_of(req));
    }
    if (!m.opt.log) return;
    const double ms = std::chrono::duration<double, std::milli>(Clock::now() - current_log.start).count();
    nlohmann::json line = {{"time", utc_now()},
                           {"method", req.method},
                           {"path", req.path},
                           {"status", res.status},
                           {"ms", std::round(ms * 10) / 10}};
    if (!current_log.instance.empty()) line["instance"] = current_log.instance;
    if (current_log.users >= 0) line["n"] = current_log.users;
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

int Server::in_flight() const {
  std::lock_guard<std::mutex> lock(impl_->gate_mutex);
  return impl_->running + impl_->waiting;
}

}  // namespace nctd::service
