#include "learn/label_set.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>

#include "core/errors.h"
#include "core/evaluator.h"
#include "io/build_instance.h"
#include "io/files.h"
#include "io/instance_json.h"
#include "io/json_fields.h"
#include "io/json_text.h"
#include "learn/sequence.h"

namespace nctd::learn {

using io::path_index;
using io::path_key;
using nlohmann::json;
using nlohmann::ordered_json;

namespace {

// The same error with its JSON path under `parent` ("users[3]" ->
// "instance.users[3]").
InputError under(const InputError& e, const std::string& parent) {
  std::string rule = e.what();
  if (!e.path().empty()) rule = rule.substr(e.path().size() + 2);
  return InputError(path_key(parent, e.path()), rule);
}

ordered_json source_json(const LabelSource& s) {
  if (s.kind == LabelSource::Kind::Files) return {{"kind", "files"}, {"count", s.count}};
  return {{"kind", "generated"},
          {"family", s.family},
          {"users", s.users},
          {"count", s.count},
          {"first_seed", s.first_seed},
          {"vehicles", s.vehicles ? ordered_json(*s.vehicles) : ordered_json(nullptr)},
          {"side_km", s.side_km ? ordered_json(io::number_value(*s.side_km)) : ordered_json(nullptr)}};
}

ordered_json header_json(const LabelSetHeader& h) {
  return {{"format", kLabelSetFormat},
          {"source", source_json(h.source)},
          {"labeller", {{"method", h.labeller.method}, {"options", ordered_json(h.labeller.options)}}},
          {"route_order", route_order_name(h.route_order)},
          {"nctd_version", h.nctd_version},
          {"shard", h.shard ? ordered_json(h.shard->text()) : ordered_json(nullptr)}};
}

uint64_t read_seed(const json& j, const std::string& path) {
  if (!j.is_number_unsigned() && !(j.is_number_integer() && j.get<int64_t>() >= 0))
    throw InputError(path, "expected a non-negative integer, got " + io::describe(j));
  return j.get<uint64_t>();
}

int read_positive(const json& j, const std::string& path) {
  const int v = io::read_int(j, path);
  if (v < 1) throw InputError(path, "must be at least 1, got " + std::to_string(v));
  return v;
}

LabelSource parse_source(const json& j) {
  const io::ObjectReader kind_only(j, "source",
                                   {"kind", "count", "family", "users", "first_seed", "vehicles", "side_km"});
  const std::string kind = io::read_string(kind_only.require("kind"), "source.kind");
  LabelSource s;
  if (kind == "files") {
    const io::ObjectReader obj(j, "source", {"kind", "count"});
    s.kind = LabelSource::Kind::Files;
    s.count = read_positive(obj.require("count"), "source.count");
    return s;
  }
  if (kind != "generated") throw InputError("source.kind", "expected \"generated\" or \"files\", got \"" + kind + "\"");
  const io::ObjectReader& obj = kind_only;
  s.kind = LabelSource::Kind::Generated;
  s.family = io::read_string(obj.require("family"), "source.family");
  s.users = read_positive(obj.require("users"), "source.users");
  s.count = read_positive(obj.require("count"), "source.count");
  s.first_seed = read_seed(obj.require("first_seed"), "source.first_seed");
  if (const json& v = obj.require("vehicles"); !v.is_null()) s.vehicles = read_positive(v, "source.vehicles");
  if (const json& v = obj.require("side_km"); !v.is_null()) s.side_km = io::read_number(v, "source.side_km");
  return s;
}

// User and vehicle ids of a spec, for the records' routes.
struct IdIndex {
  explicit IdIndex(const InstanceSpec& spec) {
    for (size_t i = 0; i < spec.users.size(); ++i) users.emplace(spec.users[i].id, static_cast<int>(i) + 1);
    for (size_t k = 0; k < spec.vehicles.size(); ++k) vehicles.emplace(spec.vehicles[k].id, static_cast<int>(k));
  }
  std::map<std::string, int> users, vehicles;
};

std::vector<Route> parse_routes(const json& j, const IdIndex& ids) {
  const json& routes = io::expect_array(j, "routes");
  std::vector<Route> out;
  for (size_t r = 0; r < routes.size(); ++r) {
    const std::string path = path_index("routes", r);
    const io::ObjectReader obj(routes[r], path, {"vehicle", "users"});
    Route route;
    const std::string vehicle = io::read_string(obj.require("vehicle"), obj.path_of("vehicle"));
    auto k = ids.vehicles.find(vehicle);
    if (k == ids.vehicles.end()) throw InputError(obj.path_of("vehicle"), "unknown vehicle id \"" + vehicle + "\"");
    route.vehicle = k->second;
    const std::string upath = obj.path_of("users");
    const json& users = io::expect_array(obj.require("users"), upath);
    for (size_t p = 0; p < users.size(); ++p) {
      const std::string id = io::read_string(users[p], path_index(upath, p));
      auto u = ids.users.find(id);
      if (u == ids.users.end()) throw InputError(path_index(upath, p), "unknown user id \"" + id + "\"");
      route.users.push_back(u->second);
    }
    out.push_back(std::move(route));
  }
  return out;
}

std::vector<int> parse_sequence(const json& j) {
  const json& items = io::expect_array(j, "sequence");
  std::vector<int> out;
  for (size_t p = 0; p < items.size(); ++p) out.push_back(io::read_int(items[p], path_index("sequence", p)));
  return out;
}

LabelObjective parse_objective(const json& j) {
  const io::ObjectReader obj(j, "objective", {"mean_ot", "max_ot", "ot", "weighted"});
  LabelObjective o;
  o.mean_ot = io::read_number(obj.require("mean_ot"), "objective.mean_ot");
  o.max_ot = io::read_number(obj.require("max_ot"), "objective.max_ot");
  o.ot = io::read_number(obj.require("ot"), "objective.ot");
  o.weighted = io::read_number(obj.require("weighted"), "objective.weighted");
  return o;
}

bool has_plan_status(Status s) { return s == Status::Feasible || s == Status::Optimal; }

void check_figure(const std::string& path, double recorded, double evaluated) {
  if (std::fabs(recorded - evaluated) > 1e-9 * std::max(1.0, std::fabs(evaluated)))
    throw InputError(path, "recorded " + json(recorded).dump() + ", the evaluator gives " + json(evaluated).dump());
}

// The first difference between two JSON values, by dotted path.
std::optional<HeaderDifference> first_difference(const ordered_json& a, const ordered_json& b,
                                                 const std::string& path) {
  if (a.is_object() && b.is_object()) {
    for (const auto& [key, value] : a.items()) {
      if (!b.contains(key)) return HeaderDifference{path_key(path, key), value.dump(), "absent"};
      if (auto d = first_difference(value, b.at(key), path_key(path, key))) return d;
    }
    for (const auto& [key, value] : b.items())
      if (!a.contains(key)) return HeaderDifference{path_key(path, key), "absent", value.dump()};
    return std::nullopt;
  }
  if (a == b) return std::nullopt;
  return HeaderDifference{path, a.dump(), b.dump()};
}

}  // namespace

std::vector<int> shard_indices(const LabelSetHeader& header) {
  std::vector<int> out;
  for (int i = 0; i < header.source.count; ++i)
    if (!header.shard || header.shard->holds(i)) out.push_back(i);
  return out;
}

std::string header_line(const LabelSetHeader& header) { return header_json(header).dump() + "\n"; }

std::string record_line(const LabelRecord& r) {
  ordered_json j;
  j["index"] = r.index;
  j["name"] = r.name;
  j["status"] = to_string(r.status);
  if (r.objective)
    j["objective"] = {{"mean_ot", io::number_value(r.objective->mean_ot)},
                      {"max_ot", io::number_value(r.objective->max_ot)},
                      {"ot", io::number_value(r.objective->ot)},
                      {"weighted", io::number_value(r.objective->weighted)}};
  else
    j["objective"] = nullptr;
  if (r.routes) {
    ordered_json routes = ordered_json::array();
    for (const Route& route : *r.routes) {
      ordered_json users = ordered_json::array();
      for (int u : route.users) users.push_back(r.instance.users.at(static_cast<size_t>(u) - 1).id);
      routes.push_back(
          {{"vehicle", r.instance.vehicles.at(static_cast<size_t>(route.vehicle)).id}, {"users", std::move(users)}});
    }
    j["routes"] = std::move(routes);
  } else {
    j["routes"] = nullptr;
  }
  j["sequence"] = r.sequence ? ordered_json(*r.sequence) : ordered_json(nullptr);
  if (!r.note.empty()) j["note"] = r.note;
  j["runtime_ms"] = io::number_value(r.runtime_ms);
  j["seed"] = r.seed ? ordered_json(*r.seed) : ordered_json(nullptr);
  j["instance"] = ordered_json(io::instance_to_json(r.instance));
  return j.dump() + "\n";
}

LabelSetHeader parse_header(const json& j) {
  io::check_format(j, kLabelSetFormat);
  const io::ObjectReader top(j, "", {"format", "source", "labeller", "route_order", "nctd_version", "shard"});
  LabelSetHeader h;
  h.source = parse_source(top.require("source"));
  const io::ObjectReader labeller(top.require("labeller"), "labeller", {"method", "options"});
  h.labeller.method = io::read_string(labeller.require("method"), "labeller.method");
  const json& options = labeller.require("options");
  if (!options.is_object()) throw InputError("labeller.options", "expected an object, got " + io::describe(options));
  h.labeller.options = options;
  h.route_order = RouteOrder::PlanVehicles;  // sets written before the canonical order
  if (const json* order = top.find("route_order")) {
    const std::string name = io::read_string(*order, "route_order");
    const auto parsed = parse_route_order(name);
    if (!parsed)
      throw InputError("route_order", "expected \"first-pickup\" or \"plan-vehicles\", got \"" + name + "\"");
    h.route_order = *parsed;
  }
  h.nctd_version = io::read_string(top.require("nctd_version"), "nctd_version");
  if (const json& shard = top.require("shard"); !shard.is_null()) {
    h.shard = parse_shard(io::read_string(shard, "shard"), "shard");
    if (h.shard->n > h.source.count)
      throw InputError("shard",
                       h.shard->text() + " has more shards than the " + std::to_string(h.source.count) + " instances");
  }
  return h;
}

LabelRecord parse_record(const json& j) {
  const io::ObjectReader obj(
      j, "", {"index", "name", "status", "objective", "routes", "sequence", "note", "runtime_ms", "seed", "instance"});
  LabelRecord r;
  r.index = io::read_int(obj.require("index"), "index");
  if (r.index < 0) throw InputError("index", "must be at least 0, got " + std::to_string(r.index));
  r.name = io::read_string(obj.require("name"), "name");
  const std::string status = io::read_string(obj.require("status"), "status");
  const auto parsed = parse_status(status);
  if (!parsed || !(has_plan_status(*parsed) || *parsed == Status::NoSolution || *parsed == Status::Infeasible))
    throw InputError("status", "expected feasible, optimal, no_solution or infeasible, got \"" + status + "\"");
  r.status = *parsed;
  try {
    r.instance = io::parse_instance(obj.require("instance"));
  } catch (const InputError& e) {
    throw under(e, "instance");
  }
  const json& objective = obj.require("objective");
  const json& routes = obj.require("routes");
  const json& sequence = obj.require("sequence");
  if (has_plan_status(r.status)) {
    if (objective.is_null() || routes.is_null())
      throw InputError(objective.is_null() ? "objective" : "routes", "required with status " + status);
    r.objective = parse_objective(objective);
    r.routes = parse_routes(routes, IdIndex(r.instance));
    if (!sequence.is_null()) r.sequence = parse_sequence(sequence);
  } else {
    for (const auto& [key, value] :
         {std::pair<const char*, const json*>{"objective", &objective}, {"routes", &routes}, {"sequence", &sequence}})
      if (!value->is_null()) throw InputError(key, "must be null with status " + status + " (no plan)");
  }
  if (const json* v = obj.find("note")) r.note = io::read_string(*v, "note");
  r.runtime_ms = io::read_number(obj.require("runtime_ms"), "runtime_ms");
  if (const json& v = obj.require("seed"); !v.is_null()) r.seed = read_seed(v, "seed");
  return r;
}

void validate_record(const LabelRecord& r) {
  Instance inst = [&] {
    try {
      return io::build_instance(r.instance);
    } catch (const InputError& e) {
      throw under(e, "instance");
    }
  }();
  if (r.name != inst.name()) throw InputError("name", "\"" + r.name + "\" but the instance is \"" + inst.name() + "\"");
  if (!r.has_plan()) return;
  Solution plan;
  plan.routes = *r.routes;
  const Evaluation ev = evaluate(inst, plan);
  if (!ev.feasible)
    throw InputError("routes", std::string("the plan is infeasible: ") + to_string(ev.violations.front().kind) + ": " +
                                   ev.violations.front().detail);
  check_figure("objective.mean_ot", r.objective->mean_ot, ev.mean_ot);
  check_figure("objective.max_ot", r.objective->max_ot, ev.max_ot);
  check_figure("objective.ot", r.objective->ot, ev.ot);
  check_figure("objective.weighted", r.objective->weighted, ev.objective);
  if (!r.sequence) return;
  const Solution decoded = sequence_to_plan(inst, *r.sequence);
  if (decoded.routes != *r.routes)
    throw InputError("sequence",
                     "does not give the record's routes (route r of the sequence must be routes[r] on "
                     "the r-th vehicle)");
}

std::optional<HeaderDifference> header_difference(const LabelSetHeader& here, const LabelSetHeader& there,
                                                  bool ignore_shard) {
  ordered_json a = header_json(here), b = header_json(there);
  if (ignore_shard) {
    a.erase("shard");
    b.erase("shard");
  }
  return first_difference(a, b, "");
}

LabelSet read_label_set(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "cannot open the label set");
  LabelSet set;
  std::string line;
  size_t line_no = 0;
  std::vector<int> expected;
  auto where = [&] { return path + " line " + std::to_string(line_no); };
  while (std::getline(in, line)) {
    ++line_no;
    if (in.eof()) throw InputError(where(), "the last line is not terminated by a newline (a truncated file?)");
    try {
      const json j = io::parse_json_text(line);
      if (line_no == 1) {
        set.header = parse_header(j);
        expected = shard_indices(set.header);
        continue;
      }
      LabelRecord r = parse_record(j);
      const size_t k = set.records.size();
      if (k >= expected.size() || r.index != expected[k])
        throw InputError("index", k >= expected.size()
                                      ? "one record more than the " + std::to_string(expected.size()) +
                                            " the header's source and shard hold"
                                      : "expected " + std::to_string(expected[k]) + ", got " + std::to_string(r.index) +
                                            " (a finished set lists every index of its shard once, ascending)");
      validate_record(r);
      set.records.push_back(std::move(r));
    } catch (const InputError& e) {
      throw io::in_file(e, where());
    }
  }
  if (line_no == 0) throw InputError(path, "empty file; expected a " + std::string(kLabelSetFormat) + " header line");
  if (set.records.size() != expected.size())
    throw InputError(path, "holds " + std::to_string(set.records.size()) + " of the " +
                               std::to_string(expected.size()) + " records its header promises (index " +
                               std::to_string(expected[set.records.size()]) +
                               " is the first missing): not a finished label set");
  return set;
}

std::string label_set_text(const LabelSet& set) {
  const std::vector<int> expected = shard_indices(set.header);
  if (set.records.size() != expected.size())
    throw InputError(
        "records", std::to_string(set.records.size()) + " records for " + std::to_string(expected.size()) + " indices");
  std::string text = header_line(set.header);
  for (size_t k = 0; k < expected.size(); ++k) {
    if (set.records[k].index != expected[k])
      throw InputError(path_index("records", k),
                       "index " + std::to_string(set.records[k].index) + ", expected " + std::to_string(expected[k]));
    text += record_line(set.records[k]);
  }
  return text;
}

}  // namespace nctd::learn
