#include "service/handlers.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>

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

namespace nctd::service {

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

Reply json_reply(const json& j, int status = 200) {
  Reply r;
  r.status = status;
  r.body = io::dump_json(j, 2) + "\n";  // (messages may echo bytes of the request)
  return r;
}

// The fields of a request envelope; unknown keys are an error, as everywhere.
struct Envelope {
  const json& j;
  io::ObjectReader reader;
  Envelope(const json& body, std::initializer_list<std::string_view> keys) : j(body), reader(body, "", keys) {}
  const json& require(const char* key) const { return reader.require(key); }
  const json* find(const char* key) const { return reader.find(key); }
};

// A day given inline, built with the SPEC §1 default provider; errors under "instance".
Instance read_day(const json& doc, const std::string& where, Reply& log) {
  try {
    InstanceSpec spec = io::parse_instance(doc);
    log.instance = spec.name;
    log.users = static_cast<int>(spec.users.size());
    return io::build_instance(std::move(spec));
  } catch (const InputError& e) {
    throw InputError(where.empty() ? e.path() : (e.path().empty() ? where : where + "." + e.path()),
                     std::string(e.what()).substr(e.path().empty() ? 0 : e.path().size() + 2));
  }
}

Solution read_plan(const json& doc, const Instance& day, const std::string& where) {
  try {
    return io::parse_solution(doc, day);
  } catch (const InputError& e) {
    throw InputError(e.path().empty() ? where : where + "." + e.path(),
                     std::string(e.what()).substr(e.path().empty() ? 0 : e.path().size() + 2));
  }
}

// "weights": {"travel": 1, "stay": 0}: over the day's own (SPEC §8), as --weights does.
Weights read_weights(const Envelope& env, const Instance& day) {
  Weights weights = Objective::weights_of(day.params());
  if (const json* w = env.find("weights")) {
    weights = io::read_weights(io::ObjectReader(*w, "weights", io::weight_keys(io::WeightKeys::Names)),
                               io::WeightKeys::Names, weights);
  }
  return weights;
}

// "options": {"time-limit": 2, "seed": 1, "allow-unassigned": true}: each value read as the CLI reads its text.
engine::SolveRequest read_method(const Envelope& env, const Limits& limits, const Instance& day,
                                 std::vector<std::string>& notes) {
  engine::SolveRequest req;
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

Reply do_solve(const json& body, const Limits& limits, const std::atomic<bool>* cancel, const Gate& gate, Reply log) {
  // A bare day is solved with the defaults.
  const bool bare = body.is_object() && body.contains("format");
  const json envelope = bare ? json{{"instance", body}} : body;
  const Envelope env(envelope, {"instance", "method", "options", "weights", "lock", "warm_start"});
  const Instance day = read_day(env.require("instance"), bare ? "" : "instance", log);
  std::vector<std::string> notes;
  engine::SolveRequest req = read_method(env, limits, day, notes);
  if (const json* lock = env.find("lock")) {
    req.lock = read_plan(*lock, day, "lock");
    if (std::none_of(req.lock->routes.begin(), req.lock->routes.end(),
                     [](const Route& r) { return r.locked || r.locked_to_vehicle; }))  // as solve --lock
      throw InputError("lock", "the plan marks no route \"locked\": true or \"vehicle\"");
  }
  if (const json* warm = env.find("warm_start")) req.initial = read_plan(*warm, day, "warm_start");
  req.interrupt = cancel;
  engine::validate_request(req);  // a bad request is refused before it waits for a worker
  const Pass pass(gate);
  const engine::SolveReport rep = engine::solve(day, req);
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
  Reply r = json_reply(out);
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
  Reply log;
  try {
    const json j = io::parse_json_text(body);
    if (path == "/check" || path == "/evaluate" || path == "/report") {
      // These build the whole day (a 5000-user day's tables are 250 MB) and are the work themselves, so they
      // share the solves' workers (issue 31: six concurrent checks peaked at 1.57 GB); text that is not JSON
      // is still refused at once.
      const Pass pass(gate);
      if (path == "/check") return do_check(j, log);
      if (path == "/evaluate") return do_evaluate(j, log);
      return do_report(j, log);
    }
    if (path == "/solve") return do_solve(j, limits, cancel, gate, log);
    if (path == "/replan") return do_replan(j, limits, cancel, gate, log);
    return error_reply(404, "not_found", "no endpoint POST " + path);
  } catch (const Busy&) {
    Reply r = error_reply(503, "busy", "every worker is busy and the queue is full; retry later");
    r.busy = true;
    return r;
  } catch (const SyntaxError& e) {
    return error_reply(e.http_status(), "syntax", e.what(), e.path());
  } catch (const InputError& e) {
    Reply r = error_reply(e.http_status(), "input", e.what(), e.path());
    return r;
  } catch (const Error& e) {
    return error_reply(e.http_status(), "internal", e.what());
  } catch (const std::exception& e) {
    return error_reply(500, "internal", e.what());
  }
}

Reply methods_reply() {
  json list = json::array();
  for (const engine::MethodInfo& m : engine::methods()) {
    json options = json::array();
    for (const std::string& name : m.options) {
      const engine::OptionSpec* spec = engine::find_option(name);
      if (!spec) continue;
      static const char* kTypes[] = {"flag", "integer", "seed", "number", "path"};
      json o = {{"name", spec->name}, {"type", kTypes[static_cast<int>(spec->type)]}, {"help", spec->help}};
      if (!spec->default_text.empty()) o["default"] = spec->default_text;
      if (spec->type == engine::OptionType::Integer || spec->type == engine::OptionType::Number) {
        o["min"] = spec->min;
        o["max"] = spec->max;
      }
      if (spec->type == engine::OptionType::Path) o["over_http"] = false;
      options.push_back(std::move(o));
    }
    list.push_back(
        {{"name", m.name},
         {"summary", m.summary},
         {"default_time_limit_s", std::isfinite(m.default_time_limit_s) ? json(m.default_time_limit_s) : json(nullptr)},
         {"plans_under_locks", m.plans_under_locks},
         {"options", std::move(options)}});
  }
  return json_reply({{"methods", std::move(list)}});
}

}  // namespace nctd::service
