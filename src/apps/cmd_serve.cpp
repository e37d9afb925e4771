// nctd serve: the HTTP JSON service (service/server.h) until SIGINT/SIGTERM,
// which stops the solves under way with their best plans and answers every
// accepted request before exiting.
#include <fmt/core.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <mutex>
#include <thread>

#include "apps/commands.h"
#include "apps/stop_signals.h"
#include "core/errors.h"
#include "io/files.h"
#include "service/server.h"

namespace nctd::cli {

Action add_serve_command(CLI::App& app) {
  struct Args {
    service::ServeOptions options;
    std::string token_file, log_file;
    double max_body_mb = 8;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand(
      "serve",
      "Serve nctd over HTTP with JSON (docs/SERVICE.md): POST /check (a day), /solve, /evaluate, /replan,\n"
      "/report; GET /health, /methods. Bodies and replies are the SPEC §7 documents; errors are JSON with the\n"
      "CLI's messages (400 not JSON, 422 a rule broken, 401 no token, 413 too large, 503 busy, with\n"
      "Retry-After). At most --workers POST requests run at once and --queue wait; every solve's time limit is\n"
      "capped at --max-time-limit; a solve whose client hangs up is stopped. SIGINT/SIGTERM stops the solves\n"
      "under way (each answers with its best plan, status interrupted) and exits once every accepted request\n"
      "is answered. One JSON line per request goes to the access log (--log, '-' for stderr).");
  cmd->add_option("--host", args->options.host, "address to listen on")->capture_default_str();
  cmd->add_option("--port", args->options.port, "port (0: any free one, printed)")
      ->capture_default_str()
      ->check(CLI::Range(0, 65535));
  cmd->add_option("--workers", args->options.workers, "POST requests handled at once")
      ->capture_default_str()
      ->check(CLI::Range(1, 256));
  cmd->add_option("--queue", args->options.queue, "POST requests that may wait for a worker (more: 503)")
      ->capture_default_str()
      ->check(CLI::Range(0, 4096));
  cmd->add_option("--max-body-mb", args->max_body_mb, "largest request body in MB (more: 413)")
      ->capture_default_str()
      ->check(CLI::Range(0.001, 1024.0));
  cmd->add_option("--max-time-limit", args->options.limits.max_time_limit_s,
                  "seconds: every solve's time limit is capped here (and set to it when a request gives none)")
      ->capture_default_str()
      ->check(CLI::Range(0.01, 86400.0));
  cmd->add_option("--token-file", args->token_file,
                  "require 'Authorization: Bearer <token>' with the token in this file (GET /health stays open)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--log", args->log_file, "access log file, one JSON line per request ('-': stderr)");
  return [args] {
    service::ServeOptions opt = args->options;
    opt.max_body_bytes = static_cast<size_t>(args->max_body_mb * 1024 * 1024);
    if (!args->token_file.empty()) {
      std::string token = io::read_text_file(args->token_file);
      while (!token.empty() && (token.back() == '\n' || token.back() == '\r' || token.back() == ' ')) token.pop_back();
      if (token.empty()) throw InputError("--token-file", args->token_file + " holds no token");
      opt.token = token;
    }
    auto log_mutex = std::make_shared<std::mutex>();
    std::shared_ptr<std::FILE> log_file;
    if (args->log_file == "-") {
      opt.log = [log_mutex](const std::string& line) {
        std::lock_guard<std::mutex> lock(*log_mutex);
        std::fprintf(stderr, "%s\n", line.c_str());
      };
    } else if (!args->log_file.empty()) {
      std::FILE* f = std::fopen(args->log_file.c_str(), "a");
      if (!f) throw InputError("--log", "cannot open " + args->log_file + " for appending");
      log_file.reset(f, std::fclose);
      opt.log = [log_mutex, log_file](const std::string& line) {
        std::lock_guard<std::mutex> lock(*log_mutex);
        std::fprintf(log_file.get(), "%s\n", line.c_str());
        std::fflush(log_file.get());
      };
    }
    StopSignals signals;  // before any thread starts, so that every thread inherits the mask
    service::Server server(opt);
    const int port = server.bind();
    fmt::print("nctd serve: listening on http://{}:{} ({} workers, queue {}{})\n", opt.host, port, opt.workers,
               opt.queue, opt.token.empty() ? "" : ", bearer token required");
    std::fflush(stdout);
    std::atomic<bool> done{false};
    std::thread stopper([&server, &done] {
      while (!interrupt_flag()->load() && !done.load()) std::this_thread::sleep_for(std::chrono::milliseconds(50));
      // Again until run() returns: httplib's stop() does nothing before its listen loop has started.
      while (!done.load()) {
        server.stop();
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
      }
    });
    server.run();
    done.store(true);
    stopper.join();
    fmt::print("nctd serve: stopped; every accepted request was answered\n");
    return int(kExitOk);
  };
}

}  // namespace nctd::cli
