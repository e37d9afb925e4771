#include "service/jobs.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <thread>
#include <vector>

#include "core/timestamp.h"
#include "io/json_fields.h"
#include "io/json_text.h"

namespace nctd::service {

using nlohmann::json;
using Clock = std::chrono::steady_clock;

struct Jobs::Job {
  std::string id;
  PreparedSolve prepared;
  JobSlot slot;
  std::atomic<bool> stop{false};  // the solve's interrupt: DELETE or the server's stop
  std::thread thread;

  std::mutex m;  // the fields below
  std::string status = "queued";
  bool cancel_requested = false;
  std::string created = utc_now();
  Clock::time_point started{}, finished{};
  ProgressEvent last;
  bool has_progress = false;
  json result, error;
};

namespace {
double seconds_between(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}
bool is_finished(const std::string& status) { return status == "done" || status == "failed" || status == "cancelled"; }
}  // namespace

Jobs::Jobs(JobOptions options, std::function<void()> wake)
    : opt_(options), wake_(std::move(wake)), random_(std::random_device{}()) {}

Jobs::~Jobs() {
  stop_all();
  join_all();
}

std::string Jobs::submit(PreparedSolve prepared, JobSlot slot) {
  auto job = std::make_shared<Job>();
  job->prepared = std::move(prepared);
  job->slot = std::move(slot);
  const double interval = opt_.progress_interval_s;
  // The thread is made under the lock, so that prune() never sees its std::thread being assigned.
  std::lock_guard<std::mutex> lock(mutex_);
  prune();
  do {
    char id[17];
    std::snprintf(id, sizeof id, "%016llx", static_cast<unsigned long long>(random_()));
    job->id = id;
  } while (jobs_.count(job->id));
  jobs_[job->id] = job;
  job->thread = std::thread([job, interval] {
    Job& j = *job;
    if (!j.slot.wait(j.stop)) {  // cancelled (or the server stopped) while it waited for a worker
      std::lock_guard<std::mutex> lock(j.m);
      j.status = "cancelled";
      j.finished = Clock::now();
      return;
    }
    {
      std::lock_guard<std::mutex> lock(j.m);
      j.status = "running";
      j.started = Clock::now();
    }
    json result, error;
    try {
      result = run_solve(
          j.prepared, &j.stop,
          [&j](const ProgressEvent& e) {
            std::lock_guard<std::mutex> lock(j.m);
            j.last = e;
            j.has_progress = true;
          },
          interval);
    } catch (...) {
      error = json::parse(current_error_reply().body)["error"];
    }
    j.slot.leave();
    std::lock_guard<std::mutex> lock(j.m);
    j.finished = Clock::now();
    j.result = std::move(result);
    j.error = std::move(error);
    j.status = j.cancel_requested ? "cancelled" : j.error.is_null() ? "done" : "failed";
  });
  return job->id;
}

json Jobs::view_of(Job& job) {
  std::lock_guard<std::mutex> lock(job.m);
  const auto now = Clock::now();
  const double seconds = job.started == Clock::time_point{}    ? 0.0
                         : job.finished == Clock::time_point{} ? seconds_between(job.started, now)
                                                               : seconds_between(job.started, job.finished);
  json progress = {
      {"seconds", std::round(seconds * 1000) / 1000},
      {"iterations", job.has_progress ? job.last.iteration : 0},
      {"objective",
       job.has_progress && std::isfinite(job.last.objective) ? io::number_value(job.last.objective) : json(nullptr)},
      {"unassigned", job.has_progress ? job.last.unassigned : 0}};
  if (job.has_progress && std::isfinite(job.last.bound)) progress["bound"] = io::number_value(job.last.bound);
  json j = {{"id", job.id},
            {"status", job.status},
            {"method", job.prepared.request.method},
            {"instance", job.prepared.instance},
            {"users", job.prepared.users},
            {"created", job.created},
            {"cancel_requested", job.cancel_requested},
            {"progress", std::move(progress)}};
  if (!job.result.is_null()) j["result"] = job.result;
  if (!job.error.is_null()) j["error"] = job.error;
  return j;
}

std::optional<json> Jobs::view(const std::string& id) {
  std::shared_ptr<Job> job;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    prune();
    const auto it = jobs_.find(id);
    if (it == jobs_.end()) return std::nullopt;
    job = it->second;
  }
  return view_of(*job);
}

std::optional<std::pair<int, json>> Jobs::cancel(const std::string& id) {
  std::shared_ptr<Job> job;
  bool forget = false;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    prune();
    const auto it = jobs_.find(id);
    if (it == jobs_.end()) return std::nullopt;
    job = it->second;
    std::lock_guard<std::mutex> job_lock(job->m);
    if (is_finished(job->status)) {
      forget = true;
      jobs_.erase(it);
    } else {
      job->cancel_requested = true;
      job->stop.store(true);
    }
  }
  if (forget) {
    if (job->thread.joinable()) job->thread.join();
    return std::make_pair(200, view_of(*job));
  }
  if (wake_) wake_();
  // A queued job gives up its place at once; wait a moment for its thread to say so.
  for (int i = 0; i < 50; ++i) {
    {
      std::lock_guard<std::mutex> lock(job->m);
      if (job->status != "queued") break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  json body = view_of(*job);
  return std::make_pair(is_finished(body["status"].get<std::string>()) ? 200 : 202, std::move(body));
}

void Jobs::prune() {
  const auto now = Clock::now();
  std::vector<std::pair<Clock::time_point, std::string>> finished;
  for (auto it = jobs_.begin(); it != jobs_.end();) {
    Job& job = *it->second;
    std::unique_lock<std::mutex> lock(job.m);
    if (!is_finished(job.status)) {
      ++it;
      continue;
    }
    if (seconds_between(job.finished, now) > opt_.kept_s) {
      lock.unlock();
      if (job.thread.joinable()) job.thread.join();  // it has finished: returns at once
      it = jobs_.erase(it);
      continue;
    }
    finished.emplace_back(job.finished, it->first);
    ++it;
  }
  if (finished.size() <= opt_.kept) return;
  std::sort(finished.begin(), finished.end());
  for (size_t i = 0; i + opt_.kept < finished.size(); ++i) {
    const auto it = jobs_.find(finished[i].second);
    if (it->second->thread.joinable()) it->second->thread.join();
    jobs_.erase(it);
  }
}

void Jobs::stop_all() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    for (auto& [id, job] : jobs_) job->stop.store(true);
  }
  if (wake_) wake_();
}

void Jobs::join_all() {
  std::map<std::string, std::shared_ptr<Job>> all;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    all.swap(jobs_);
  }
  for (auto& [id, job] : all)
    if (job->thread.joinable()) job->thread.join();
}

}  // namespace nctd::service
