#pragma once
// The service's async jobs (POST /jobs, GET /jobs/ID, DELETE /jobs/ID; docs/SERVICE.md "Jobs"): a solve
// request checked at once (prepare_solve) and run on a thread of its own once it has a place among the
// server's workers, which jobs share with the synchronous POST requests (the same --workers and --queue).
//
// A job is queued (waiting for a worker), running, then done (its result: POST /solve's reply body), failed
// (its error: the body a POST /solve of it would have got, as {"kind", "path", "message", "status"}) or
// cancelled (by DELETE: a queued job at once; a running one at its solve's next poll, with the plan found
// so far as its result when there is one). Its progress is the engine's progress events: iterations, the
// best objective so far, seconds.
//
// Finished jobs are kept at most JobOptions::kept of them and kept_s seconds after they finish (the oldest
// forgotten first); a DELETE of a finished job forgets it at once. Jobs that have not finished are never
// forgotten; there are at most workers + queue of them, since one more is refused at the gate (503).
#include <atomic>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <random>
#include <string>
#include <utility>

#include "service/handlers.h"

namespace nctd::service {

struct JobOptions {
  size_t kept = 100;                 // finished jobs kept at most
  double kept_s = 3600;              // how long a finished job is kept
  double progress_interval_s = 0.5;  // the engine's progress events, at most one per this
};

// A job's place among the server's workers, already taken when it is submitted.
struct JobSlot {
  // On the job's thread: waits for the job's turn; false when cancel was set first (its place given up).
  std::function<bool(const std::atomic<bool>& cancel)> wait;
  std::function<void()> leave;  // after the job's solve, when wait returned true
};

class Jobs {
 public:
  // wake: called after a job's cancel flag is set, so that a job waiting for its turn sees it.
  Jobs(JobOptions options, std::function<void()> wake);
  ~Jobs();  // cancels every job and waits for their threads
  Jobs(const Jobs&) = delete;
  Jobs& operator=(const Jobs&) = delete;

  // Starts a job; returns its id (16 hex digits).
  std::string submit(PreparedSolve prepared, JobSlot slot);
  // GET /jobs/ID's body; none for an unknown (or forgotten) id.
  std::optional<nlohmann::json> view(const std::string& id);
  // DELETE /jobs/ID: the status (200: cancelled or forgotten now; 202: a running job asked to stop) and the
  // job's body; none for an unknown id.
  std::optional<std::pair<int, nlohmann::json>> cancel(const std::string& id);
  // The server's stop: every job stops as a solve under way does (with its best plan so far, status done).
  void stop_all();
  // Waits for every job's thread (after stop_all).
  void join_all();

 private:
  struct Job;
  void prune();  // under mutex_
  nlohmann::json view_of(Job& job);

  JobOptions opt_;
  std::function<void()> wake_;
  std::mutex mutex_;
  std::map<std::string, std::shared_ptr<Job>> jobs_;
  std::mt19937_64 random_;
};

}  // namespace nctd::service
