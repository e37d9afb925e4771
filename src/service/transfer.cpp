#include "service/transfer.h"

#include "core/errors.h"
#include "core/evaluator.h"
#include "io/exchange.h"
#include "io/instance_json.h"
#include "io/json_fields.h"
#include "io/json_text.h"
#include "io/roster.h"
#include "report/exports.h"
#include "service/request_parts.h"

namespace nctd::service {

using nlohmann::json;

namespace {

// The exports' refusals name the CLI's --format and --lossy; here they are the body's "format" and "lossy".
InputError as_field(const InputError& e) {
  std::string message = std::string(e.what()).substr(e.path().empty() ? 0 : e.path().size() + 2);
  for (size_t at; (at = message.find("--lossy")) != std::string::npos;) message.replace(at, 7, "\"lossy\": true");
  return InputError("format", message);
}

}  // namespace

Reply import_reply(const json& body) {
  const detail::Envelope env(body, {"roster", "fleet", "pairs", "facility", "name", "direction", "date", "strict"});
  io::RosterRequest r;
  r.roster = "roster.csv";
  r.fleet = "fleet.csv";
  r.texts[r.roster] = io::read_string(env.require("roster"), "roster");
  r.texts[r.fleet] = io::read_string(env.require("fleet"), "fleet");
  if (const json* pairs = env.find("pairs")) {
    r.pairs = "pairs.csv";
    r.texts[r.pairs] = io::read_string(*pairs, "pairs");
  }
  r.facility = io::read_string(env.require("facility"), "facility");
  if (const json* name = env.find("name")) r.name = io::read_string(*name, "name");
  if (const json* d = env.find("direction")) {
    const std::string direction = io::read_string(*d, "direction");
    if (direction == "dropoff")
      r.direction = Direction::Dropoff;
    else if (direction != "pickup")
      throw InputError("direction", "expected \"pickup\" or \"dropoff\", got \"" + direction + "\"");
  }
  if (const json* date = env.find("date")) r.date = io::read_string(*date, "date");
  if (const json* strict = env.find("strict")) r.strict = io::read_bool(*strict, "strict");
  const InstanceSpec spec = io::import_roster(r);
  Reply out = detail::json_reply(io::instance_to_json(spec));
  out.instance = spec.name;
  out.users = static_cast<int>(spec.users.size());
  return out;
}

Reply export_reply(const json& body, Reply log) {
  const detail::Envelope env(body, {"instance", "plan", "format", "weights", "lossy"});
  const std::string format = io::read_string(env.require("format"), "format");
  if (format != "geojson" && format != "csv" && format != "vroom" && format != "vrplib")
    throw InputError("format", "expected geojson, csv (a plan), vroom or vrplib (the day), got \"" + format + "\"");
  const bool lossy = env.find("lossy") && io::read_bool(*env.find("lossy"), "lossy");
  const Instance day = detail::read_day(env.require("instance"), "instance", log);
  Reply out;
  out.instance = log.instance;
  out.users = log.users;
  if (format == "vroom" || format == "vrplib") {
    if (env.find("plan")) throw InputError("plan", "format " + format + " exports the day; give no plan");
    if (env.find("weights")) throw InputError("weights", "does not apply to format " + format);
    try {
      if (format == "vroom") {
        out.body = io::vroom_input_json(day, lossy);
      } else {
        out.body = io::vrplib_text(day, lossy);
        out.content_type = "text/plain; charset=utf-8";
      }
    } catch (const InputError& e) {
      throw as_field(e);
    }
    return out;
  }
  if (env.find("lossy")) throw InputError("lossy", "applies to format vroom or vrplib");
  const json* plan_doc = env.find("plan");
  if (!plan_doc) throw InputError("plan", "format " + format + " needs a plan (a solution document)");
  const Solution plan = detail::read_plan(*plan_doc, day, "plan");
  const Evaluation ev = evaluate(day, plan, Objective(detail::read_weights(env, day)));
  try {
    if (format == "geojson") {
      out.body = report::geojson_export(day, ev);
      out.content_type = "application/geo+json";
    } else {
      out.body = report::schedule_csv(day, ev);
      out.content_type = "text/csv; charset=utf-8";
    }
  } catch (const InputError& e) {
    throw as_field(e);
  }
  return out;
}

}  // namespace nctd::service
