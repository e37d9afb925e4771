#pragma once
// The endpoints of `nctd serve` (issue 15) as plain functions, body in and
// reply out, so that they are tested without a socket and the server
// (service/server.h) only adds transport, limits and logging.
//
//   POST /check     a day (nctd-instance/1)      -> the findings of `nctd check`
//   POST /evaluate  {"instance", "solution"[, "weights"]}                 -> the full solution
//   POST /solve     {"instance"[, "method", "options", "weights", "lock", "warm_start"]}
//                   or a bare day                                         -> the full solution
//   POST /replan    {"instance", "plan", "now"[, "cancel", "add", "min_gain", "method", "options"]}
//                   -> {"day": the new day, "plan": its plan with "changes"}
//   POST /report    {"instance", "solution"}                               -> the HTML report
//   POST /import    {"roster", "fleet", "facility"[, "pairs", ...]} (CSV texts) -> the day (service/transfer.h)
//   POST /export    {"instance"[, "plan"], "format"[, "weights", "lossy"]}  -> GeoJSON, CSV, VROOM or VRPLIB
//   GET  /methods   the registry: each method with its options, their types, typed defaults and help, and
//                   for the learned methods the server's models (or why they are unavailable)
// The async jobs (POST /jobs, GET and DELETE /jobs/ID) run prepare_solve and run_solve (service/jobs.h).
//
// Errors are {"error": {"kind", "path", "message", "status"}}: the message
// is the CLI's, the status the error's own (core/errors.h): 400 for text
// that is not JSON, 422 for a document or option that breaks a rule, 500 for
// a fault of nctd.
#include <atomic>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/instance.h"
#include "core/progress.h"
#include "engine/solve.h"

namespace nctd::service {

struct Reply {
  int status = 200;
  std::string body;
  std::string content_type = "application/json";
  // For the access log: the day's name and size when one was read.
  std::string instance;
  int users = -1;
  bool busy = false;  // refused at the gate (503): the server adds Retry-After
};

struct Limits {
  double max_time_limit_s = 30;  // a solve's --time-limit is capped here (and set to it when absent)
  // --models-dir: where the learned methods' models are, by name (service/models_dir.h); "": none, and the
  // learned methods are refused (422) and listed unavailable.
  std::string models_dir;
};

// The server's bound on the POST work: /solve and /replan call enter() once
// their request is read and valid, right before they solve (so a bad request
// never waits for a worker); /check, /evaluate and /report, whose work is
// reading the day, once the body parsed as JSON. leave() after; enter()
// false: busy.
struct Gate {
  std::function<bool()> enter;
  std::function<void()> leave;
};

// POST endpoints by path ("/solve", ...). cancel, when set, stops a running
// solve as an interrupt does (its best plan so far is returned, status
// "interrupted"). Never throws: every error becomes its reply (503 when the
// gate is full).
Reply handle_post(const std::string& path, const std::string& body, const Limits& limits,
                  const std::atomic<bool>* cancel, const Gate& gate = {});

// GET /methods (models_dir: Limits::models_dir).
Reply methods_reply(const std::string& models_dir = "");

// A solve request (POST /solve's body, and POST /jobs') read and checked, ready to run: the day built, the
// method resolved, its options read and capped at limits.max_time_limit_s, the named model resolved.
struct PreparedSolve {
  std::shared_ptr<const Instance> day;
  engine::SolveRequest request;
  std::vector<std::string> notes;  // what the service did to the request (a capped limit, the default method)
  std::string instance;            // the day's name and size, for the access log
  int users = -1;
};
// Throws the error a bad request is answered with (SyntaxError 400, InputError 422).
PreparedSolve prepare_solve(const std::string& body, const Limits& limits);
// Solves it: POST /solve's reply body. cancel as handle_post's; progress gets the engine's events (steady, at
// most one per progress_interval_s).
nlohmann::json run_solve(const PreparedSolve& prepared, const std::atomic<bool>* cancel,
                         const ProgressFn& progress = {}, double progress_interval_s = 1);

// The error reply for the exception being handled (call inside a catch block): its kind and status are the
// error's own (core/errors.h), as handle_post's.
Reply current_error_reply();

// The error reply for a status and message (for the server's own errors: 401, 404, 413, 503).
Reply error_reply(int status, const std::string& kind, const std::string& message, const std::string& path = "");

}  // namespace nctd::service
