// nctd serve over real HTTP on loopback (issue 15): every endpoint, every
// error class, the limits (body size, busy workers), auth on and off, a
// client hang-up cancelling its solve, and SIGTERM during load (the binary).
#include <arpa/inet.h>
#include <fcntl.h>
#include <gtest/gtest.h>
#include <httplib.h>
#include <net/if.h>
#include <netinet/in.h>
#include <signal.h>
#include <spawn.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <future>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "core/errors.h"
#include "io/instance_json.h"
#include "service/server.h"
#include "support/test_support.h"

extern char** environ;

namespace nctd {
namespace {

using nlohmann::json;

std::string example(const std::string& name) {
  return testing::read_file(std::string(NCTD_SOURCE_DIR) + "/examples/" + name);
}

// A server on a free loopback port, serving on its own thread.
class Live {
 public:
  explicit Live(service::ServeOptions opt = {})
      : server_([&] {
          opt.port = 0;
          opt.log = [this](const std::string& line) {
            std::lock_guard<std::mutex> lock(mutex_);
            log_.push_back(line);
          };
          return opt;
        }()) {
    port_ = server_.bind();
    thread_ = std::thread([this] { server_.run(); });
  }
  ~Live() {
    server_.stop();
    thread_.join();
  }
  httplib::Client client() const {
    httplib::Client c("127.0.0.1", port_);
    c.set_read_timeout(60, 0);
    return c;
  }
  service::Server& server() { return server_; }
  std::vector<std::string> log() {
    std::lock_guard<std::mutex> lock(mutex_);
    return log_;
  }
  int port() const { return port_; }

 private:
  std::mutex mutex_;
  std::vector<std::string> log_;
  service::Server server_;
  int port_ = 0;
  std::thread thread_;
};

json body_of(const httplib::Result& r) { return json::parse(r->body); }

TEST(Service, EveryEndpointAnswersWithTheSpecDocuments) {
  Live live;
  auto c = live.client();
  auto r = c.Get("/health");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200);
  EXPECT_EQ(body_of(r)["status"], "ok");

  r = c.Get("/methods");
  ASSERT_TRUE(r);
  bool search = false;
  const json methods = body_of(r);
  for (const json& m : methods["methods"])
    if (m["name"] == "search") {
      search = true;
      bool time_limit = false;
      for (const json& o : m["options"])
        time_limit = time_limit || (o["name"] == "time-limit" && o["type"] == "number");
      EXPECT_TRUE(time_limit) << m.dump();
    }
  EXPECT_TRUE(search);

  const std::string day = example("worked-example.json");
  r = c.Post("/check", day, "application/json");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200) << r->body;
  EXPECT_EQ(body_of(r)["valid"], true);

  // A bare day is solved with the defaults; an envelope chooses the method.
  const json envelope = {{"instance", json::parse(day)}, {"method", "milp"}, {"options", {{"time-limit", 30}}}};
  r = c.Post("/solve", envelope.dump(), "application/json");
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200) << r->body;
  const json plan = body_of(r);
  EXPECT_EQ(plan["status"], "optimal");
  EXPECT_NEAR(plan["objective"]["ot"].get<double>(), 31.933333, 1e-5);  // SPEC §3

  r = c.Post("/evaluate", json{{"instance", json::parse(day)}, {"solution", plan}}.dump(), "application/json");
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200) << r->body;
  EXPECT_EQ(body_of(r)["feasible"], true);
  EXPECT_NEAR(body_of(r)["objective"]["ot"].get<double>(), 31.933333, 1e-5);

  r = c.Post("/report", json{{"instance", json::parse(day)}, {"solution", plan}}.dump(), "application/json");
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200);
  EXPECT_NE(r->get_header_value("Content-Type").find("text/html"), std::string::npos);
  EXPECT_NE(r->body.find("data-user=\"d\""), std::string::npos);

  const std::string city = example("maebashi-sim-20-0001.json");
  r = c.Post("/solve", json{{"instance", json::parse(city)}, {"options", {{"max-iterations", 300}}}}.dump(),
             "application/json");
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200) << r->body;
  const json city_plan = body_of(r);
  const json replan = {
      {"instance", json::parse(city)},
      {"plan", city_plan},
      {"now", "08:30"},
      {"add",
       {{{"id", "u21"}, {"lat", 36.395}, {"lng", 139.07}, {"pickup", "09:05"}, {"arrive_by", "09:40"}, {"task", 3}}}},
      {"options", {{"max-iterations", 200}}}};
  r = c.Post("/replan", replan.dump(), "application/json");
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200) << r->body;
  const json out = body_of(r);
  EXPECT_EQ(out["day"]["users"].size(), 21u);
  EXPECT_EQ(out["plan"]["feasible"], true);
  bool added = false;
  for (const json& ch : out["plan"]["changes"]) added = added || (ch["kind"] == "added" && ch["user"] == "u21");
  EXPECT_TRUE(added);

  // One access-log line per request, with the day's name and size where one was read.
  // (httplib logs after the reply is sent: wait for the last line.)
  for (int i = 0; i < 100 && live.log().size() < 8; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  const auto lines = live.log();
  ASSERT_EQ(lines.size(), 8u);
  // (Lines may come out of order: each is written after its reply, on the thread that served it.)
  json solve_line;
  for (const std::string& line : lines) {
    const json j = json::parse(line);
    if (j["path"] == "/solve" && j.value("instance", "") == "worked-example") solve_line = j;
  }
  ASSERT_FALSE(solve_line.is_null());
  EXPECT_EQ(solve_line["status"], 200);
  EXPECT_EQ(solve_line["n"], 4);
  EXPECT_TRUE(solve_line.contains("ms"));
  EXPECT_TRUE(solve_line.contains("time"));
}

TEST(Service, ErrorsAreJsonWithTheCliMessageAndTheirStatus) {
  service::ServeOptions opt;
  opt.max_body_bytes = 64 << 10;
  Live live(opt);
  auto c = live.client();
  auto expect_error = [&](const httplib::Result& r, int status, const std::string& text) {
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, status) << r->body;
    const json e = json::parse(r->body)["error"];
    EXPECT_EQ(e["status"], status);
    EXPECT_NE(e["message"].get<std::string>().find(text), std::string::npos) << e.dump();
  };
  expect_error(c.Post("/solve", "{\"instance\": ", "application/json"), 400, "malformed JSON");
  json day = json::parse(example("worked-example.json"));
  day["users"][0]["pickup"] = "25:99";
  expect_error(c.Post("/solve", json{{"instance", day}}.dump(), "application/json"), 422, "users[0].pickup");
  day = json::parse(example("worked-example.json"));
  expect_error(c.Post("/solve", json{{"instance", day}, {"options", {{"time-limit", -1}}}}.dump(), "application/json"),
               422, "options.time-limit");
  expect_error(
      c.Post("/solve", json{{"instance", day}, {"options", {{"export", "/tmp/x.mps"}}}}.dump(), "application/json"),
      422, "names a file on the server");
  expect_error(c.Post("/solve", json{{"instance", day}, {"method", "nope"}}.dump(), "application/json"), 422,
               "unknown method");
  expect_error(c.Post("/solve", json{{"instance", day}, {"colour", 1}}.dump(), "application/json"), 422,
               "unknown key \"colour\"");
  expect_error(c.Get("/nowhere"), 404, "no endpoint");
  expect_error(c.Post("/solve", std::string(100 << 10, ' '), "application/json"), 413, "larger than");
  // The service's time cap: a request asking more runs at most the cap, and says so.
  service::ServeOptions capped;
  capped.limits.max_time_limit_s = 0.3;
  Live short_live(capped);
  auto sc = short_live.client();
  const auto t0 = std::chrono::steady_clock::now();
  auto r = sc.Post("/solve", json{{"instance", day}, {"options", {{"time-limit", 100}}}}.dump(), "application/json");
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200);
  EXPECT_LT(s, 5);
  EXPECT_NE(r->body.find("time limit capped"), std::string::npos);
  // max-iterations alone gets the cap as its limit, said so; insertion reads none and runs to its end.
  r = sc.Post("/solve", json{{"instance", day}, {"options", {{"max-iterations", 100000000}}}}.dump(),
              "application/json");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200);
  EXPECT_NE(r->body.find("time limit set to the service's 0.3 s"), std::string::npos) << r->body.substr(0, 300);
  r = sc.Post("/solve", json{{"instance", day}, {"method", "insertion"}}.dump(), "application/json");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200) << r->body;
}

TEST(Service, ABodyThatStopsArrivingIsAnsweredWith408) {
  service::ServeOptions opt;
  opt.read_timeout_s = 1;
  Live live(opt);
  const int fd = socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(static_cast<uint16_t>(live.port()));
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ASSERT_EQ(connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr), 0);
  const std::string partial = "POST /solve HTTP/1.1\r\nHost: x\r\nContent-Length: 100\r\n\r\n{\"instance\"";
  ASSERT_EQ(send(fd, partial.data(), partial.size(), 0), static_cast<ssize_t>(partial.size()));
  // Read the whole reply (its header and body may come in separate segments), at most 5 s.
  timeval wait{5, 0};
  setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &wait, sizeof wait);
  std::string reply;
  char chunk[4096];
  while (reply.find("\n}\n") == std::string::npos) {
    const ssize_t n = recv(fd, chunk, sizeof chunk, 0);
    if (n <= 0) break;
    reply.append(chunk, static_cast<size_t>(n));
  }
  close(fd);
  EXPECT_EQ(reply.rfind("HTTP/1.1 408", 0), 0u) << reply;
  EXPECT_NE(reply.find("stopped arriving: nothing came for 1 s"), std::string::npos) << reply;
}

TEST(Service, ABearerTokenGuardsEverythingButHealth) {
  service::ServeOptions opt;
  opt.token = "s3cret";
  Live live(opt);
  auto c = live.client();
  const std::string day = example("worked-example.json");
  auto r = c.Post("/check", day, "application/json");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 401);
  EXPECT_EQ(r->get_header_value("WWW-Authenticate"), "Bearer");
  c.set_bearer_token_auth("wrong");
  EXPECT_EQ(c.Post("/check", day, "application/json")->status, 401);
  c.set_bearer_token_auth("s3cret");
  EXPECT_EQ(c.Post("/check", day, "application/json")->status, 200);
  httplib::Client open("127.0.0.1", live.port());
  EXPECT_EQ(open.Get("/health")->status, 200);
  EXPECT_EQ(open.Get("/methods")->status, 401);
}

json slow_solve(double seconds) {
  return {{"instance", json::parse(example("maebashi-sim-20-0001.json"))}, {"options", {{"time-limit", seconds}}}};
}

TEST(Service, AFullQueueIsRefusedAtOnceWithRetryAfter) {
  service::ServeOptions opt;
  opt.workers = 1;
  opt.queue = 0;
  Live live(opt);
  auto first = std::async(std::launch::async, [&] {
    auto c = live.client();
    return c.Post("/solve", slow_solve(1.5).dump(), "application/json")->status;
  });
  while (live.server().in_flight() == 0) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  auto c = live.client();
  const std::string quick = example("worked-example.json");  // a bare day: a solve with the defaults
  const auto t0 = std::chrono::steady_clock::now();
  auto r = c.Post("/solve", quick, "application/json");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 503);
  EXPECT_EQ(r->get_header_value("Retry-After"), "1");
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 1.0);
  // A bad request is told so at once, busy or not; a check needs a worker too (issue 31, item 5).
  EXPECT_EQ(c.Post("/solve", "{\"instance\": 1}", "application/json")->status, 422);
  EXPECT_EQ(c.Post("/check", quick, "application/json")->status, 503);
  EXPECT_EQ(first.get(), 200);
  EXPECT_EQ(c.Post("/evaluate", "{}", "application/json")->status, 422);
  r = c.Post("/solve", json{{"instance", json::parse(quick)}, {"options", {{"max-iterations", 50}}}}.dump(),
             "application/json");
  EXPECT_EQ(r->status, 200);  // free again
}

// Issue 31, item 5: /check, /evaluate and /report had no worker limit (six concurrent checks of a 5000-user
// day peaked at 1.57 GB). They take a place in the solves' pool: beyond it they wait or get 503 as /solve does.
TEST(ServiceReliability, ChecksEvaluationsAndReportsShareTheSolvesWorkerPool) {
  const std::string day = example("worked-example.json");
  const json scored = [&] {
    Live free_server;
    auto c = free_server.client();
    return body_of(c.Post("/solve", json{{"instance", json::parse(day)}, {"options", {{"max-iterations", 20}}}}.dump(),
                          "application/json"));
  }();
  const std::string pair = json{{"instance", json::parse(day)}, {"solution", scored}}.dump();
  auto wait_for = [](Live& live, int n) {
    const auto t0 = std::chrono::steady_clock::now();
    while (live.server().in_flight() < n && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(5))
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
  };
  {  // One worker, no queue: with a solve running, each is refused at once.
    service::ServeOptions opt;
    opt.workers = 1;
    opt.queue = 0;
    Live live(opt);
    auto first = std::async(std::launch::async, [&] {
      auto c = live.client();
      return c.Post("/solve", slow_solve(1.5).dump(), "application/json")->status;
    });
    wait_for(live, 1);
    auto c = live.client();
    const auto t0 = std::chrono::steady_clock::now();
    for (const auto& [path, body] :
         std::vector<std::pair<std::string, std::string>>{{"/check", day}, {"/evaluate", pair}, {"/report", pair}}) {
      const auto r = c.Post(path, body, "application/json");
      ASSERT_TRUE(r) << path;
      EXPECT_EQ(r->status, 503) << path;
      EXPECT_EQ(r->get_header_value("Retry-After"), "1") << path;
    }
    EXPECT_EQ(c.Post("/check", "{", "application/json")->status, 400);  // not JSON: told at once
    EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 1.0);
    EXPECT_EQ(first.get(), 200);
    EXPECT_EQ(c.Post("/check", day, "application/json")->status, 200);  // free again
    EXPECT_EQ(c.Post("/report", pair, "application/json")->status, 200);
  }
  {  // One worker, a queue of one: a check waits for the running solve, then is answered.
    service::ServeOptions opt;
    opt.workers = 1;
    opt.queue = 1;
    Live live(opt);
    const auto t0 = std::chrono::steady_clock::now();
    auto first = std::async(std::launch::async, [&] {
      auto c = live.client();
      return c.Post("/solve", slow_solve(1.0).dump(), "application/json")->status;
    });
    wait_for(live, 1);
    auto check = std::async(std::launch::async, [&] {
      auto c = live.client();
      return c.Post("/check", day, "application/json")->status;
    });
    wait_for(live, 2);
    EXPECT_EQ(live.server().in_flight(), 2);  // the check is waiting, counted in /health's in_flight
    auto c = live.client();
    EXPECT_EQ(c.Post("/evaluate", pair, "application/json")->status, 503);  // the queue is full
    EXPECT_EQ(check.get(), 200);
    EXPECT_GE(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 0.9);
    EXPECT_EQ(first.get(), 200);
  }
}

TEST(Service, AClientThatHangsUpCancelsItsSolve) {
  Live live;
  {
    httplib::Client impatient("127.0.0.1", live.port());
    impatient.set_read_timeout(0, 300000);  // gives up after 0.3 s
    const auto r = impatient.Post("/solve", slow_solve(30).dump(), "application/json");
    EXPECT_FALSE(r);
  }
  // The 30 s solve stops within a second of the hang-up (the watcher polls every 0.1 s).
  const auto t0 = std::chrono::steady_clock::now();
  while (live.server().in_flight() > 0 && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(5))
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  EXPECT_EQ(live.server().in_flight(), 0);
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 2.0);
}

TEST(Service, SigtermDuringLoadAnswersEveryAcceptedRequest) {
  const int port = 21000 + static_cast<int>(getpid() % 5000);
  const std::string port_text = std::to_string(port);
  // The binary as deployed: a token from a file, the access log to a file.
  const std::string dir = ::testing::TempDir();
  const std::string token_file = dir + "/nctd-token-" + port_text, log_file = dir + "/nctd-access-" + port_text;
  { std::ofstream(token_file) << "tok-" << port_text << "\n"; }
  std::remove(log_file.c_str());
  std::vector<std::string> args = {NCTD_BINARY, "serve", "--port", port_text, "--workers",    "2",
                                   "--queue",   "8",     "--log",  log_file,  "--token-file", token_file};
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  ASSERT_EQ(posix_spawn(&pid, NCTD_BINARY, nullptr, nullptr, argv.data(), environ), 0);
  httplib::Client probe("127.0.0.1", port);
  for (int i = 0; i < 100 && !probe.Get("/health"); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  ASSERT_TRUE(probe.Get("/health"));
  EXPECT_EQ(probe.Get("/methods")->status, 401);
  const std::string token = "tok-" + port_text;
  // Six 20 s solves: two running, four queued; SIGTERM after half a second.
  std::vector<std::future<std::pair<int, std::string>>> replies;
  for (int i = 0; i < 6; ++i)
    replies.push_back(std::async(std::launch::async, [port, token] {
      httplib::Client c("127.0.0.1", port);
      c.set_read_timeout(60, 0);
      c.set_bearer_token_auth(token);
      const auto r = c.Post("/solve", slow_solve(20).dump(), "application/json");
      return r ? std::make_pair(r->status, r->body) : std::make_pair(-1, std::string());
    }));
  // SIGTERM once all six are accepted and read (in /health's in_flight): a client that had not connected yet
  // would be refused, which says nothing about the server.
  for (int i = 0; i < 200; ++i) {
    const auto h = probe.Get("/health");
    if (h && json::parse(h->body)["in_flight"] == 6) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  const auto t0 = std::chrono::steady_clock::now();
  kill(pid, SIGTERM);
  for (auto& f : replies) {
    const auto [status, body] = f.get();
    ASSERT_EQ(status, 200) << body;  // none lost
    const json j = json::parse(body);
    EXPECT_TRUE(j["status"] == "interrupted" || j["status"] == "feasible") << body.substr(0, 400);
    EXPECT_EQ(j["feasible"], true);
  }
  int wstatus = 0;
  ASSERT_EQ(waitpid(pid, &wstatus, 0), pid);
  EXPECT_TRUE(WIFEXITED(wstatus));
  EXPECT_EQ(WEXITSTATUS(wstatus), 0);
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 10.0);
  // One JSON line per request: the probes, then the six solves.
  std::ifstream log(log_file);
  int solves = 0, lines = 0;
  for (std::string line; std::getline(log, line); ++lines) {
    const json j = json::parse(line);
    if (j["path"] == "/solve" && j["status"] == 200 && j["n"] == 20) ++solves;
  }
  EXPECT_EQ(solves, 6);
  EXPECT_GE(lines, 8);
}

// Issue 31: what one client sends must never end or starve the service.

// A raw connection to the server: sends bytes as given (no client library fixes them) and reads the reply.
class Raw {
 public:
  explicit Raw(int port) : fd_(socket(AF_INET, SOCK_STREAM, 0)) {
    sockaddr_in addr{};
    addr.sin_family = AF_INET;
    addr.sin_port = htons(static_cast<uint16_t>(port));
    addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    connected_ = connect(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof addr) == 0;
    port_ = port;
  }
  // From a given local port (0: any), with SO_REUSEADDR; connect() separately.
  Raw(int port, int local_port) : fd_(socket(AF_INET, SOCK_STREAM, 0)), port_(port) {
    const int yes = 1;
    setsockopt(fd_, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
    sockaddr_in local{};
    local.sin_family = AF_INET;
    local.sin_port = htons(static_cast<uint16_t>(local_port));
    local.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    bound_ = ::bind(fd_, reinterpret_cast<sockaddr*>(&local), sizeof local) == 0;
  }
  bool connect_now() {
    sockaddr_in addr{};
    addr.sin_family = AF_INET;
    addr.sin_port = htons(static_cast<uint16_t>(port_));
    addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    return connected_ = bound_ && connect(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof addr) == 0;
  }
  // This end's port.
  int local_port() const {
    sockaddr_in a{};
    socklen_t len = sizeof a;
    getsockname(fd_, reinterpret_cast<sockaddr*>(&a), &len);
    return ntohs(a.sin_port);
  }
  // Closes with a reset (no TIME_WAIT: the port can be bound again at once).
  void reset() {
    const linger l{1, 0};
    setsockopt(fd_, SOL_SOCKET, SO_LINGER, &l, sizeof l);
    close(fd_);
    fd_ = -1;
  }
  void shutdown_write() { shutdown(fd_, SHUT_WR); }
  // A receive buffer of a few kB (before connect_now): a client that reads nothing soon fills the server's socket.
  void small_receive_buffer() {
    const int size = 4096;
    setsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &size, sizeof size);
  }
  void shutdown_both() { shutdown(fd_, SHUT_RDWR); }
  ~Raw() {
    if (fd_ >= 0) close(fd_);
  }
  bool connected() const { return connected_; }
  bool send_text(const std::string& text) {
    return ::send(fd_, text.data(), text.size(), MSG_NOSIGNAL) == static_cast<ssize_t>(text.size());
  }
  // Everything until the server closes or `seconds` pass.
  std::string read_all(double seconds = 5) {
    timeval wait{0, 100000};
    setsockopt(fd_, SOL_SOCKET, SO_RCVTIMEO, &wait, sizeof wait);
    std::string reply;
    char chunk[4096];
    const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    while (std::chrono::steady_clock::now() < until) {
      const ssize_t n = recv(fd_, chunk, sizeof chunk, 0);
      if (n == 0) {
        closed_ = true;
        break;
      }
      if (n > 0) reply.append(chunk, static_cast<size_t>(n));
    }
    return reply;
  }
  bool closed() const { return closed_; }

 private:
  int fd_;
  int port_ = 0;
  bool connected_ = false, closed_ = false, bound_ = false;
};

// The status of a raw reply, and its JSON body's error message.
int status_of(const std::string& reply) {
  return reply.rfind("HTTP/1.1 ", 0) == 0 ? std::stoi(reply.substr(9, 3)) : -1;
}
std::string message_of(const std::string& reply) {
  const size_t body = reply.find("\r\n\r\n");
  if (body == std::string::npos) return "";
  return json::parse(reply.substr(body + 4))["error"]["message"].get<std::string>();
}

// /health answers, and fast: the server is up and not starved.
void expect_healthy(const Live& live, double within_s = 0.5) {
  httplib::Client c("127.0.0.1", live.port());
  c.set_read_timeout(5, 0);
  const auto t0 = std::chrono::steady_clock::now();
  const auto r = c.Get("/health");
  ASSERT_TRUE(r) << "the server no longer answers";
  EXPECT_EQ(r->status, 200);
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), within_s);
}

TEST(ServiceReliability, BytesThatAreNotUtf8InThePathOrMethodGetAJsonReply) {
  service::ServeOptions opt;
  opt.token = "t";
  Live live(opt);  // with the access log on, as the method is logged too
  for (const std::string& line : {std::string("GET /\xff HTTP/1.1"), std::string("GET /%ff HTTP/1.1"),
                                  std::string("G\xffT / HTTP/1.1"), std::string("POST /\xc3\x28 HTTP/1.1")}) {
    Raw raw(live.port());
    ASSERT_TRUE(raw.connected());
    ASSERT_TRUE(raw.send_text(line + "\r\nHost: x\r\nContent-Length: 0\r\n\r\n"));
    const std::string reply = raw.read_all(2);
    const int status = status_of(reply);
    EXPECT_TRUE(status == 404 || status == 400) << reply;
    // The body is JSON, with the bad bytes replaced (U+FFFD), never raw.
    const size_t body = reply.find("\r\n\r\n");
    ASSERT_NE(body, std::string::npos) << reply;
    EXPECT_TRUE(json::accept(reply.substr(body + 4))) << reply;
    expect_healthy(live);
  }
  for (int i = 0; i < 100 && live.log().size() < 8; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  for (const std::string& line : live.log()) EXPECT_TRUE(json::accept(line)) << line;
}

TEST(ServiceReliability, BodiesThatAreNotUtf8AreRefusedWithTheirPosition) {
  Live live;
  auto c = live.client();
  auto r = c.Post("/check", std::string("{\"name\": \"caf\xe9\"}"), "application/json");  // Latin-1 é
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 400) << r->body;
  EXPECT_NE(body_of(r)["error"]["message"].get<std::string>().find("not UTF-8 at line 1, column 14 (byte 0xE9)"),
            std::string::npos)
      << r->body;
  r = c.Post("/solve", std::string("\xff\xfe{\0}\0", 6), "application/json");  // UTF-16 with its byte-order mark
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 400) << r->body;
  EXPECT_NE(r->body.find("UTF-16"), std::string::npos) << r->body;
}

TEST(ServiceReliability, NestingBeyondTheLimitIsRefusedBeforeAnythingRecurses) {
  Live live;
  auto c = live.client();
  std::string deep;
  for (int i = 0; i < 100000; ++i) deep += "{\"a\": ";
  deep += "1" + std::string(100000, '}');
  for (const char* path : {"/solve", "/check", "/evaluate"}) {
    const auto r = c.Post(path, deep, "application/json");
    ASSERT_TRUE(r) << path << ": the server died";
    EXPECT_EQ(r->status, 400) << path;
    EXPECT_NE(r->body.find("nested deeper than 64 levels"), std::string::npos) << r->body.substr(0, 300);
  }
  std::string arrays = std::string(500000, '[') + std::string(500000, ']');
  EXPECT_EQ(c.Post("/solve", arrays, "application/json")->status, 400);
  // A deep warm start inside a valid envelope: the same answer, not a crash.
  std::string warm;
  for (int i = 0; i < 70; ++i) warm += "[";
  warm += std::string(70, ']');
  const auto r =
      c.Post("/solve", "{\"instance\": " + example("worked-example.json") + ", \"warm_start\": " + warm + "}",
             "application/json");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 400);
  EXPECT_NE(r->body.find("warm_start"), std::string::npos) << r->body.substr(0, 300);
  expect_healthy(live);
}

TEST(ServiceReliability, ChunkedAndCompressedBodiesAreBoundedByTheirDecodedSize) {
  service::ServeOptions opt;
  opt.max_body_bytes = 64 << 10;
  Live live(opt);
  // 20 MB of blanks, gzip-compressed by the client to some 20 kB: under the limit as sent, far over it decoded.
  httplib::Client gz("127.0.0.1", live.port());
  gz.set_compress(true);
  auto r = gz.Post("/check", std::string(20 << 20, ' '), "application/json");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 413) << r->body.substr(0, 300);
  EXPECT_NE(r->body.find("limit of 65536 bytes (decoded)"), std::string::npos) << r->body.substr(0, 300);
  // 64 MB in 64 kB chunks (no Content-Length at all).
  httplib::Client chunked("127.0.0.1", live.port());
  int sent = 0;
  r = chunked.Post(
      "/solve",
      [&](size_t, httplib::DataSink& sink) {
        const std::string chunk(64 << 10, ' ');
        if (sent++ < 1024) return sink.write(chunk.data(), chunk.size());
        sink.done();
        return true;
      },
      "application/json");
  if (r) {  // the server may close before the client has sent everything: then there is no reply to read
    EXPECT_EQ(r->status, 413) << r->body.substr(0, 300);
  }
  EXPECT_LT(sent, 1024) << "the server read the whole chunked body";
  // Within the limit, chunked and compressed bodies are read as any other.
  const std::string day = example("worked-example.json");
  r = gz.Post("/check", day, "application/json");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200) << r->body;
  expect_healthy(live);
}

TEST(ServiceReliability, JsonIsReadWhateverTheContentTypeButAMultipartFormIs415) {
  Live live;
  auto c = live.client();
  // 11 kB or more: curl's default (a form type) hit httplib's 8 kB form limit and was answered 413.
  const std::string day = example("maebashi-sim-20-0001.json") + std::string(8192, ' ');
  for (const char* type : {"application/x-www-form-urlencoded", "text/plain", "application/json; charset=utf-8"}) {
    const auto r = c.Post("/check", day, type);
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, 200) << type << ": " << r->body.substr(0, 300);
  }
  httplib::MultipartFormDataItems items = {{"day", day, "day.json", "application/json"}};
  auto r = c.Post("/check", items);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 415) << r->body;
  EXPECT_NE(r->body.find("application/json"), std::string::npos);
  // TRACE and CONNECT with a body: 405 at once (was 408 after the read timeout), with the path's own methods.
  for (const std::string method : {"TRACE", "CONNECT", "PUT", "DELETE"}) {
    Raw raw(live.port());
    const auto t0 = std::chrono::steady_clock::now();
    ASSERT_TRUE(raw.send_text(method + " /check HTTP/1.1\r\nHost: x\r\nContent-Length: " + std::to_string(day.size()) +
                              "\r\n\r\n" + day));
    const std::string reply = raw.read_all(3);
    EXPECT_EQ(status_of(reply), 405) << reply;
    EXPECT_NE(reply.find("Allow: POST\r\n"), std::string::npos) << reply;
    EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 2.0);
  }
  expect_healthy(live);
}

// httplib undoes gzip, deflate and br and passed any other coding through as it came: a "zstd" body was read as
// the JSON text, a "GZIP" one (httplib compares case-sensitively) answered "malformed JSON".
TEST(ServiceReliability, AContentEncodingThatIsNotUndoneIs415) {
  Live live;
  const std::string day = example("worked-example.json");
  for (const std::string coding : {"zstd", "GZIP", "compress", "gzip, zstd"}) {
    Raw raw(live.port());
    ASSERT_TRUE(raw.send_text("POST /check HTTP/1.1\r\nHost: x\r\nContent-Encoding: " + coding +
                              "\r\nContent-Length: " + std::to_string(day.size()) + "\r\n\r\n" + day));
    const std::string reply = raw.read_all(3);
    EXPECT_EQ(status_of(reply), 415) << coding << ": " << reply;
    EXPECT_NE(message_of(reply).find("Content-Encoding \"" + coding + "\" is not supported"), std::string::npos)
        << reply;
    EXPECT_NE(reply.find("Connection: close"), std::string::npos) << reply;
  }
  Raw raw(live.port());  // "identity" is no coding at all
  ASSERT_TRUE(raw.send_text("POST /check HTTP/1.1\r\nHost: x\r\nContent-Encoding: identity\r\nContent-Length: " +
                            std::to_string(day.size()) + "\r\n\r\n" + day));
  EXPECT_EQ(status_of(raw.read_all(2)), 200);
  expect_healthy(live);
}

// A Range header is ignored: httplib cut the reply's body to the range and kept the handler's 200 (found by
// fuzz_request: 11 bytes of the /methods document, "200 OK", Content-Range), also for error replies.
TEST(ServiceReliability, ARangeHeaderIsIgnoredAndEveryReplyIsWhole) {
  Live live;
  const std::string day = example("worked-example.json");
  const std::vector<std::string> requests = {"GET /methods HTTP/1.1\r\nHost: x\r\nRange: bytes=0-10\r\n\r\n",
                                             "GET /health HTTP/1.1\r\nHost: x\r\nRange: bytes=0-1,5-6\r\n\r\n",
                                             "GET /nowhere HTTP/1.1\r\nHost: x\r\nRange: bytes=3-\r\n\r\n",
                                             "POST /check HTTP/1.1\r\nHost: x\r\nRange: bytes=-5\r\nContent-Length: " +
                                                 std::to_string(day.size()) + "\r\n\r\n" + day,
                                             "GET /methods HTTP/1.1\r\nHost: x\r\nRange: bytes=100000000-\r\n\r\n"};
  const std::vector<int> statuses = {200, 200, 404, 200, 200};
  for (size_t i = 0; i < requests.size(); ++i) {
    Raw raw(live.port());
    ASSERT_TRUE(raw.send_text(requests[i]));
    const std::string reply = raw.read_all(1.5);
    EXPECT_EQ(status_of(reply), statuses[i]) << reply.substr(0, 300);
    EXPECT_EQ(reply.find("Content-Range"), std::string::npos) << reply.substr(0, 300);
    EXPECT_NE(reply.find("Content-Type: application/json"), std::string::npos) << reply.substr(0, 300);
    const size_t body = reply.find("\r\n\r\n");
    ASSERT_NE(body, std::string::npos);
    EXPECT_TRUE(json::accept(reply.substr(body + 4))) << reply.substr(0, 300);
  }
}

// A POST /check whose body (announced by `header`) comes as `byte` every `every_ms`, against a server with a 1 s
// request timeout: 408 "did not arrive in 1 s" within `within_s`.
void expect_trickled_body_refused(int port, const std::string& header, const std::string& byte, int every_ms,
                                  double within_s) {
  Raw raw(port);
  ASSERT_TRUE(raw.send_text("POST /check HTTP/1.1\r\nHost: x\r\n" + header + "\r\n\r\n"));
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < 20 && raw.send_text(byte); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(every_ms));
  const std::string reply = raw.read_all(3);
  EXPECT_EQ(status_of(reply), 408) << reply;
  EXPECT_NE(message_of(reply).find("did not arrive in 1 s"), std::string::npos) << reply;
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), within_s);
}

TEST(ServiceReliability, ClientsThatTrickleCannotExtendTheirDeadline) {
  service::ServeOptions opt;
  opt.request_timeout_s = 1;
  opt.read_timeout_s = 1;
  opt.connection_threads = 4;  // fewer threads than trickling clients
  Live live(opt);
  // Headers, one byte every 0.3 s (each read well within the read timeout): closed after about 1 s.
  std::vector<std::unique_ptr<Raw>> slow;
  for (int i = 0; i < 6; ++i) slow.push_back(std::make_unique<Raw>(live.port()));
  const std::string request = "POST /check HTTP/1.1\r\nHost: x\r\n";
  const auto t0 = std::chrono::steady_clock::now();
  size_t at = 0;
  bool all_closed = false;
  while (!all_closed && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(6)) {
    all_closed = true;
    for (auto& raw : slow) all_closed = !raw->send_text(request.substr(at % request.size(), 1)) && all_closed;
    ++at;
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
  }
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_TRUE(all_closed);
  EXPECT_LT(s, 4.0);
  expect_healthy(live);
  // A body, one byte every 0.3 s: 408 once its deadline has passed.
  expect_trickled_body_refused(live.port(), "Content-Length: 100", " ", 300, 5.0);
}

TEST(ServiceReliability, ASecondServerCannotTakeTheSamePort) {
  Live first;
  service::ServeOptions opt;
  opt.port = first.port();
  service::Server second(opt);
  EXPECT_THROW(second.bind(), InputError);  // SO_REUSEPORT let it start and take half the connections
  expect_healthy(first);
}

TEST(ServiceReliability, TheListenBacklogIsWide) {
  Live live;
  // ss(8) shows a listening socket's backlog as its Send-Q; httplib's own is 5.
  FILE* p = popen(("ss -ltnH 'sport = :" + std::to_string(live.port()) + "' 2>/dev/null").c_str(), "r");
  ASSERT_NE(p, nullptr);
  char line[512] = {0};
  const bool got = std::fgets(line, sizeof line, p) != nullptr;
  pclose(p);
  if (!got) GTEST_SKIP() << "ss(8) is not available";
  std::istringstream in(line);
  std::string state;
  int recv_q = 0, send_q = 0;
  in >> state >> recv_q >> send_q;
  EXPECT_GE(send_q, 128) << line;
}

TEST(ServiceReliability, ALockPlanWithoutALockedRouteIsRefusedAsTheCliDoes) {
  Live live;
  auto c = live.client();
  const json day = json::parse(example("worked-example.json"));
  auto r = c.Post("/solve", json{{"instance", day}, {"method", "insertion"}}.dump(), "application/json");
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200) << r->body;
  json plan = body_of(r);
  r = c.Post("/solve", json{{"instance", day}, {"lock", plan}}.dump(), "application/json");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 422) << r->body.substr(0, 300);
  EXPECT_EQ(body_of(r)["error"]["path"], "lock");
  EXPECT_NE(r->body.find("marks no route"), std::string::npos);
  plan["routes"][0]["locked"] = true;
  r = c.Post("/solve", json{{"instance", day}, {"lock", plan}, {"method", "insertion"}}.dump(), "application/json");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200) << r->body.substr(0, 300);
}

// The binary's start-up checks: what runs `nctd serve ARGS` prints and its exit status (it must exit at once).
std::pair<int, std::string> serve_startup(const std::string& args) {
  const std::string command = "timeout 10 " + std::string(NCTD_BINARY) + " serve " + args + " 2>&1";
  FILE* p = popen(command.c_str(), "r");
  std::string out;
  char buf[512];
  while (p && std::fgets(buf, sizeof buf, p)) out += buf;
  const int status = p ? pclose(p) : -1;
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

TEST(ServiceReliability, NanLimitsAndEmptyTokensAreRefusedAtStart) {
  for (const std::string args :
       {"--max-body-mb nan", "--max-time-limit nan", "--max-body-mb inf", "--max-time-limit -1", "--max-body-mb 0",
        "--request-timeout nan", "--request-timeout 0", "--request-timeout -1", "--request-timeout inf",
        "--request-timeout 1e9"}) {
    const auto [code, out] = serve_startup("--port 0 " + args);
    EXPECT_EQ(code, 2) << args << ": " << out;
    EXPECT_NE(out.find(args.substr(0, args.find(' '))), std::string::npos) << out;
    if (args.rfind("--request-timeout", 0) == 0) {
      EXPECT_NE(out.find("seconds in (0, 3600]"), std::string::npos) << out;
    }
  }
  const std::string dir = ::testing::TempDir();
  for (const std::string& text :
       {std::string(""), std::string("\n"), std::string("\nsecret\n"), std::string(" \t\n")}) {
    const std::string file = dir + "/nctd-empty-token";
    { std::ofstream(file) << text; }
    const auto [code, out] = serve_startup("--port 0 --token-file " + file);
    EXPECT_EQ(code, 2) << out;
    EXPECT_NE(out.find("--token-file"), std::string::npos) << out;
  }
}

TEST(ServiceReliability, TheTokenIsTheFirstLineOfItsFileTrimmed) {
  const int port = 26000 + static_cast<int>(getpid() % 5000);
  const std::string file = ::testing::TempDir() + "/nctd-token-lines-" + std::to_string(port);
  { std::ofstream(file) << " tok-" << port << "\t\r\nsecond line\n"; }
  std::vector<std::string> args = {NCTD_BINARY,         "serve", "--port", std::to_string(port), "--token-file", file,
                                   "--request-timeout", "2.5"};
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  ASSERT_EQ(posix_spawn(&pid, NCTD_BINARY, nullptr, nullptr, argv.data(), environ), 0);
  httplib::Client c("127.0.0.1", port);
  for (int i = 0; i < 100 && !c.Get("/health"); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  EXPECT_EQ(c.Get("/methods")->status, 401);
  c.set_bearer_token_auth("tok-" + std::to_string(port));
  const auto r = c.Get("/methods");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200);
  kill(pid, SIGTERM);
  int wstatus = 0;
  ASSERT_EQ(waitpid(pid, &wstatus, 0), pid);
  EXPECT_EQ(WEXITSTATUS(wstatus), 0);
}

// Review of issue 31's fixes.

// The header part of a raw reply.
std::string head_of(const std::string& reply) { return reply.substr(0, reply.find("\r\n\r\n")); }

// The connection front (service/connection_front.h): more trickling clients than connection threads held every
// thread until their header deadline, and /health waited for one (the soak test's --slow 70: up to 5 s).
TEST(ServiceReliability, MoreTricklingClientsThanThreadsDoNotStarveHealth) {
  service::ServeOptions opt;
  opt.request_timeout_s = 3;
  opt.read_timeout_s = 1;
  opt.connection_threads = 4;
  opt.workers = 1;
  opt.queue = 1;
  Live live(opt);
  // 12 clients trickling their headers and 8 trickling a declared body, against 4 threads (of which the body
  // tricklers hold all).
  std::vector<std::unique_ptr<Raw>> headers, bodies;
  for (int i = 0; i < 12; ++i) headers.push_back(std::make_unique<Raw>(live.port()));
  for (int i = 0; i < 8; ++i) {
    bodies.push_back(std::make_unique<Raw>(live.port()));
    ASSERT_TRUE(bodies.back()->send_text("POST /check HTTP/1.1\r\nHost: x\r\nContent-Length: 100000\r\n\r\n"));
  }
  const std::string request = "GET /health HTTP/1.1\r\nX-Slow: ";
  double worst = 0;
  int answered = 0;
  for (int round = 0; round < 12; ++round) {
    for (auto& raw : headers) raw->send_text(round < 6 ? request.substr(static_cast<size_t>(round), 1) : "a");
    for (auto& raw : bodies) raw->send_text(" ");
    httplib::Client c("127.0.0.1", live.port());
    c.set_read_timeout(3, 0);
    const auto t0 = std::chrono::steady_clock::now();
    const auto r = c.Get("/health");
    worst = std::max(worst, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    if (r && r->status == 200) ++answered;
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
  EXPECT_EQ(answered, 12);
  EXPECT_LT(worst, 0.25) << "the slowest /health took " << worst << " s";
  // The bodies (declared, up to 1 MiB) are read by the front too: a POST finds a thread at once.
  httplib::Client c("127.0.0.1", live.port());
  c.set_read_timeout(15, 0);
  const auto t0 = std::chrono::steady_clock::now();
  const auto r = c.Post("/check", example("worked-example.json"), "application/json");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200) << r->body;
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 1.0);
  // Each trickled body is refused at its deadline, by the front.
  const std::string reply = bodies.front()->read_all(5);
  EXPECT_EQ(status_of(reply), 408) << reply;
}

// Review of the connection front, defect 1: the 0.5 s linger after a refusal ran on the lane's thread, so a few
// bad requests a second held the 2 threads of requests without a body and /health waited behind them.
TEST(ServiceReliability, RefusalsLingerOnTheFrontNotOnAThread) {
  Live live;
  std::vector<std::unique_ptr<Raw>> bad;
  for (int i = 0; i < 20; ++i) {  // 400 for a request line without a path, the sockets kept open
    bad.push_back(std::make_unique<Raw>(live.port()));
    ASSERT_TRUE(bad.back()->send_text("GET  HTTP/1.1\r\n\r\n"));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  expect_healthy(live, 0.25);  // 20 lingers on 2 threads were 5 s
  const std::string reply = bad.front()->read_all(1);
  EXPECT_EQ(status_of(reply), 400) << reply;
  EXPECT_TRUE(bad.front()->closed());
}

// Defect 2: a lane thread waited for a client that did not read its replies (10 s a reply), so two such clients
// held both threads of requests without a body. Replies the socket does not take go out from the front.
TEST(ServiceReliability, AClientThatDoesNotReadItsRepliesHoldsNoThread) {
  Live live;
  std::vector<std::unique_ptr<Raw>> deaf;
  std::string pipelined;
  for (int i = 0; i < 99; ++i) pipelined += "GET /methods HTTP/1.1\r\nHost: x\r\n\r\n";
  for (int i = 0; i < 3; ++i) {
    deaf.push_back(std::make_unique<Raw>(live.port(), 0));
    deaf.back()->small_receive_buffer();
    ASSERT_TRUE(deaf.back()->connect_now());
    ASSERT_TRUE(deaf.back()->send_text(pipelined));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  expect_healthy(live, 0.25);
}

// Defect 3: a chunked body trickled inside its chunk-size line was read byte by byte with no deadline (and a stop
// waited for it). Every read of a lane now stops at the body's deadline: 408.
TEST(ServiceReliability, AChunkedBodyTrickledInsideItsSizeLineMeetsItsDeadline) {
  service::ServeOptions opt;
  opt.request_timeout_s = 1;
  Live live(opt);
  expect_trickled_body_refused(live.port(), "Transfer-Encoding: chunked", "0", 250, 4.0);
}

// Defect 4: requests queued for a thread had no bound (and could not be shed). Beyond connection_queue: 503.
TEST(ServiceReliability, BeyondTheConnectionQueueARequestIs503AtOnce) {
  service::ServeOptions opt;
  opt.workers = 1;
  opt.queue = 0;
  opt.connection_threads = 3;  // workers + queue + 2
  opt.connection_queue = 2;
  opt.request_timeout_s = 3;
  Live live(opt);
  std::vector<std::unique_ptr<Raw>> held;
  for (int i = 0; i < 5; ++i) {  // 3 threads reading trickled chunked bodies, 2 queued behind them
    held.push_back(std::make_unique<Raw>(live.port()));
    ASSERT_TRUE(held.back()->send_text("POST /check HTTP/1.1\r\nHost: x\r\nTransfer-Encoding: chunked\r\n\r\n"));
    std::this_thread::sleep_for(std::chrono::milliseconds(50));  // each taken by a thread, or queued, in turn
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  for (auto& h : held) EXPECT_EQ(h->read_all(0.01), "") << "a held request was answered";
  Raw one_more(live.port());
  const std::string day = example("worked-example.json");
  const auto t0 = std::chrono::steady_clock::now();
  ASSERT_TRUE(one_more.send_text("POST /check HTTP/1.1\r\nHost: x\r\nContent-Length: " + std::to_string(day.size()) +
                                 "\r\n\r\n" + day));
  const std::string reply = one_more.read_all(1);
  EXPECT_EQ(status_of(reply), 503) << reply;
  EXPECT_NE(head_of(reply).find("Retry-After: 1"), std::string::npos) << head_of(reply);
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 1.5);
  expect_healthy(live);
}

// A body over the front's 1 MiB (or chunked) is read on the lane's thread, as before the front.
TEST(ServiceReliability, BodiesTheFrontDoesNotReadAreReadByTheLane) {
  Live live;
  const std::string day = example("worked-example.json") + std::string(3 << 20, ' ');
  auto c = live.client();
  const auto big = c.Post("/check", day, "application/json");
  ASSERT_TRUE(big);
  EXPECT_EQ(big->status, 200) << big->body.substr(0, 300);
  Raw raw(live.port());
  const std::string small = example("worked-example.json");
  std::ostringstream chunked;
  chunked << std::hex << small.size() << "\r\n" << small << "\r\n0\r\n\r\n";
  ASSERT_TRUE(raw.send_text("POST /check HTTP/1.1\r\nHost: x\r\nTransfer-Encoding: chunked\r\n\r\n" + chunked.str()));
  EXPECT_EQ(status_of(raw.read_all(1)), 200);
}

// A request sent before the last reply was read (pipelining) is kept by the front and answered in turn.
TEST(ServiceReliability, PipelinedRequestsAreAnsweredInTurn) {
  Live live;
  const std::string day = example("worked-example.json");
  Raw raw(live.port());
  ASSERT_TRUE(raw.send_text(
      "GET /health HTTP/1.1\r\nHost: x\r\n\r\nPOST /check HTTP/1.1\r\nHost: x\r\nContent-Length: " +
      std::to_string(day.size()) + "\r\n\r\n" + day + "GET /methods HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n"));
  const std::string replies = raw.read_all(5);
  std::vector<size_t> at;
  for (size_t p = replies.find("HTTP/1.1 "); p != std::string::npos; p = replies.find("HTTP/1.1 ", p + 1))
    at.push_back(p);
  ASSERT_EQ(at.size(), 3u) << replies.substr(0, 600);
  for (const size_t p : at) EXPECT_EQ(replies.substr(p, 12), "HTTP/1.1 200") << replies.substr(p, 200);
  EXPECT_NE(replies.find("\"methods\""), std::string::npos);
  EXPECT_TRUE(raw.closed());
}

TEST(ServiceReliability, HeadersLongerThanTheLimitAre431) {
  service::ServeOptions opt;
  opt.max_header_bytes = 1024;
  Live live(opt);
  Raw raw(live.port());
  ASSERT_TRUE(raw.send_text("GET /health HTTP/1.1\r\nX-Long: " + std::string(2000, 'a')));
  const std::string reply = raw.read_all(3);
  EXPECT_EQ(status_of(reply), 431) << reply;
  EXPECT_NE(message_of(reply).find("longer than 1024 bytes"), std::string::npos) << reply;
  EXPECT_TRUE(raw.closed());
  // Headers of 1000 bytes are read.
  Raw fits(live.port());
  ASSERT_TRUE(fits.send_text("GET /health HTTP/1.1\r\nX-Long: " + std::string(950, 'a') + "\r\n\r\n"));
  EXPECT_EQ(status_of(fits.read_all(0.5)), 200);
}

// Over max_connections the front sheds the connection whose headers have been arriving longest, not the new one.
TEST(ServiceReliability, OverTheConnectionLimitTheOldestWaitingIsShed) {
  service::ServeOptions opt;
  opt.max_connections = 16;
  Live live(opt);
  std::vector<std::unique_ptr<Raw>> slow;
  for (int i = 0; i < 16; ++i) {
    slow.push_back(std::make_unique<Raw>(live.port()));
    ASSERT_TRUE(slow.back()->send_text("GET /health HTTP/1.1\r\n"));
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  Raw fresh(live.port());
  ASSERT_TRUE(fresh.send_text("GET /health HTTP/1.1\r\nHost: x\r\n\r\n"));
  EXPECT_EQ(status_of(fresh.read_all(0.5)), 200);
  slow.front()->read_all(0.3);
  EXPECT_TRUE(slow.front()->closed()) << "the oldest waiting connection was kept";
  // The second oldest is still waiting and answered once its headers end.
  ASSERT_TRUE(slow[1]->send_text("Host: x\r\n\r\n"));
  EXPECT_EQ(status_of(slow[1]->read_all(0.5)), 200);
}

// A connection that sends nothing is closed after 1 s; one whose headers have begun waits for its deadline.
TEST(ServiceReliability, ASilentConnectionIsClosedAfterASecond) {
  Live live;
  Raw silent(live.port()), begun(live.port());
  ASSERT_TRUE(begun.send_text("GET /health HTTP/1.1\r\n"));
  const auto t0 = std::chrono::steady_clock::now();
  silent.read_all(3);
  EXPECT_TRUE(silent.closed());
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_GT(s, 0.8);
  EXPECT_LT(s, 1.6);
  ASSERT_TRUE(begun.send_text("Host: x\r\n\r\n"));
  EXPECT_EQ(status_of(begun.read_all(0.5)), 200);
}

// Item 1: a body had a flat 10 s after its headers however steadily it came (150 kB at 12 kB/s: 408). It has
// request_timeout_s plus 1 s per 64 KiB received.
TEST(ServiceReliability, ALargeBodySentSteadilyIsReadWhole) {
  service::ServeOptions opt;
  opt.request_timeout_s = 1;
  Live live(opt);
  const std::string day = example("worked-example.json") + std::string(150000, ' ');
  Raw raw(live.port());
  ASSERT_TRUE(raw.send_text("POST /check HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\nContent-Length: " +
                            std::to_string(day.size()) + "\r\n\r\n"));
  const auto t0 = std::chrono::steady_clock::now();
  for (size_t at = 0; at < day.size(); at += 10000) {  // 100 kB/s: 1.5 s in all, beyond the flat 1 s
    ASSERT_TRUE(raw.send_text(day.substr(at, 10000)));
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  const std::string reply = raw.read_all(5);
  EXPECT_GT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 1.2);
  EXPECT_EQ(status_of(reply), 200) << reply.substr(0, 400);
  // A trickle still gets 408 (ServiceReliability.ClientsThatTrickleCannotExtendTheirDeadline): 1 s per 64 KiB.
}

// Item 4: while stopping, every connection between requests was shut each 0.1 s, also one whose request was
// still arriving or being parsed: it got EOF, not a reply. Only connections idle after a reply are.
TEST(ServiceReliability, AStopAnswersARequestWhoseHeadersAreStillArriving) {
  Live live;
  Raw raw(live.port());
  ASSERT_TRUE(raw.send_text("GET /health HTTP/1.1\r\nHo"));
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  live.server().stop();
  std::this_thread::sleep_for(std::chrono::milliseconds(500));  // five of the watcher's rounds while stopping
  ASSERT_TRUE(raw.send_text("st: x\r\n\r\n")) << "closed during the stop";
  const std::string reply = raw.read_all(2);
  EXPECT_EQ(status_of(reply), 200) << reply;
}

// A stop gives a request still arriving 2 s more, not its whole deadline (a trickler held a stop 10 s): its
// headers, else the connection is closed; its body, else 503.
TEST(ServiceReliability, AStopGivesARequestStillArrivingTwoSecondsMore) {
  auto live = std::make_unique<Live>();
  Raw headers(live->port()), body(live->port());
  ASSERT_TRUE(headers.send_text("GET /health HTTP/1.1\r\n"));
  ASSERT_TRUE(body.send_text("POST /check HTTP/1.1\r\nHost: x\r\nContent-Length: 100\r\n\r\n{"));
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  const auto t0 = std::chrono::steady_clock::now();
  live.reset();  // stop, and wait until every connection is answered or closed
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_GT(s, 1.5);
  EXPECT_LT(s, 4.0);
  const std::string reply = body.read_all(0.5);
  EXPECT_EQ(status_of(reply), 503) << reply;
  EXPECT_NE(message_of(reply).find("shutting down"), std::string::npos) << reply;
  headers.read_all(0.5);
  EXPECT_TRUE(headers.closed());
}

// Item 5: the refusals that close the connection said Keep-Alive.
TEST(ServiceReliability, RefusalsThatCloseTheConnectionSayConnectionClose) {
  service::ServeOptions opt;
  opt.max_body_bytes = 64 << 10;
  opt.read_timeout_s = 1;
  Live live(opt);
  const std::string body = "{\"instance\": 1}";
  const std::string length = "Content-Length: " + std::to_string(body.size()) + "\r\n";
  const std::vector<std::pair<int, std::string>> cases = {
      {405, "PUT /check HTTP/1.1\r\nHost: x\r\n" + length + "\r\n" + body},
      {413, "POST /check HTTP/1.1\r\nHost: x\r\nContent-Length: 1000000\r\n\r\n" + body},
      {415,
       "POST /check HTTP/1.1\r\nHost: x\r\nContent-Type: multipart/form-data; boundary=b\r\n" + length + "\r\n" + body},
      {404, "POST /nowhere HTTP/1.1\r\nHost: x\r\n" + length + "\r\n" + body},
      {408, "POST /check HTTP/1.1\r\nHost: x\r\nContent-Length: 100\r\n\r\n" + body},  // stops arriving
  };
  for (const auto& [status, request] : cases) {
    Raw raw(live.port());
    ASSERT_TRUE(raw.send_text(request));
    const std::string reply = raw.read_all(4);
    EXPECT_EQ(status_of(reply), status) << reply;
    EXPECT_NE(head_of(reply).find("Connection: close"), std::string::npos) << head_of(reply);
    EXPECT_EQ(head_of(reply).find("Keep-Alive"), std::string::npos) << head_of(reply);
    EXPECT_TRUE(raw.closed()) << status;
  }
  // A request answered in full keeps its connection.
  Raw raw(live.port());
  ASSERT_TRUE(raw.send_text("GET /health HTTP/1.1\r\nHost: x\r\n\r\n"));
  EXPECT_EQ(head_of(raw.read_all(0.5)).find("Connection: close"), std::string::npos);
}

// Item 6: an IPv6 link-local connection: httplib writes its address with the scope (fe80::1%eth0), the
// server's own lookup did not, so it was never found: its solve was cut as "overdue" by the watcher.
TEST(ServiceReliability, ALinkLocalConnectionIsFoundByItsAddress) {
  std::ifstream in("/proc/net/if_inet6");
  std::string hex, index, prefix, scope, flags, name, address;
  while (in >> hex >> index >> prefix >> scope >> flags >> name)
    if (scope == "20" && hex.size() == 32) {
      for (size_t i = 0; i < 32; i += 4) address += (i ? ":" : "") + hex.substr(i, 4);
      break;
    }
  if (address.empty()) GTEST_SKIP() << "no IPv6 link-local address here";
  service::ServeOptions opt;
  opt.host = address + "%" + name;
  opt.request_timeout_s = 0.5;
  std::unique_ptr<Live> live;
  try {
    live = std::make_unique<Live>(opt);
  } catch (const InputError& e) {
    GTEST_SKIP() << "cannot listen on " << opt.host << ": " << e.what();
  }
  const int fd = socket(AF_INET6, SOCK_STREAM, 0);
  sockaddr_in6 addr{};
  addr.sin6_family = AF_INET6;
  addr.sin6_port = htons(static_cast<uint16_t>(live->port()));
  inet_pton(AF_INET6, address.c_str(), &addr.sin6_addr);
  addr.sin6_scope_id = if_nametoindex(name.c_str());
  ASSERT_EQ(connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr), 0) << std::strerror(errno);
  const std::string body = slow_solve(1.5).dump();  // longer than the header deadline
  const std::string request =
      "POST /solve HTTP/1.1\r\nHost: x\r\nContent-Length: " + std::to_string(body.size()) + "\r\n\r\n" + body;
  ASSERT_EQ(send(fd, request.data(), request.size(), MSG_NOSIGNAL), static_cast<ssize_t>(request.size()));
  timeval wait{0, 200000};
  setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &wait, sizeof wait);
  std::string reply;
  char chunk[4096];
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (std::chrono::steady_clock::now() < until && reply.find("\n}\n") == std::string::npos) {
    const ssize_t n = recv(fd, chunk, sizeof chunk, 0);
    if (n == 0) break;
    if (n > 0) reply.append(chunk, static_cast<size_t>(n));
  }
  close(fd);
  EXPECT_EQ(status_of(reply), 200) << "the solve's connection was cut: " << reply.substr(0, 300);
}

// Item 7: a client that closed its end before the declared Content-Length had arrived was told "broken chunked
// or gzip encoding".
TEST(ServiceReliability, ABodyCutShortIsSaidToBeCutShort) {
  Live live;
  {
    Raw raw(live.port());
    ASSERT_TRUE(raw.send_text("POST /check HTTP/1.1\r\nHost: x\r\nContent-Length: 100\r\n\r\n{\"a\""));
    raw.shutdown_write();  // (httplib writes nothing to a connection its client has closed: the log says why)
    raw.read_all(1);
  }
  for (int i = 0; i < 100 && live.log().empty(); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  ASSERT_EQ(live.log().size(), 1u);
  const json line = json::parse(live.log()[0]);
  EXPECT_EQ(line["status"], 400) << line.dump();
  EXPECT_NE(line.value("error", "").find("cut short: 4 of the 100 bytes declared by Content-Length"), std::string::npos)
      << line.dump();
  EXPECT_EQ(line.value("error", "").find("chunked"), std::string::npos) << line.dump();
  expect_healthy(live);
}

// The socketless path that the fuzz target drives (fuzz/fuzz_request.cpp): bytes in, the replies a connection
// would get out, through the same hooks, limits and endpoints as a socket's.
TEST(ServiceBytes, HandleBytesAnswersAsAConnectionWould) {
  service::ServeOptions opt;
  opt.max_body_bytes = 64 << 10;
  std::vector<std::string> log;
  opt.log = [&log](const std::string& line) { log.push_back(line); };
  service::Server server(opt);  // never bound: no socket at all
  const auto body = [](const std::string& reply) { return reply.substr(reply.find("\r\n\r\n") + 4); };
  // Two requests on one connection, answered in order.
  auto r = server.handle_bytes("GET /health HTTP/1.1\r\nHost: x\r\n\r\nGET /nowhere HTTP/1.1\r\nHost: x\r\n\r\n");
  ASSERT_EQ(r.size(), 2u);
  EXPECT_EQ(status_of(r[0]), 200) << r[0];
  EXPECT_EQ(json::parse(body(r[0]))["status"], "ok");
  EXPECT_EQ(status_of(r[1]), 404) << r[1];
  // A day checked: the endpoint's own reply.
  const std::string day = example("worked-example.json");
  r = server.handle_bytes("POST /check HTTP/1.1\r\nHost: x\r\nContent-Length: " + std::to_string(day.size()) +
                          "\r\n\r\n" + day);
  ASSERT_EQ(r.size(), 1u);
  EXPECT_EQ(status_of(r[0]), 200) << r[0];
  EXPECT_TRUE(json::parse(body(r[0]))["valid"].get<bool>()) << r[0];
  // A body cut short by the end of the bytes.
  r = server.handle_bytes("POST /check HTTP/1.1\r\nHost: x\r\nContent-Length: 100\r\n\r\n{\"a\"");
  ASSERT_EQ(r.size(), 1u);
  EXPECT_EQ(status_of(r[0]), 400) << r[0];
  EXPECT_NE(message_of(r[0]).find("cut short: 4 of the 100 bytes"), std::string::npos) << r[0];
  // A chunked body over the limit as decoded: 413, and the connection closes after the reply, so the request
  // after it is not read.
  std::string chunked = "POST /solve HTTP/1.1\r\nHost: x\r\nTransfer-Encoding: chunked\r\n\r\n";
  for (int i = 0; i < 20; ++i) chunked += "1000\r\n" + std::string(4096, ' ') + "\r\n";  // 80 KiB
  chunked += "0\r\n\r\nGET /health HTTP/1.1\r\nHost: x\r\n\r\n";
  r = server.handle_bytes(chunked);
  ASSERT_EQ(r.size(), 1u);
  EXPECT_EQ(status_of(r[0]), 413) << r[0];
  EXPECT_NE(r[0].find("Connection: close"), std::string::npos) << r[0];
  // A method and a path that are not UTF-8: JSON replies, and every access-log line is JSON. (httplib answers a
  // bad request line 400 and reads the next line as the next request, as on a socket: a reply per line.)
  for (const std::string& line : {std::string("G\xffT / HTTP/1.1"), std::string("GET /\xff HTTP/1.1")}) {
    r = server.handle_bytes(line + "\r\nHost: x\r\n\r\n");
    ASSERT_FALSE(r.empty()) << line;
    for (const std::string& reply : r) {
      EXPECT_GE(status_of(reply), 400) << reply;
      EXPECT_TRUE(json::accept(body(reply))) << reply;
    }
  }
  EXPECT_GE(log.size(), 6u);
  for (const std::string& line : log) EXPECT_TRUE(json::accept(line)) << line;
  // No bytes at all: no reply.
  EXPECT_TRUE(server.handle_bytes("").empty());
}

}  // namespace
}  // namespace nctd
