#include "service/handlers.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <variant>

#include "core/clock.h"
#include "core/diagnose.h"
#include "core/errors.h"
#include "core/evaluator.h"
#include "engine/plan_json.h"
#include "engine/registry.h"
#include "engine/replan.h"
#include "engine/solve.h"
#include "io/build_instance.h"
#include "io/instance_json.h"
#include "io/json_fields.h"
#include "io/json_text.h"
#include "io/solution_json.h"
#include "io/weights_json.h"
#include "report/html.h"
#include "service/models_dir.h"
#include "service/request_parts.h"
#include "service/transfer.h"

namespace nctd::service {

using detail::Envelope;
using detail::json_reply;
using detail::read_day;
using detail::read_plan;
using detail::read_weights;
using nlohmann::json;

namespace {

// Thrown when the gate is full; handle_post answers 503.
struct Busy {};

// Holds a place at the gate for one solve.
class Pass {
 public:
  explicit Pass(const Gate& gate) : gate_(gate) {
    if (gate_.enter && !gate_.enter()) throw Busy{};
  }
  ~Pass() {
    if (gate_.leave) gate_.leave();
  }
  Pass(const Pass&) = delete;
  Pass& operator=(const Pass&) = delete;

 private:
  const Gate& gate_;
};

// "options": {"time-limit": 2, "seed": 1, "allow-unassigned": true}: each value read as the CLI reads its text.
engine::SolveRequest read_method(const Envelope& env, const Limits& limits, const Instance& day,
                                 std::vector<std::string>& notes) {
  engine::SolveRequest req;
  std::optional<std::string> model_name;
  if (const json* m = env.find("method")) {
    req.method = io::read_string(*m, "method");
    engine::find_method(req.method);  // an unknown method before its options
  }
  if (const json* opts = env.find("options")) {
    if (!opts->is_object()) throw InputError("options", "expected an object of option values");
    for (const auto& [name, value] : opts->items()) {
      const engine::OptionSpec* spec = engine::find_option(name);
      const std::string path = "options." + name;
      if (!spec) throw InputError(path, "unknown option");
      if (name == "model") {  // a model's name, resolved once the method is known (below)
        model_name = io::read_string(value, path);
        continue;
      }
      if (spec->type == engine::OptionType::Path)
        throw InputError(path, "names a file on the server, which the service does not read or write");
      if (spec->type == engine::OptionType::Flag) {
        if (io::read_bool(value, path)) req.options.set(name, true);
        continue;
      }
      const std::string text = value.is_string() ? value.get<std::string>() : value.dump();
      try {
        req.options.set(name, engine::parse_option(*spec, text));
      } catch (const InputError& e) {
        throw InputError(path, std::string(e.what()).substr(e.path().size() + 2));
      }
    }
  }
  if (env.find("weights")) req.weights = read_weights(env, day);
  std::string why;
  req.method = engine::resolved_method(day, req, &why);  // none named: the default, as the CLI's
  if (!why.empty()) notes.push_back(why);
  // The learned methods' model: a name in the server's models directory, never a path (service/models_dir.h).
  const engine::MethodInfo& method = engine::find_method(req.method);
  if (method.reads("model")) {
    if (limits.models_dir.empty()) throw InputError("method", no_models_dir_reason(req.method));
    if (!model_name) {
      std::string names;
      for (const std::string& n : models_for(limits.models_dir, req.method)) names += (names.empty() ? "" : ", ") + n;
      throw InputError("options.model", "--method " + req.method + " needs a model: name one of the server's (" +
                                            (names.empty() ? "none for this method" : names) + ")");
    }
    req.options.set("model", resolve_model(limits.models_dir, *model_name, req.method));
  } else if (model_name) {
    throw InputError("options.model", "--method " + req.method + " reads no model");
  }
  // The service's cap: no request runs longer than max_time_limit_s, nor without a limit. A method that reads
  // no time limit (insertion) runs to its end, which is quick.
  if (engine::find_method(req.method).reads("time-limit")) {
    const double asked = engine::effective_time_limit(req.method, req.options);
    if (!(asked <= limits.max_time_limit_s)) {
      req.options.set("time-limit", limits.max_time_limit_s);
      notes.push_back(
          (std::isfinite(asked) ? "time limit capped at the service's " : "time limit set to the service's ") +
          io::number_value(limits.max_time_limit_s).dump() + " s");
    }
  }
  return req;
}

json notes_json(const std::vector<std::string>& notes) {
  json a = json::array();
  for (const std::string& n : notes) a.push_back(n);
  return a;
}

Reply do_check(const json& body, Reply log) {
  const Instance day = read_day(body, "", log);
  const VehicleBound bound = vehicle_lower_bound(day);
  json findings = json::array();
  for (const Diagnosis& d : diagnose(day))
    findings.push_back(
        {{"kind", d.kind}, {"user", d.user > 0 ? json(day.user_id(d.user)) : json(nullptr)}, {"message", d.message}});
  Reply r = json_reply({{"valid", true},
                        {"instance", day.name()},
                        {"users", day.num_users()},
                        {"vehicles", day.num_vehicles()},
                        {"direction", day.is_dropoff() ? "dropoff" : "pickup"},
                        {"vehicles_needed", {{"at_least", bound.vehicles}, {"reason", bound.reason}}},
                        {"findings", std::move(findings)}});
  r.instance = log.instance;
  r.users = log.users;
  return r;
}

Reply do_evaluate(const json& body, Reply log) {
  const Envelope env(body, {"instance", "solution", "weights"});
  const Instance day = read_day(env.require("instance"), "instance", log);
  const Solution plan = read_plan(env.require("solution"), day, "solution");
  Reply r = json_reply(io::solution_to_json(day, plan, evaluate(day, plan, Objective(read_weights(env, day)))));
  r.instance = log.instance;
  r.users = log.users;
  return r;
}

Reply do_replan(const json& body, const Limits& limits, const std::atomic<bool>* cancel, const Gate& gate, Reply log) {
  const Envelope env(body, {"instance", "plan", "now", "cancel", "add", "min_gain", "method", "options", "weights"});
  const Instance day = read_day(env.require("instance"), "instance", log);
  const Solution plan = read_plan(env.require("plan"), day, "plan");
  engine::ReplanRequest req;
  std::vector<std::string> notes;
  req.solve = read_method(env, limits, day, notes);
  req.solve.interrupt = cancel;
  req.now = io::read_time(env.require("now"), "now");
  if (const json* c = env.find("cancel")) {
    const json& ids = io::expect_array(*c, "cancel");
    for (size_t i = 0; i < ids.size(); ++i) req.cancel.push_back(io::read_string(ids[i], io::path_index("cancel", i)));
  }
  if (const json* a = env.find("add")) req.add = io::parse_users(*a, day.direction(), day.coords());
  if (const json* g = env.find("min_gain")) {
    const double pct = io::read_number(*g, "min_gain");
    if (pct < 0 || pct > 100) throw InputError("min_gain", "must be a percent in [0, 100]");
    req.min_gain = pct / 100;
  }
  engine::validate_request(req.solve);
  const Pass pass(gate);
  const engine::ReplanResult res = engine::replan(day, plan, req);
  json p = io::solution_to_json(*res.day, res.plan, res.evaluation);
  p["changes"] = engine::changes_json(res.changes);
  for (const std::string& n : res.notes) notes.push_back(n);
  Reply r = json_reply(
      {{"day", io::instance_to_json(res.day->spec())}, {"plan", std::move(p)}, {"notes", notes_json(notes)}});
  r.instance = log.instance;
  r.users = log.users;
  return r;
}

Reply do_report(const json& body, Reply log) {
  const Envelope env(body, {"instance", "solution"});
  const Instance day = read_day(env.require("instance"), "instance", log);
  const Solution plan = read_plan(env.require("solution"), day, "solution");
  Reply r;
  r.body = report::html_report(day, plan, evaluate(day, plan));
  r.content_type = "text/html; charset=utf-8";
  r.instance = log.instance;
  r.users = log.users;
  return r;
}

}  // namespace

PreparedSolve prepare_solve(const std::string& body, const Limits& limits) {
  const json j = io::parse_json_text(body);
  // A bare day is solved with the defaults.
  const bool bare = j.is_object() && j.contains("format");
  const json envelope = bare ? json{{"instance", j}} : j;
  const Envelope env(envelope, {"instance", "method", "options", "weights", "lock", "warm_start"});
  Reply log;
  PreparedSolve p;
  p.day = std::make_shared<const Instance>(read_day(env.require("instance"), bare ? "" : "instance", log));
  p.instance = log.instance;
  p.users = log.users;
  const Instance& day = *p.day;
  engine::SolveRequest& req = p.request;
  req = read_method(env, limits, day, p.notes);
  if (const json* lock = env.find("lock")) {
    req.lock = read_plan(*lock, day, "lock");
    if (std::none_of(req.lock->routes.begin(), req.lock->routes.end(),
                     [](const Route& r) { return r.locked || r.locked_to_vehicle; }))  // as solve --lock
      throw InputError("lock", "the plan marks no route \"locked\": true or \"vehicle\"");
  }
  if (const json* warm = env.find("warm_start")) req.initial = read_plan(*warm, day, "warm_start");
  engine::validate_request(req);  // a bad request is refused before it waits for a worker
  return p;
}

json run_solve(const PreparedSolve& p, const std::atomic<bool>* cancel, const ProgressFn& progress,
               double progress_interval_s) {
  const Instance& day = *p.day;
  engine::SolveRequest req = p.request;
  req.interrupt = cancel;
  req.on_progress = progress;
  req.progress_interval_s = progress_interval_s;
  const engine::SolveReport rep = engine::solve(day, req);
  std::vector<std::string> notes = p.notes;
  for (const std::string& n : rep.notes) notes.push_back(n);
  json out;
  if (rep.solution) {
    out = io::solution_to_json(day, *rep.solution, *rep.evaluation);
    if (!rep.unassigned.empty()) out["unassigned"] = engine::unassigned_json(day, rep.unassigned);
  } else {
    out = {{"format", io::kSolutionFormat}, {"instance", day.name()}, {"routes", json::array()}, {"feasible", false}};
  }
  out["status"] = to_string(rep.status);
  out["notes"] = notes_json(notes);
  return out;
}

Reply current_error_reply() {
  try {
    throw;
  } catch (const SyntaxError& e) {
    return error_reply(e.http_status(), "syntax", e.what(), e.path());
  } catch (const InputError& e) {
    return error_reply(e.http_status(), "input", e.what(), e.path());
  } catch (const Error& e) {
    return error_reply(e.http_status(), "internal", e.what());
  } catch (const std::exception& e) {
    return error_reply(500, "internal", e.what());
  } catch (...) {
    return error_reply(500, "internal", "unexpected failure");
  }
}

Reply error_reply(int status, const std::string& kind, const std::string& message, const std::string& path) {
  Reply r = json_reply({{"error",
                         {{"kind", kind},
                          {"path", path.empty() ? json(nullptr) : json(path)},
                          {"message", message},
                          {"status", status}}}},
                       status);
  return r;
}

Reply handle_post(const std::string& path, const std::string& body, const Limits& limits,
                  const std::atomic<bool>* cancel, const Gate& gate) {
  try {
    if (path == "/solve") {
      const PreparedSolve p = prepare_solve(body, limits);
      const Pass pass(gate);
      Reply r = json_reply(run_solve(p, cancel));
      r.instance = p.instance;
      r.users = p.users;
      return r;
    }
    Reply log;
    const json j = io::parse_json_text(body);
    if (path == "/check" || path == "/evaluate" || path == "/report" || path == "/import" || path == "/export") {
      // These build the whole day (a 5000-user day's tables are 250 MB) and are the work themselves, so they
      // share the solves' workers (issue 31: six concurrent checks peaked at 1.57 GB); text that is not JSON
      // is still refused at once.
      const Pass pass(gate);
      if (path == "/check") return do_check(j, log);
      if (path == "/evaluate") return do_evaluate(j, log);
      if (path == "/import") return import_reply(j);
      if (path == "/export") return export_reply(j, log);
      return do_report(j, log);
    }
    if (path == "/replan") return do_replan(j, limits, cancel, gate, log);
    return error_reply(404, "not_found", "no endpoint POST " + path);
  } catch (const Busy&) {
    Reply r = error_reply(503, "busy", "every worker is busy and the queue is full; retry later");
    r.busy = true;
    return r;
  } catch (...) {
    return current_error_reply();
  }
}

namespace {

// An option's default as the JSON value of its type (an integer 2, not "2"); null when it has none.
json typed_default(const engine::OptionSpec& spec) {
  if (spec.type == engine::OptionType::Flag) return false;
  if (spec.default_text.empty()) return nullptr;
  if (spec.type == engine::OptionType::Path) return spec.default_text;
  const engine::OptionValue v = engine::parse_option(spec, spec.default_text);
  if (const int64_t* i = std::get_if<int64_t>(&v)) return *i;
  if (const uint64_t* u = std::get_if<uint64_t>(&v)) return *u;
  if (const double* d = std::get_if<double>(&v)) return io::number_value(*d);
  return spec.default_text;
}

}  // namespace

Reply methods_reply(const std::string& models_dir) {
  json list = json::array();
  for (const engine::MethodInfo& m : engine::methods()) {
    json options = json::array();
    for (const std::string& name : m.options) {
      const engine::OptionSpec* spec = engine::find_option(name);
      if (!spec) continue;
      static const char* kTypes[] = {"flag", "integer", "seed", "number", "path"};
      json o = {{"name", spec->name}, {"type", kTypes[static_cast<int>(spec->type)]}, {"help", spec->help}};
      const json d = typed_default(*spec);
      if (!d.is_null()) o["default"] = d;
      if (spec->type == engine::OptionType::Integer || spec->type == engine::OptionType::Number) {
        o["min"] = spec->min;
        o["max"] = spec->max;
      }
      // The model is named over HTTP, from the server's models directory; other files are not.
      if (spec->type == engine::OptionType::Path) o["over_http"] = spec->name == "model" && !models_dir.empty();
      if (spec->name == "model") o["value"] = "the name of one of the method's models (\"models\")";
      options.push_back(std::move(o));
    }
    json entry = {
        {"name", m.name},
        {"summary", m.summary},
        {"default_time_limit_s", std::isfinite(m.default_time_limit_s) ? json(m.default_time_limit_s) : json(nullptr)},
        {"plans_under_locks", m.plans_under_locks},
        {"available", true},
        {"options", std::move(options)}};
    if (m.reads("model")) {
      entry["models"] = models_for(models_dir, m.name);
      if (models_dir.empty()) {
        entry["available"] = false;
        entry["unavailable_reason"] = no_models_dir_reason(m.name);
      } else if (entry["models"].empty()) {
        entry["available"] = false;
        entry["unavailable_reason"] = "the server's models directory holds no model for --method " + m.name;
      }
    }
    list.push_back(std::move(entry));
  }
  return json_reply({{"methods", std::move(list)}});
}

}  // namespace nctd::service
