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
#include <mutex>
#include <nlohmann/json.hpp>
#include <thread>

#include "core/errors.h"
#include "core/timestamp.h"

namespace nctd::service {

namespace {

using Clock = std::chrono::steady_clock;

// What the access log needs of the request being handled on this thread
// (httplib calls the logger on the handler's thread, after it).
struct RequestLog {
  Clock::time_point start;
  std::string instance;
  int users = -1;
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

  void watch_loop() {
    while (!stopping.load()) {
      {
        std::lock_guard<std::mutex> lock(watch_mutex);
        for (Watched& w : watched)
          if (w.fd >= 0 && hung_up(w.fd)) w.cancel->store(true);
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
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

  void post(const httplib::Request& req, httplib::Response& res) {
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
      r = handle_post(req.path, req.body, opt.limits, &cancel, gate);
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
  m.http.set_tcp_nodelay(true);  // a reply's header and body go out at once (Nagle + delayed ACK cost 40 ms)  // an
                                 // idle kept-alive connection does not hold up a shutdown for long
  // Only the log's clock here: auth is checked in the handlers, once httplib has read the body, so that a
  // refused request leaves nothing unread on a kept-alive connection.
  m.http.set_pre_routing_handler([](const httplib::Request&, httplib::Response&) {
    current_log = RequestLog{Clock::now(), "", -1};
    return httplib::Server::HandlerResponse::Unhandled;
  });
  m.http.Get("/health", [&m](const httplib::Request&, httplib::Response& res) {
    nlohmann::json j = {{"status", m.stopping.load() ? "stopping" : "ok"}, {"in_flight", 0}};
    {
      std::lock_guard<std::mutex> lock(m.gate_mutex);
      j["in_flight"] = m.running + m.waiting;
    }
    res.set_content(j.dump() + "\n", "application/json");
  });
  m.http.Get("/methods", [&m](const httplib::Request& req, httplib::Response& res) {
    if (m.authorized(req, res)) m.send(res, methods_reply());
  });
  for (const char* path : {"/check", "/solve", "/evaluate", "/replan", "/report"})
    m.http.Post(path, [&m](const httplib::Request& req, httplib::Response& res) { m.post(req, res); });
  // httplib's own refusals (404, 405, 413, 400 for a bad request line) get a JSON body too.
  m.http.set_error_handler([&m](const httplib::Request& req, httplib::Response& res) {
    if (!res.body.empty()) return;
    int status = res.status;
    // httplib answers 400 when the body stops arriving (its read timeout): that is a 408.
    const std::string declared = req.get_header_value("Content-Length");
    if (status == 400 && !declared.empty() && declared.find_first_not_of("0123456789") == std::string::npos &&
        declared.size() < 19 && std::stoull(declared) > req.body.size())
      status = 408;
    const std::string message = status == 413 ? "the body is larger than the service's limit of " +
                                                    std::to_string(m.opt.max_body_bytes) + " bytes"
                                : status == 404 ? "no endpoint " + req.method + " " + req.path
                                : status == 408 ? "the body (" + declared + " bytes declared) did not arrive in " +
                                                      std::to_string(m.opt.read_timeout_s) + " s"
                                                : "request refused (HTTP " + std::to_string(status) + ")";
    const char* kind = status == 413 ? "too_large" : status == 404 ? "not_found" : status == 408 ? "timeout" : "http";
    m.send(res, error_reply(status, kind, message));
    res.status = status;
  });
  m.http.set_logger([&m](const httplib::Request& req, const httplib::Response& res) {
    if (!m.opt.log) return;
    const double ms = std::chrono::duration<double, std::milli>(Clock::now() - current_log.start).count();
    nlohmann::json line = {{"time", utc_now()},
                           {"method", req.method},
                           {"path", req.path},
                           {"status", res.status},
                           {"ms", std::round(ms * 10) / 10}};
    if (!current_log.instance.empty()) line["instance"] = current_log.instance;
    if (current_log.users >= 0) line["n"] = current_log.users;
    m.opt.log(line.dump());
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
  return port;
}

void Server::run() {
  Impl& m = *impl_;
  if (m.stopping.load()) return;  // stopped before it started (a signal during start-up)
  m.watcher = std::thread([&m] { m.watch_loop(); });
  m.http.listen_after_bind();  // returns after stop(), once the pool has answered every accepted request
  m.stopping.store(true);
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
