#include "service/openapi.h"

#include <vector>

namespace nctd::service {

using nlohmann::json;

namespace {

json ref(const std::string& name) { return {{"$ref", "#/components/schemas/" + name}}; }
json type(const json& t) { return {{"type", t}}; }
json array_of(const json& items) { return {{"type", "array"}, {"items", items}}; }
json object(const json& properties, const std::vector<std::string>& required) {
  json o = {{"type", "object"}, {"properties", properties}};
  if (!required.empty()) o["required"] = required;
  return o;
}
json body_of(const json& schema, const char* media = "application/json") {
  return {{"content", {{media, {{"schema", schema}}}}}};
}
json reply(const std::string& description, const json& schema, const char* media = "application/json") {
  json r = body_of(schema, media);
  r["description"] = description;
  return r;
}
// The error replies every endpoint may give, by status.
json errors(std::initializer_list<int> statuses) {
  json out = json::object();
  for (int s : statuses) out[std::to_string(s)] = {{"$ref", "#/components/responses/E" + std::to_string(s)}};
  return out;
}
json with(json responses, const json& more) {
  for (const auto& [k, v] : more.items()) responses[k] = v;
  return responses;
}
json operation(const std::string& summary, const json& responses, const json& request = nullptr) {
  json op = {{"summary", summary}, {"responses", responses}};
  if (!request.is_null()) op["requestBody"] = request;
  return op;
}

json schemas() {
  json s;
  s["ErrorBody"] = object({{"kind", type("string")},
                           {"path", type({"string", "null"})},
                           {"message", type("string")},
                           {"status", type("integer")}},
                          {"kind", "path", "message", "status"});
  s["Error"] = object({{"error", ref("ErrorBody")}}, {"error"});
  s["Health"] = object({{"status", {{"type", "string"}, {"enum", {"ok", "stopping"}}}}, {"in_flight", type("integer")}},
                       {"status", "in_flight"});
  s["Option"] = object({{"name", type("string")},
                        {"type", {{"type", "string"}, {"enum", {"flag", "integer", "seed", "number", "path"}}}},
                        {"help", type("string")},
                        {"default", {{"description", "of the option's own type: a number, a bool or a string"}}},
                        {"min", type("number")},
                        {"max", type("number")},
                        {"over_http", type("boolean")},
                        {"value", type("string")}},
                       {"name", "type", "help"});
  s["Method"] = object({{"name", type("string")},
                        {"summary", type("string")},
                        {"default_time_limit_s", type({"number", "null"})},
                        {"plans_under_locks", type("boolean")},
                        {"available", type("boolean")},
                        {"unavailable_reason", type("string")},
                        {"models", array_of(type("string"))},
                        {"options", array_of(ref("Option"))}},
                       {"name", "summary", "default_time_limit_s", "plans_under_locks", "available", "options"});
  s["Methods"] = object({{"methods", array_of(ref("Method"))}}, {"methods"});
  s["Instance"] = object({{"format", type("string")},
                          {"name", type("string")},
                          {"users", array_of(type("object"))},
                          {"vehicles", array_of(type("object"))}},
                         {"format", "name", "users", "vehicles"});
  s["Solution"] = object({{"format", type("string")},
                          {"instance", type("string")},
                          {"routes", array_of(type("object"))},
                          {"objective", type("object")},
                          {"feasible", type("boolean")},
                          {"violations", array_of(type("object"))},
                          {"status", type("string")},
                          {"notes", array_of(type("string"))}},
                         {"format", "instance", "routes", "feasible"});
  s["SolveReply"] = object({{"format", type("string")},
                            {"instance", type("string")},
                            {"routes", array_of(type("object"))},
                            {"feasible", type("boolean")},
                            {"status", type("string")},
                            {"notes", array_of(type("string"))},
                            {"unassigned", array_of(type("object"))}},
                           {"format", "instance", "routes", "feasible", "status", "notes"});
  s["SolveRequest"] = {{"description", "a day (nctd-instance/1) solved with the defaults, or an envelope"},
                       {"oneOf",
                        {ref("Instance"), object({{"instance", ref("Instance")},
                                                  {"method", type("string")},
                                                  {"options",
                                                   {{"type", "object"},
                                                    {"description",
                                                     "the CLI's option names with JSON values; options.model names one "
                                                     "of the server's models"}}},
                                                  {"weights", type("object")},
                                                  {"lock", ref("Solution")},
                                                  {"warm_start", ref("Solution")}},
                                                 {"instance"})}}};
  s["Check"] = object(
      {{"valid", type("boolean")},
       {"instance", type("string")},
       {"users", type("integer")},
       {"vehicles", type("integer")},
       {"direction", {{"type", "string"}, {"enum", {"pickup", "dropoff"}}}},
       {"vehicles_needed", object({{"at_least", type("integer")}, {"reason", type("string")}}, {"at_least", "reason"})},
       {"findings",
        array_of(object({{"kind", type("string")}, {"user", type({"string", "null"})}, {"message", type("string")}},
                        {"kind", "user", "message"}))}},
      {"valid", "instance", "users", "vehicles", "direction", "vehicles_needed", "findings"});
  s["EvaluateRequest"] =
      object({{"instance", ref("Instance")}, {"solution", ref("Solution")}, {"weights", type("object")}},
             {"instance", "solution"});
  s["ReplanRequest"] = object({{"instance", ref("Instance")},
                               {"plan", ref("Solution")},
                               {"now", type({"string", "number"})},
                               {"cancel", array_of(type("string"))},
                               {"add", array_of(type("object"))},
                               {"min_gain", type("number")},
                               {"method", type("string")},
                               {"options", type("object")},
                               {"weights", type("object")}},
                              {"instance", "plan", "now"});
  s["Replan"] = object({{"day", ref("Instance")}, {"plan", ref("Solution")}, {"notes", array_of(type("string"))}},
                       {"day", "plan", "notes"});
  s["ReportRequest"] = object({{"instance", ref("Instance")}, {"solution", ref("Solution")}}, {"instance", "solution"});
  s["ImportRequest"] = object({{"roster", type("string")},
                               {"fleet", type("string")},
                               {"pairs", type("string")},
                               {"facility", type("string")},
                               {"name", type("string")},
                               {"direction", {{"type", "string"}, {"enum", {"pickup", "dropoff"}}}},
                               {"date", type("string")},
                               {"strict", type("boolean")}},
                              {"roster", "fleet", "facility"});
  s["ExportRequest"] = object({{"instance", ref("Instance")},
                               {"plan", ref("Solution")},
                               {"format", {{"type", "string"}, {"enum", {"geojson", "csv", "vroom", "vrplib"}}}},
                               {"weights", type("object")},
                               {"lossy", type("boolean")}},
                              {"instance", "format"});
  s["Progress"] = object({{"seconds", type("number")},
                          {"iterations", type("integer")},
                          {"objective", type({"number", "null"})},
                          {"unassigned", type("integer")},
                          {"bound", type("number")}},
                         {"seconds", "iterations", "objective", "unassigned"});
  s["JobAccepted"] =
      object({{"id", type("string")}, {"status", {{"type", "string"}, {"enum", {"queued"}}}}}, {"id", "status"});
  s["Job"] = object({{"id", type("string")},
                     {"status", {{"type", "string"}, {"enum", {"queued", "running", "done", "failed", "cancelled"}}}},
                     {"method", type("string")},
                     {"instance", type("string")},
                     {"users", type("integer")},
                     {"created", type("string")},
                     {"cancel_requested", type("boolean")},
                     {"progress", ref("Progress")},
                     {"result", ref("SolveReply")},
                     {"error", ref("ErrorBody")}},
                    {"id", "status", "method", "instance", "users", "created", "cancel_requested", "progress"});
  return s;
}

json responses() {
  json r;
  const std::vector<std::pair<int, const char*>> all = {
      {400, "not JSON, not UTF-8, too deep, cut short, or a bad request line"},
      {401, "a token is required (WWW-Authenticate: Bearer)"},
      {404, "no such endpoint, or no such job"},
      {405, "a known path asked with another method (Allow lists the methods)"},
      {408, "the body did not arrive in time"},
      {413, "the body is larger than --max-body-mb"},
      {415, "a multipart form, or an unsupported Content-Encoding"},
      {422, "well-formed but breaks a rule; error.path names the field"},
      {500, "a fault of nctd"},
      {503, "every worker is busy and the queue is full, or the service is stopping (Retry-After)"}};
  for (const auto& [status, text] : all) {
    json e = reply(text, ref("Error"));
    if (status == 405) e["headers"] = {{"Allow", {{"schema", type("string")}}}};
    if (status == 503) e["headers"] = {{"Retry-After", {{"schema", type("integer")}}}};
    r["E" + std::to_string(status)] = e;
  }
  return r;
}

json build() {
  const json post_errors = errors({400, 401, 405, 408, 413, 415, 422, 500, 503});
  const json get_errors = errors({401, 405});
  json paths;
  paths["/health"]["get"] = operation("liveness (no token needed)", {{"200", reply("ok", ref("Health"))}});
  paths["/methods"]["get"] =
      operation("the registry: each method, its options with typed defaults, and the learned methods' models",
                with(get_errors, {{"200", reply("the methods", ref("Methods"))}}));
  paths["/openapi.json"]["get"] = operation("this document", {{"200", reply("the OpenAPI document", type("object"))}});
  paths["/check"]["post"] = operation("nctd check", with(post_errors, {{"200", reply("the findings", ref("Check"))}}),
                                      body_of(ref("Instance")));
  paths["/evaluate"]["post"] =
      operation("nctd evaluate", with(post_errors, {{"200", reply("the scored plan", ref("Solution"))}}),
                body_of(ref("EvaluateRequest")));
  paths["/solve"]["post"] =
      operation("solve a day (the time limit capped at --max-time-limit)",
                with(post_errors, {{"200", reply("the plan, its status and notes", ref("SolveReply"))}}),
                body_of(ref("SolveRequest")));
  paths["/replan"]["post"] =
      operation("nctd replan", with(post_errors, {{"200", reply("the new day and its plan", ref("Replan"))}}),
                body_of(ref("ReplanRequest")));
  paths["/report"]["post"] =
      operation("the HTML report", with(post_errors, {{"200", reply("the report", type("string"), "text/html")}}),
                body_of(ref("ReportRequest")));
  paths["/import"]["post"] =
      operation("nctd import: a roster and a fleet (CSV texts) to a day",
                with(post_errors, {{"200", reply("the day", ref("Instance"))}}), body_of(ref("ImportRequest")));
  json export_ok = {{"description",
                     "geojson: application/geo+json; csv: text/csv; vroom: application/json; "
                     "vrplib: text/plain"},
                    {"content",
                     {{"application/geo+json", {{"schema", type("object")}}},
                      {"text/csv", {{"schema", type("string")}}},
                      {"application/json", {{"schema", type("object")}}},
                      {"text/plain", {{"schema", type("string")}}}}}};
  paths["/export"]["post"] = operation("nctd export: a plan (geojson, csv) or the day (vroom, vrplib)",
                                       with(post_errors, {{"200", export_ok}}), body_of(ref("ExportRequest")));
  json accepted = reply("queued; Location: /jobs/ID", ref("JobAccepted"));
  accepted["headers"] = {{"Location", {{"schema", type("string")}}}};
  paths["/jobs"]["post"] =
      operation("an async solve: the body of POST /solve; the time limit capped at --job-time-limit",
                with(post_errors, {{"202", accepted}}), body_of(ref("SolveRequest")));
  const json id_param = {{{"name", "id"}, {"in", "path"}, {"required", true}, {"schema", type("string")}}};
  paths["/jobs/{id}"]["parameters"] = id_param;
  paths["/jobs/{id}"]["get"] = operation("a job's status, progress and (done) result",
                                         with(errors({401, 404, 405}), {{"200", reply("the job", ref("Job"))}}));
  paths["/jobs/{id}"]["delete"] =
      operation("cancel a job (a finished one is forgotten)",
                with(errors({400, 401, 404, 405}), {{"200", reply("cancelled, or forgotten", ref("Job"))},
                                                    {"202", reply("a running job asked to stop", ref("Job"))}}));
  return {{"openapi", "3.1.0"},
          {"info",
           {{"title", "nctd serve"},
            {"version", NCTD_VERSION},
            {"description",
             "Nursing-care transport routing over HTTP (docs/SERVICE.md). Every error is "
             "{\"error\": {kind, path, message, status}}."}}},
          {"paths", paths},
          {"components",
           {{"schemas", schemas()},
            {"responses", responses()},
            {"securitySchemes", {{"bearer", {{"type", "http"}, {"scheme", "bearer"}}}}}}}};
}

bool matches(const std::string& templ, const std::string& path) {
  size_t t = 0, p = 0;
  while (t < templ.size() && p < path.size()) {
    if (templ[t] == '{') {
      const size_t close = templ.find('}', t);
      const size_t end = path.find('/', p);
      if (end == p) return false;  // an empty segment
      t = close + 1;
      p = end == std::string::npos ? path.size() : end;
      continue;
    }
    if (templ[t] != path[p]) return false;
    ++t, ++p;
  }
  return t == templ.size() && p == path.size();
}

}  // namespace

const json& openapi_document() {
  static const json doc = build();
  return doc;
}

std::string allowed_methods(const std::string& path) {
  for (const auto& [templ, item] : openapi_document()["paths"].items()) {
    if (!matches(templ, path)) continue;
    std::string allow;
    for (const char* m : {"get", "post", "delete"}) {
      if (!item.contains(m)) continue;
      std::string name = m;
      for (char& c : name) c = static_cast<char>(c - 'a' + 'A');
      allow += (allow.empty() ? "" : ", ") + name;
      if (name == "GET") allow += ", HEAD";
    }
    return allow;
  }
  return "";
}

}  // namespace nctd::service
