// Load test of `nctd serve` (issue 15) on loopback: starts the binary, runs
// `clients` threads for `seconds`, each sending in turn N = 20 solves
// (search, --time-limit `solve_s`) and bad requests (malformed JSON, a day
// breaking a rule), and samples the server's resident memory twice a second.
// Prints how it was run, throughput, p50/p99 latency per kind, status counts,
// responses lost (a request without an answer), and the RSS over the run.
//
//   bench_serve_load NCTD_BINARY DAY.json [clients=8] [seconds=60] [solve_s=0.2] [workers=2] [queue=16]
//                    [keep_alive=1]
// (keep_alive 0: a new connection per request; httplib's listen backlog is 5,
// so bursts of connects see the kernel's 1 s SYN retry.)
#include <httplib.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

extern char** environ;

namespace {

using Clock = std::chrono::steady_clock;

long rss_kb(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/status");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("VmRSS:", 0) == 0) return std::stol(line.substr(6));
  return -1;
}

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<size_t>(p * (v.size() - 1) + 0.5))];
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: %s NCTD_BINARY DAY.json [clients] [seconds] [solve_s] [workers] [queue]\n", argv[0]);
    return 2;
  }
  const std::string binary = argv[1];
  std::stringstream day_text;
  day_text << std::ifstream(argv[2]).rdbuf();
  const int clients = argc > 3 ? std::stoi(argv[3]) : 8;
  const double seconds = argc > 4 ? std::stod(argv[4]) : 60;
  const double solve_s = argc > 5 ? std::stod(argv[5]) : 0.2;
  const std::string workers = argc > 6 ? argv[6] : "2";
  const std::string queue = argc > 7 ? argv[7] : "16";
  const bool keep_alive = argc > 8 ? std::stoi(argv[8]) != 0 : true;
  const int port = 31000 + static_cast<int>(getpid() % 3000);

  std::vector<std::string> args = {binary,      "serve", "--port",  std::to_string(port),
                                   "--workers", workers, "--queue", queue};
  std::vector<char*> cargv;
  for (std::string& a : args) cargv.push_back(a.data());
  cargv.push_back(nullptr);
  pid_t pid = 0;
  if (posix_spawn(&pid, binary.c_str(), nullptr, nullptr, cargv.data(), environ) != 0) {
    std::perror("posix_spawn");
    return 1;
  }
  httplib::Client probe("127.0.0.1", port);
  for (int i = 0; i < 200 && !probe.Get("/health"); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(25));

  const nlohmann::json day = nlohmann::json::parse(day_text.str());
  const std::string solve_body = nlohmann::json{{"instance", day}, {"options", {{"time-limit", solve_s}}}}.dump();
  nlohmann::json broken = day;
  broken["users"][0]["task"] = -3;
  const std::string bodies[3] = {solve_body,
                                 "{\"instance\": {\"format\": ", nlohmann::json{{"instance", broken}}.dump()};
  const char* kinds[3] = {"solve", "malformed", "invalid"};

  std::printf(
      "bench_serve_load: %s serve --workers %s --queue %s; %d clients for %.0f s; each client sends in turn "
      "a solve of %s (search, time-limit %.2f s), a malformed body, a day breaking a rule (4:1:1); %s\n",
      binary.c_str(), workers.c_str(), queue.c_str(), clients, seconds, argv[2], solve_s,
      keep_alive ? "keep-alive connections" : "a new connection per request");
  std::mutex mutex;
  std::map<std::string, std::vector<double>> latency_ms;
  std::map<int, long> statuses;
  long lost = 0;
  std::atomic<bool> done{false};
  std::vector<std::pair<double, long>> rss;  // (seconds, kB)
  const auto t0 = Clock::now();
  std::thread sampler([&] {
    while (!done.load()) {
      rss.push_back({std::chrono::duration<double>(Clock::now() - t0).count(), rss_kb(pid)});
      std::this_thread::sleep_for(std::chrono::milliseconds(500));
    }
  });
  std::vector<std::thread> threads;
  for (int c = 0; c < clients; ++c)
    threads.emplace_back([&, c] {
      httplib::Client cli("127.0.0.1", port);
      cli.set_read_timeout(60, 0);
      cli.set_keep_alive(keep_alive);
      cli.set_tcp_nodelay(true);
      const int pattern[6] = {0, 0, 1, 0, 0, 2};
      for (long i = c; Clock::now() - t0 < std::chrono::duration<double>(seconds); ++i) {
        const int k = pattern[i % 6];
        const auto s = Clock::now();
        const auto r = cli.Post("/solve", bodies[k], "application/json");
        const double ms = std::chrono::duration<double, std::milli>(Clock::now() - s).count();
        std::lock_guard<std::mutex> lock(mutex);
        if (!r) {
          ++lost;
          continue;
        }
        ++statuses[r->status];
        if (r->status == 503) continue;  // refused at once: counted, not timed as work
        latency_ms[kinds[k]].push_back(ms);
      }
    });
  for (std::thread& t : threads) t.join();
  const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
  done.store(true);
  sampler.join();
  kill(pid, SIGTERM);
  int wstatus = 0;
  waitpid(pid, &wstatus, 0);

  long answered = 0;
  for (const auto& [status, n] : statuses) answered += n;
  std::printf("answered %ld requests in %.1f s (%.1f/s), lost %ld; server exit %d\n", answered, wall, answered / wall,
              lost, WIFEXITED(wstatus) ? WEXITSTATUS(wstatus) : -1);
  std::printf("status counts:");
  for (const auto& [status, n] : statuses) std::printf(" %d: %ld", status, n);
  std::printf("\n");
  for (const auto& [kind, v] : latency_ms)
    std::printf("%-9s n %6zu  p50 %8.1f ms  p99 %8.1f ms  max %8.1f ms\n", kind.c_str(), v.size(), percentile(v, 0.5),
                percentile(v, 0.99), v.empty() ? 0 : *std::max_element(v.begin(), v.end()));
  long peak = 0;
  for (const auto& [t, kb] : rss) peak = std::max(peak, kb);
  auto at = [&](double frac) {
    return rss.empty() ? -1 : rss[std::min(rss.size() - 1, static_cast<size_t>(frac * (rss.size() - 1)))].second;
  };
  std::printf("server RSS: peak %ld kB; at 10%% / 50%% / 100%% of the run %ld / %ld / %ld kB\n", peak, at(0.1), at(0.5),
              at(1.0));
  return lost == 0 ? 0 : 1;
}
