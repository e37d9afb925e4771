// nctd serve: the HTTP JSON service (service/server.h) until SIGINT/SIGTERM,
// which stops the solves under way with their best plans and answers every
// accepted request before exiting.
#include <fmt/core.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <mutex>
#include <thread>

#include "apps/commands.h"
#include "apps/stop_signals.h"
#include "core/errors.h"
#include "core/fmt_detail.h"
#include "core/utf8.h"
#include "io/files.h"
#include "service/server.h"

namespace nctd::cli {

namespace {

// Checked here rather than by CLI11's Range, which lets NaN through (`--max-body-mb nan` removed the limit).
void check_finite_range(double value, double lo, double hi, const char* option) {
  if (!(std::isfinite(value) && value >= lo && value <= hi))
    throw InputError(option, "must be a number in [" + detail::fmtnum(lo) + ", " + detail::fmtnum(hi) + "], got " +
                                 detail::fmtnum(value));
}

// The token is the file's first line without surrounding blanks (a second line, a blank first line or a
// trailing tab locked every client out); an empty or non-UTF-8 first line is refused at start.
std::string read_token(const std::string& path) {
  const std::string text = io::read_text_file(path);
  std::string line = text.substr(0, text.find_first_of("\r\n"));
  const char* blanks = " \t\v\f";
  const size_t first = line.find_first_not_of(blanks);
  line = first == std::string::npos ? "" : line.substr(first, line.find_last_not_of(blanks) - first + 1);
  if (line.empty())
    throw InputError("--token-file", path + ": the first line holds no token (the token is the first line, trimmed)");
  if (invalid_utf8_offset(line) || line.find_first_of(std::string("\0", 1)) != std::string::npos)
    throw InputError("--token-file", path + ": the token must be UTF-8 text");
  return line;
}

}  // namespace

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
      "/report, /import (roster and fleet CSV texts -> a day), /export (geojson, csv, vroom, vrplib); async\n"
      "jobs: POST /jobs (a /solve body -> 202 and its id), GET /jobs/ID (status, progress, result), DELETE\n"
      "/jobs/ID (cancel); GET /health, /methods, /openapi.json (the OpenAPI 3.1 document of all of these).\n"
      "Bodies and replies are the SPEC §7 documents; errors are JSON with the CLI's messages (400 not JSON,\n"
      "422 a rule broken, 401 no token, 404 no such path or job, 405 a known path with another method (Allow),\n"
      "413 too large, 503 busy, with Retry-After). At most --workers POST requests and jobs run at once and\n"
      "--queue wait; every solve's time limit is capped at --max-time-limit, every job's at --job-time-limit;\n"
      "a solve whose client hangs up is stopped. The learned methods (model, am, pomo, amdkd) need\n"
      "--models-dir: a request names a model by its directory's name there (\"options\": {\"model\": NAME}).\n"
      "SIGINT/SIGTERM stops the solves and jobs under way (each answers with its best plan, status interrupted)\n"
      "and exits once every accepted request is answered. One JSON line per request goes to the access log\n"
      "(--log, '-' for stderr).");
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
  cmd->add_option("--max-body-mb", args->max_body_mb, "largest request body in MB, decoded (more: 413); [0.001, 1024]")
      ->capture_default_str();
  cmd->add_option("--max-time-limit", args->options.limits.max_time_limit_s,
                  "seconds: every solve's time limit is capped here (and set to it when a request gives none); "
                  "[0.01, 86400]")
      ->capture_default_str();
  cmd->add_option("--job-time-limit", args->options.job_time_limit_s,
                  "seconds: every async job's time limit is capped here (and set to it when a request gives none); "
                  "[0.01, 86400]")
      ->capture_default_str();
  cmd->add_option("--models-dir", args->options.limits.models_dir,
                  "a directory of trained models (one directory each, holding best.pt; e.g. the repository's "
                  "models/): requests name one by its directory's name; without it the learned methods are "
                  "unavailable")
      ->check(CLI::ExistingDirectory);
  cmd->add_option("--request-timeout", args->options.request_timeout_s,
                  "seconds: a request's line and headers must arrive within this of the connection's start or its "
                  "last reply (else it is closed), its body within this of the headers plus 1 s per 64 KiB (else "
                  "408); (0, 3600]")
      ->capture_default_str();
  cmd->add_option("--max-connections", args->options.max_connections,
                  "connections held at once, most of them waiting for their request to arrive (beyond it, the one "
                  "idle longest, else the one arriving longest, is closed); at most the descriptor limit less 64")
      ->capture_default_str()
      ->check(CLI::Range(16, 65536));
  cmd->add_option("--token-file", args->token_file,
                  "require 'Authorization: Bearer <token>' with the token in this file (GET /health stays open)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--log", args->log_file, "access log file, one JSON line per request ('-': stderr)");
  return [args] {
    service::ServeOptions opt = args->options;
    check_finite_range(args->max_body_mb, 0.001, 1024, "--max-body-mb");
    check_finite_range(opt.limits.max_time_limit_s, 0.01, 86400, "--max-time-limit");
    check_finite_range(opt.job_time_limit_s, 0.01, 86400, "--job-time-limit");
    if (!(std::isfinite(opt.request_timeout_s) && opt.request_timeout_s > 0 && opt.request_timeout_s <= 3600))
      throw InputError("--request-timeout",
                       "must be a number of seconds in (0, 3600], got " + detail::fmtnum(opt.request_timeout_s));
    opt.max_body_bytes = static_cast<size_t>(args->max_body_mb * 1024 * 1024);
    if (!args->token_file.empty()) opt.token = read_token(args->token_file);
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
    fmt::print("nctd serve: listening on http://{}:{} ({} workers, queue {}{}{})\n", opt.host, port, opt.workers,
               opt.queue, opt.token.empty() ? "" : ", bearer token required",
               opt.limits.models_dir.empty() ? "" : ", models from " + opt.limits.models_dir);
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
