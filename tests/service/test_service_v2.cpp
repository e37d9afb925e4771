// Service v2 (issue 34): the learned methods from the server's models directory, async jobs (POST /jobs,
// GET and DELETE /jobs/ID), POST /import and /export, 405 with Allow for a known path, typed defaults in
// /methods, and GET /openapi.json checked against the server's real replies.
#include <gtest/gtest.h>
#include <httplib.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <thread>
#include <tuple>
#include <vector>

#include "core/evaluator.h"
#include "engine/registry.h"
#include "io/build_instance.h"
#include "io/instance_json.h"
#include "io/roster.h"
#include "io/solution_json.h"
#include "report/exports.h"
#include "schema_subset.h"
#include "service/openapi.h"
#include "service/server.h"
#include "support/test_support.h"

extern char** environ;

namespace nctd {
namespace {

using nlohmann::json;
using Clock = std::chrono::steady_clock;

const std::string kSource = NCTD_SOURCE_DIR;

json example(const std::string& name) { return json::parse(testing::read_file(kSource + "/examples/" + name)); }

// A server on a free loopback port, serving on its own thread.
class Live {
 public:
  explicit Live(service::ServeOptions opt = {}) : server_((opt.port = 0, opt)) {
    port_ = server_.bind();
    thread_ = std::thread([this] { server_.run(); });
  }
  ~Live() {
    server_.stop();
    thread_.join();
  }
  httplib::Client client() const {
    httplib::Client c("127.0.0.1", port_);
    c.set_read_timeout(60, 0);
    return c;
  }
  int port() const { return port_; }

 private:
  service::Server server_;
  int port_ = 0;
  std::thread thread_;
};

// The nctd binary serving on a port of its own (the learned methods are registered there, through the plugin).
class Binary {
 public:
  explicit Binary(std::vector<std::string> extra) {
    port_ = 27000 + static_cast<int>((getpid() * 7 + counter()++) % 5000);
    std::vector<std::string> args = {NCTD_BINARY, "serve", "--port", std::to_string(port_), "--workers", "2"};
    for (std::string& a : extra) args.push_back(a);
    std::vector<char*> argv;
    for (std::string& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    if (posix_spawn(&pid_, NCTD_BINARY, nullptr, nullptr, argv.data(), environ) != 0) pid_ = 0;
    httplib::Client probe("127.0.0.1", port_);
    for (int i = 0; i < 100 && pid_ && !probe.Get("/health"); ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  ~Binary() {
    if (!pid_) return;
    kill(pid_, SIGTERM);
    int status = 0;
    waitpid(pid_, &status, 0);
  }
  httplib::Client client() const {
    httplib::Client c("127.0.0.1", port_);
    c.set_read_timeout(60, 0);
    return c;
  }
  bool started() const { return pid_ != 0; }

 private:
  static int& counter() {
    static int n = 0;
    return n;
  }
  pid_t pid_ = 0;
  int port_ = 0;
};

json post_json(httplib::Client& c, const std::string& path, const json& body, int* status = nullptr) {
  const auto r = c.Post(path, body.dump(), "application/json");
  if (!r) return json();
  if (status) *status = r->status;
  return json::parse(r->body, nullptr, false);
}

// Polls GET /jobs/ID until the job has finished (or `seconds` pass); its last view.
json wait_for_job(httplib::Client& c, const std::string& id, double seconds = 30) {
  const auto until = Clock::now() + std::chrono::duration<double>(seconds);
  json view;
  while (Clock::now() < until) {
    const auto r = c.Get("/jobs/" + id);
    if (!r || r->status != 200) return json();
    view = json::parse(r->body);
    const std::string s = view["status"];
    if (s == "done" || s == "failed" || s == "cancelled") return view;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return view;
}

// A reply's body checked against the OpenAPI document's schema for that path, method and status.
void expect_conforms(const std::string& templ, const std::string& method, int status, const json& body,
                     const std::string& media = "application/json") {
  const json& doc = service::openapi_document();
  ASSERT_TRUE(doc["paths"].contains(templ)) << templ;
  ASSERT_TRUE(doc["paths"][templ].contains(method)) << method << " " << templ;
  const json& responses = doc["paths"][templ][method]["responses"];
  ASSERT_TRUE(responses.contains(std::to_string(status))) << method << " " << templ << " " << status;
  const json& r = testing::resolve_ref(responses[std::to_string(status)], doc);
  if (!r["content"].contains(media)) {
    ADD_FAILURE() << method << " " << templ << " " << status << ": no " << media;
    return;
  }
  const auto problems = testing::schema_problems(body, r["content"][media]["schema"], doc);
  for (const std::string& p : problems) ADD_FAILURE() << method << " " << templ << " " << status << ": " << p;
}

// A job's options: a small budget of whatever the method reads.
json small_budget(const engine::MethodInfo& m) {
  json o = json::object();
  if (m.reads("time-limit")) o["time-limit"] = 1;
  if (m.reads("max-iterations")) o["max-iterations"] = 200;
  if (m.reads("generations")) o["generations"] = 20;
  if (m.reads("population")) o["population"] = 20;
  return o;
}

TEST(ServiceV2, EveryBuiltInMethodRunsAsAJobToAFeasiblePlanOrItsRefusal) {
  service::ServeOptions opt;
  opt.workers = 2;
  Live live(opt);
  auto c = live.client();
  const json day = example("worked-example.json");
  for (const engine::MethodInfo& m : engine::methods()) {
    SCOPED_TRACE(m.name);
    const json body = {{"instance", day}, {"method", m.name}, {"options", small_budget(m)}};
    const auto r = c.Post("/jobs", body.dump(), "application/json");
    ASSERT_TRUE(r);
    ASSERT_EQ(r->status, 202) << r->body;
    const json accepted = json::parse(r->body);
    expect_conforms("/jobs", "post", 202, accepted);
    EXPECT_EQ(r->get_header_value("Location"), "/jobs/" + accepted["id"].get<std::string>());
    const json view = wait_for_job(c, accepted["id"]);
    expect_conforms("/jobs/{id}", "get", 200, view);
    EXPECT_EQ(view["method"], m.name);
    if (view["status"] == "done") {
      EXPECT_EQ(view["result"]["feasible"], true) << view.dump();
      EXPECT_FALSE(view["result"]["routes"].empty());
    } else {  // the method's documented refusal: a rule it names (422)
      EXPECT_EQ(view["status"], "failed") << view.dump();
      EXPECT_EQ(view["error"]["status"], 422) << view.dump();
    }
  }
}

TEST(ServiceV2, ARunningJobReportsProgressAndStopsWhenCancelled) {
  service::ServeOptions opt;
  opt.workers = 1;
  opt.queue = 1;
  Live live(opt);
  auto c = live.client();
  const json day = example("maebashi-sim-20-0001.json");
  const json slow = {{"instance", day}, {"method", "search"}, {"options", {{"time-limit", 60}}}};
  int status = 0;
  const json a = post_json(c, "/jobs", slow, &status);
  ASSERT_EQ(status, 202) << a.dump();
  // The sync cap (30 s) does not apply to a job: its limit is --job-time-limit's (600 s).
  // Running, with the engine's progress: iterations and a best objective.
  json view;
  for (int i = 0; i < 100; ++i) {
    view = json::parse(c.Get("/jobs/" + a["id"].get<std::string>())->body);
    if (view["status"] == "running" && view["progress"]["iterations"].get<long>() > 0 &&
        view["progress"]["objective"].is_number())
      break;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  EXPECT_EQ(view["status"], "running") << view.dump();
  EXPECT_GT(view["progress"]["iterations"].get<long>(), 0) << view.dump();
  EXPECT_TRUE(view["progress"]["objective"].is_number()) << view.dump();
  // One queued behind it, then the queue is full: 503 with Retry-After, as the sync path.
  const json b = post_json(c, "/jobs", slow, &status);
  ASSERT_EQ(status, 202) << b.dump();
  const auto full = c.Post("/jobs", slow.dump(), "application/json");
  ASSERT_TRUE(full);
  EXPECT_EQ(full->status, 503);
  EXPECT_EQ(full->get_header_value("Retry-After"), "1");
  // A queued job is cancelled at once; it never ran.
  auto d = c.Delete("/jobs/" + b["id"].get<std::string>());
  ASSERT_TRUE(d);
  EXPECT_EQ(d->status, 200) << d->body;
  EXPECT_EQ(json::parse(d->body)["status"], "cancelled");
  // The running one stops at its solve's next poll, with its plan so far.
  const auto t0 = Clock::now();
  d = c.Delete("/jobs/" + a["id"].get<std::string>());
  ASSERT_TRUE(d);
  EXPECT_TRUE(d->status == 202 || d->status == 200) << d->body;
  expect_conforms("/jobs/{id}", "delete", d->status, json::parse(d->body));
  view = wait_for_job(c, a["id"], 5);
  EXPECT_LT(std::chrono::duration<double>(Clock::now() - t0).count(), 2.0);
  EXPECT_EQ(view["status"], "cancelled") << view.dump();
  EXPECT_EQ(view["cancel_requested"], true);
  ASSERT_TRUE(view.contains("result")) << view.dump();
  EXPECT_EQ(view["result"]["status"], "interrupted");
  // A DELETE of a finished job forgets it; unknown ids are 404.
  EXPECT_EQ(c.Delete("/jobs/" + a["id"].get<std::string>())->status, 200);
  EXPECT_EQ(c.Get("/jobs/" + a["id"].get<std::string>())->status, 404);
  const auto unknown = c.Get("/jobs/0000000000000000");
  EXPECT_EQ(unknown->status, 404);
  expect_conforms("/jobs/{id}", "get", 404, json::parse(unknown->body));
  EXPECT_EQ(c.Delete("/jobs/nope")->status, 404);
  // The worker is free again.
  EXPECT_EQ(json::parse(c.Get("/health")->body)["in_flight"], 0);
}

TEST(ServiceV2, AJobsTimeLimitIsCappedByTheJobLimitAndABadJobIsRefusedAtOnce) {
  service::ServeOptions opt;
  opt.job_time_limit_s = 0.3;
  Live live(opt);
  auto c = live.client();
  const json day = example("worked-example.json");
  int status = 0;
  const json a = post_json(c, "/jobs", {{"instance", day}, {"options", {{"time-limit", 100}}}}, &status);
  ASSERT_EQ(status, 202);
  const json view = wait_for_job(c, a["id"], 10);
  EXPECT_EQ(view["status"], "done");
  EXPECT_NE(view["result"]["notes"].dump().find("time limit capped at the service's 0.3 s"), std::string::npos)
      << view.dump();
  // Refused before it is queued, with the field named.
  const json e = post_json(c, "/jobs", {{"instance", day}, {"options", {{"seed", -1}}}}, &status);
  EXPECT_EQ(status, 422);
  EXPECT_EQ(e["error"]["path"], "options.seed");
  expect_conforms("/jobs", "post", 422, e);
}

TEST(ServiceV2, AKnownPathAskedWithAnotherMethodIs405WithAllow) {
  Live live;
  auto c = live.client();
  const std::vector<std::tuple<std::string, std::string, std::string>> cases = {
      {"GET", "/solve", "POST"},
      {"PUT", "/jobs", "POST"},
      {"GET", "/jobs", "POST"},
      {"POST", "/jobs/abc", "GET, HEAD, DELETE"},
      {"PUT", "/jobs/abc", "GET, HEAD, DELETE"},
      {"POST", "/health", "GET, HEAD"},
      {"DELETE", "/methods", "GET, HEAD"},
      {"POST", "/openapi.json", "GET, HEAD"},
      {"GET", "/export", "POST"}};
  for (const auto& [method, path, allow] : cases) {
    SCOPED_TRACE(method + " " + path);
    httplib::Request req;
    req.method = method;
    req.path = path;
    if (method != "GET" && method != "DELETE") req.body = "{}", req.set_header("Content-Type", "application/json");
    auto cc = live.client();
    const auto r = cc.send(req);
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, 405) << r->body;
    EXPECT_EQ(r->get_header_value("Allow"), allow);
    const json e = json::parse(r->body);
    EXPECT_EQ(e["error"]["kind"], "method_not_allowed");
    for (const std::string& p : testing::schema_problems(
             e, service::openapi_document()["components"]["schemas"]["Error"], service::openapi_document()))
      ADD_FAILURE() << p;
  }
  // Unknown paths stay 404, whatever the method.
  EXPECT_EQ(c.Get("/nowhere")->status, 404);
  EXPECT_EQ(c.Delete("/nowhere")->status, 404);
  EXPECT_EQ(c.Post("/nowhere", "{}", "application/json")->status, 404);
  EXPECT_EQ(c.Get("/jobs/a/b")->status, 404);
  EXPECT_EQ(c.Get("/health")->status, 200);
}

TEST(ServiceV2, MethodsGiveEachDefaultAsAValueOfItsType) {
  Live live;
  auto c = live.client();
  const auto r = c.Get("/methods");
  ASSERT_TRUE(r);
  const json methods = json::parse(r->body);
  expect_conforms("/methods", "get", 200, methods);
  int checked = 0;
  for (const json& m : methods["methods"])
    for (const json& o : m["options"]) {
      if (!o.contains("default")) continue;
      const std::string t = o["type"];
      SCOPED_TRACE(m["name"].get<std::string>() + " " + o.dump());
      if (t == "integer") {
        EXPECT_TRUE(o["default"].is_number_integer());
      }
      if (t == "seed") {
        EXPECT_TRUE(o["default"].is_number_unsigned());
      }
      if (t == "number") {
        EXPECT_TRUE(o["default"].is_number());
      }
      if (t == "flag") {
        EXPECT_EQ(o["default"], false);
      }
      if (t == "path") {
        EXPECT_TRUE(o["default"].is_string());
      }
      if (o["name"] == "neighbours") {
        EXPECT_EQ(o["default"], 20);
      }
      if (o["name"] == "seed") {
        EXPECT_EQ(o["default"], 1);
      }
      if (o["name"] == "big-m") {
        EXPECT_EQ(o["default"].get<double>(), 300);
      }
      ++checked;
    }
  EXPECT_GT(checked, 10);
}

TEST(ServiceV2, ImportAndExportRoundTripAsTheCommandsDo) {
  Live live;
  auto c = live.client();
  const std::string dir = kSource + "/examples/roster/";
  const json body = {{"roster", testing::read_file(dir + "roster.csv")},
                     {"fleet", testing::read_file(dir + "fleet.csv")},
                     {"pairs", testing::read_file(dir + "pairs.csv")},
                     {"facility", "36.3895,139.0634"}};
  int status = 0;
  const json day = post_json(c, "/import", body, &status);
  ASSERT_EQ(status, 200) << day.dump();
  expect_conforms("/import", "post", 200, day);
  // The same day `nctd import` makes of the files.
  io::RosterRequest files;
  files.roster = dir + "roster.csv";
  files.fleet = dir + "fleet.csv";
  files.pairs = dir + "pairs.csv";
  files.facility = "36.3895,139.0634";
  json expected = io::instance_to_json(io::import_roster(files));
  EXPECT_EQ(day["name"], "roster");
  expected["name"] = "roster";
  EXPECT_EQ(day, expected);
  // Solved, then exported in every format.
  const json plan = post_json(c, "/solve", {{"instance", day}, {"options", {{"time-limit", 1}}}}, &status);
  ASSERT_EQ(status, 200) << plan.dump();
  const Instance inst = io::build_instance(io::parse_instance(day));
  const Evaluation ev = evaluate(inst, io::parse_solution(plan, inst));
  for (const std::string format : {"geojson", "csv", "vroom", "vrplib"}) {
    SCOPED_TRACE(format);
    json req = {{"instance", day}, {"format", format}};
    if (format == "geojson" || format == "csv") req["plan"] = plan;
    if (format == "vroom" || format == "vrplib") {
      // The pairs and the visiting restriction do not fit these formats: refused naming them, unless lossy.
      const json e = post_json(c, "/export", req, &status);
      EXPECT_EQ(status, 422);
      EXPECT_EQ(e["error"]["path"], "format");
      EXPECT_NE(e["error"]["message"].get<std::string>().find("incompatible pairs"), std::string::npos) << e.dump();
      EXPECT_NE(e["error"]["message"].get<std::string>().find("\"lossy\": true"), std::string::npos) << e.dump();
      req["lossy"] = true;
    }
    const auto r = c.Post("/export", req.dump(), "application/json");
    ASSERT_TRUE(r);
    ASSERT_EQ(r->status, 200) << r->body;
    if (format == "geojson") {
      EXPECT_EQ(r->get_header_value("Content-Type"), "application/geo+json");
      EXPECT_EQ(r->body, report::geojson_export(inst, ev));
    } else if (format == "csv") {
      EXPECT_EQ(r->body, report::schedule_csv(inst, ev));
      EXPECT_EQ(r->body.substr(0, r->body.find('\n')), report::kScheduleCsvHeader);
    } else if (format == "vroom") {
      EXPECT_TRUE(json::parse(r->body).contains("jobs"));
    } else {
      EXPECT_NE(r->body.find("TIME_WINDOW"), std::string::npos) << r->body.substr(0, 200);
    }
  }
  // Bad requests, each named by its field.
  const std::vector<std::pair<json, std::string>> bad = {
      {{{"roster", body["roster"]}, {"facility", "36.3895,139.0634"}}, "fleet"},
      {{{"roster", body["roster"]}, {"fleet", body["fleet"]}, {"facility", "x"}, {"direction", "up"}}, "direction"},
      {{{"roster", 3}, {"fleet", body["fleet"]}, {"facility", "36.3895,139.0634"}}, "roster"}};
  for (const auto& [b, field] : bad) {
    const json e = post_json(c, "/import", b, &status);
    EXPECT_EQ(status, 422) << e.dump();
    EXPECT_EQ(e["error"]["path"], field) << e.dump();
    expect_conforms("/import", "post", 422, e);
  }
  json e = post_json(c, "/export", {{"instance", day}, {"format", "pdf"}}, &status);
  EXPECT_EQ(status, 422);
  EXPECT_EQ(e["error"]["path"], "format");
  e = post_json(c, "/export", {{"instance", day}, {"format", "csv"}}, &status);
  EXPECT_EQ(status, 422);
  EXPECT_EQ(e["error"]["path"], "plan");
  e = post_json(c, "/export", {{"instance", day}, {"format", "vroom"}, {"plan", plan}}, &status);
  EXPECT_EQ(status, 422);
  EXPECT_EQ(e["error"]["path"], "plan");
  // A roster error names its file, line and column, as `nctd import` does.
  json broken = body;
  broken["roster"] = "id,pickup,arrive_by,task,lat,lng\nu1,25:99,09:00,1,36.3,139.1\n";
  e = post_json(c, "/import", broken, &status);
  EXPECT_EQ(status, 422);
  EXPECT_NE(e["error"]["message"].get<std::string>().find("roster.csv"), std::string::npos) << e.dump();
}

TEST(ServiceV2, TheOpenApiDocumentHasEveryEndpointAndTheRepliesConform) {
  Live live;
  auto c = live.client();
  const auto r = c.Get("/openapi.json");
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200);
  const json doc = json::parse(r->body);
  EXPECT_EQ(doc, service::openapi_document());
  EXPECT_EQ(doc["openapi"], "3.1.0");
  // Every endpoint the server answers, with its method, is in the document; and every operation the document
  // has is answered (not 404 or 405).
  const std::set<std::pair<std::string, std::string>> served = {
      {"/health", "get"}, {"/methods", "get"},   {"/openapi.json", "get"}, {"/check", "post"},  {"/evaluate", "post"},
      {"/solve", "post"}, {"/replan", "post"},   {"/report", "post"},      {"/import", "post"}, {"/export", "post"},
      {"/jobs", "post"},  {"/jobs/{id}", "get"}, {"/jobs/{id}", "delete"}};
  std::set<std::pair<std::string, std::string>> documented;
  for (const auto& [path, item] : doc["paths"].items())
    for (const char* m : {"get", "post", "put", "delete", "patch"})
      if (item.contains(m)) documented.insert({path, m});
  EXPECT_EQ(documented, served);
  // Every $ref resolves.
  std::function<void(const json&)> refs = [&](const json& j) {
    if (j.is_object() && j.contains("$ref")) {
      EXPECT_NO_THROW(testing::resolve_ref(j, doc)) << j.dump();
    }
    if (j.is_structured())
      for (const auto& v : j) refs(v);
  };
  refs(doc);
  // Real replies against their schemas.
  expect_conforms("/health", "get", 200, json::parse(c.Get("/health")->body));
  const json day = example("worked-example.json");
  int status = 0;
  json reply = post_json(c, "/check", day, &status);
  expect_conforms("/check", "post", status, reply);
  const json plan = post_json(c, "/solve", {{"instance", day}, {"options", {{"time-limit", 0.5}}}}, &status);
  EXPECT_EQ(status, 200);
  expect_conforms("/solve", "post", status, plan);
  reply = post_json(c, "/evaluate", {{"instance", day}, {"solution", plan}}, &status);
  expect_conforms("/evaluate", "post", status, reply);
  reply = post_json(c, "/replan",
                    {{"instance", day}, {"plan", plan}, {"now", "08:00"}, {"options", {{"time-limit", 0.5}}}}, &status);
  EXPECT_EQ(status, 200) << reply.dump();
  expect_conforms("/replan", "post", status, reply);
  const auto html = c.Post("/report", json{{"instance", day}, {"solution", plan}}.dump(), "application/json");
  EXPECT_EQ(html->status, 200);
  expect_conforms("/report", "post", 200, json(html->body), "text/html");
  reply = post_json(c, "/solve", {{"instance", day}, {"method", "nope"}}, &status);
  expect_conforms("/solve", "post", status, reply);
  EXPECT_EQ(status, 422);
  reply = post_json(c, "/solve", json::parse("{\"instance\": 1}"), &status);
  expect_conforms("/solve", "post", status, reply);
  const auto not_json = c.Post("/check", "{", "application/json");
  expect_conforms("/check", "post", not_json->status, json::parse(not_json->body));
}

// The learned methods through the binary, which registers them (the LibTorch plugin).
TEST(ServiceV2, LearnedMethodsRunAsJobsWithModelsNamedFromTheModelsDir) {
  Binary with({"--models-dir", kSource + "/models"});
  ASSERT_TRUE(with.started());
  auto c = with.client();
  const auto m = c.Get("/methods");
  ASSERT_TRUE(m);
  const json methods = json::parse(m->body);
  expect_conforms("/methods", "get", 200, methods);
  std::map<std::string, std::string> model_of;
  for (const json& e : methods["methods"])
    if (e.contains("models")) {
      EXPECT_EQ(e["available"], true) << e.dump();
      ASSERT_FALSE(e["models"].empty()) << e.dump();
      model_of[e["name"]] = e["models"][0];
    }
  EXPECT_EQ(model_of["model"], "maebashi-sim-20-d128");
  EXPECT_EQ(model_of.size(), 4u) << methods.dump().substr(0, 300);
  const json day = example("maebashi-sim-20-0001.json");
  std::vector<std::pair<std::string, std::string>> jobs;
  for (const auto& [method, model] : model_of) {
    json options = {{"model", model}, {"time-limit", 5}};
    if (method == "model")
      options["max-iterations"] = 5;
    else
      options["repair"] = true;  // the RL baselines apply Algorithm 3 only when asked (--repair)
    if (method == "am" || method == "amdkd") options["samples"] = 8;
    int status = 0;
    const json a = post_json(c, "/jobs", {{"instance", day}, {"method", method}, {"options", options}}, &status);
    ASSERT_EQ(status, 202) << method << ": " << a.dump();
    jobs.emplace_back(method, a["id"]);
  }
  for (const auto& [method, id] : jobs) {
    SCOPED_TRACE(method);
    const json view = wait_for_job(c, id, 60);
    expect_conforms("/jobs/{id}", "get", 200, view);
    if (view["status"] == "done" && (method == "model" || view["result"]["feasible"] == true)) {
      EXPECT_EQ(view["result"]["feasible"], true) << view.dump().substr(0, 600);
    } else if (view["status"] == "done") {
      // The RL baselines' decodings may hold no feasible plan of this day: then no plan, status no_solution,
      // and a note saying why (the method's own outcome, as `nctd solve` reports it).
      EXPECT_EQ(view["result"]["status"], "no_solution") << view.dump().substr(0, 600);
      EXPECT_NE(view["result"]["notes"].dump().find("no feasible plan"), std::string::npos) << view.dump();
    } else {
      EXPECT_EQ(view["status"], "failed") << view.dump().substr(0, 600);
      EXPECT_EQ(view["error"]["status"], 422) << view.dump();
    }
  }
  // Names only: a path, a traversal, an unknown name, a model of another method; each 422 at options.model.
  for (const std::string bad : {"../models/maebashi-sim-20-d128", "/etc/passwd", "..", "nope", "am-maebashi-sim-20"}) {
    int status = 0;
    const json e =
        post_json(c, "/solve", {{"instance", day}, {"method", "model"}, {"options", {{"model", bad}}}}, &status);
    EXPECT_EQ(status, 422) << bad << ": " << e.dump();
    EXPECT_EQ(e["error"]["path"], "options.model") << bad << ": " << e.dump();
  }
  int status = 0;
  json e = post_json(c, "/solve", {{"instance", day}, {"method", "model"}}, &status);
  EXPECT_EQ(status, 422);
  EXPECT_EQ(e["error"]["path"], "options.model");
  EXPECT_NE(e["error"]["message"].get<std::string>().find("maebashi-sim-20-d128"), std::string::npos) << e.dump();
  // Without --models-dir: listed unavailable, with the reason, and refused saying how to start the server.
  Binary without({});
  ASSERT_TRUE(without.started());
  auto w = without.client();
  const json listed = json::parse(w.Get("/methods")->body);  // kept: a range over a temporary's member dangles
  for (const json& entry : listed["methods"])
    if (entry["name"] == "model") {
      EXPECT_EQ(entry["available"], false);
      EXPECT_NE(entry["unavailable_reason"].get<std::string>().find("--models-dir"), std::string::npos);
    }
  e = post_json(w, "/solve", {{"instance", day}, {"method", "model"}, {"options", {{"model", "maebashi-sim-20-d128"}}}},
                &status);
  EXPECT_EQ(status, 422);
  EXPECT_EQ(e["error"]["path"], "method");
  EXPECT_NE(e["error"]["message"].get<std::string>().find("--models-dir"), std::string::npos) << e.dump();
}

}  // namespace
}  // namespace nctd
