#include "experiment/config.h"

#include <algorithm>
#include <filesystem>
#include <limits>
#include <set>

#include "core/errors.h"
#include "engine/registry.h"
#include "engine/solve.h"
#include "gen/generate.h"
#include "io/build_instance.h"
#include "io/files.h"
#include "io/instance_json.h"
#include "io/json_fields.h"
#include "io/json_text.h"
#include "io/vrptw.h"

namespace nctd::experiment {

namespace {

using nlohmann::json;

// A JSON value as the text the CLI would have been given, so that parse_option checks it exactly as there.
std::string option_text(const json& v, const std::string& path) {
  if (v.is_string()) return v.get<std::string>();
  if (v.is_number_integer()) return v.dump();
  if (v.is_number_float()) {
    const double d = v.get<double>();
    return json(d).dump();
  }
  throw InputError(path, "an option value is a number or a string (flags: true / false), got " + io::describe(v));
}

MethodEntry parse_method(const json& j, const std::string& path) {
  io::ObjectReader r(j, path, {"label", "method", "options", "runs"});
  MethodEntry m;
  m.method = io::read_string(r.require("method"), r.path_of("method"));
  const engine::MethodInfo* info = nullptr;
  try {
    info = &engine::find_method(m.method);
  } catch (const InputError& e) {
    throw InputError(r.path_of("method"), e.what());
  }
  m.label = r.has("label") ? io::read_string(r.require("label"), r.path_of("label")) : m.method;
  if (m.label.empty() || m.label.find_first_of(",\n\"|") != std::string::npos)
    throw InputError(r.path_of("label"), "a non-empty name without commas, quotes, bars or newlines");
  if (r.has("runs")) {
    m.runs = io::read_int(r.require("runs"), r.path_of("runs"));
    if (m.runs < 1 || m.runs > 1000) throw InputError(r.path_of("runs"), "1..1000");
  }
  if (const json* o = r.find("options")) {
    if (!o->is_object()) throw InputError(r.path_of("options"), "an object expected, got " + io::describe(*o));
    const std::string opath = r.path_of("options");
    for (auto it = o->begin(); it != o->end(); ++it) {
      const std::string field = io::path_key(opath, it.key());
      const engine::OptionSpec* spec = engine::find_option(it.key());
      if (!spec) throw InputError(field, "no such option (nctd solve --help lists them)");
      if (!info->reads(it.key())) throw InputError(field, "method " + m.method + " does not read it");
      if (it.key() == "warm-start" || it.key() == "export" || it.key() == "export-lp" || it.key() == "front")
        throw InputError(field, "names one file, but a campaign solves many days");
      engine::OptionValue value;
      if (spec->type == engine::OptionType::Flag) {
        if (!it.value().is_boolean()) throw InputError(field, "a flag is true or false");
        if (!it.value().get<bool>()) continue;
        value = true;
      } else {
        try {
          value = engine::parse_option(*spec, option_text(it.value(), field));
        } catch (const InputError& e) {
          throw InputError(field, e.what());
        }
      }
      m.options.set(it.key(), value);
    }
    m.options_json = *o;
  }
  m.seed = m.options.seed("seed", 1);
  if (m.runs > 1 && !info->reads("seed"))
    throw InputError(r.path_of("runs"), "method " + m.method + " takes no seed: its runs would all be the same");
  // Run r solves with seed + r: the last, seed + runs - 1, must not wrap past 2^64 - 1 (review of issue 31).
  if (m.runs > 1 && m.seed > std::numeric_limits<uint64_t>::max() - static_cast<uint64_t>(m.runs - 1))
    throw InputError(io::path_key(r.path_of("options"), "seed"),
                     "seed + runs - 1 must be at most 18446744073709551615 (seeds do not wrap), got seed " +
                         std::to_string(m.seed) + " with runs " + std::to_string(m.runs));
  engine::SolveRequest probe;
  probe.method = m.method;
  probe.options = m.options;
  try {
    engine::validate_request(probe);
  } catch (const InputError& e) {
    throw InputError(path, e.what());
  }
  return m;
}

SetEntry parse_set(const json& j, const std::string& path) {
  io::ObjectReader r(
      j, path,
      {"family", "users", "count", "first_seed", "vehicles", "dir", "label", "format", "distances", "objective"});
  SetEntry s;
  auto choice = [&](const char* key, std::initializer_list<const char*> allowed, std::string& into) {
    if (!r.has(key)) return;
    into = io::read_string(r.require(key), r.path_of(key));
    std::string list;
    for (const char* a : allowed) {
      if (into == a) return;
      list += (list.empty() ? "" : ", ") + std::string(a);
    }
    throw InputError(r.path_of(key), "\"" + into + "\" is not one of " + list);
  };
  choice("format", {"nctd", "solomon", "vrplib"}, s.format);
  choice("distances", {"file", "exact", "dimacs"}, s.distances);
  choice("objective", {"distance", "vehicles-distance"}, s.objective);
  if (s.format == "nctd")
    for (const char* k : {"distances", "objective"})
      if (r.has(k)) throw InputError(r.path_of(k), "applies to a dir of VRPTW files (\"format\": solomon or vrplib)");
  if (r.has("dir")) {
    for (const char* k : {"family", "users", "count", "first_seed", "vehicles"})
      if (r.has(k)) throw InputError(r.path_of(k), "a set is generated (family, users, ...) or a dir, not both");
    s.dir = io::read_string(r.require("dir"), r.path_of("dir"));
    std::error_code ec;
    if (!std::filesystem::is_directory(s.dir, ec)) throw InputError(r.path_of("dir"), s.dir + " is not a directory");
    s.label = std::filesystem::path(s.dir).filename().string();
    if (s.label.empty()) s.label = s.dir;
  } else {
    if (r.has("format")) throw InputError(r.path_of("format"), "applies to a dir of files");
    s.family = io::read_string(r.require("family"), r.path_of("family"));
    if (!gen::parse_family(s.family))
      throw InputError(r.path_of("family"), std::string("unknown family (") + gen::kFamilyNames + ")");
    s.users = io::read_int(r.require("users"), r.path_of("users"));
    s.count = io::read_int(r.require("count"), r.path_of("count"));
    if (s.users < 1) throw InputError(r.path_of("users"), "at least 1");
    if (s.count < 1 || s.count > 100000) throw InputError(r.path_of("count"), "1..100000");
    if (r.has("first_seed")) {
      const json& v = r.require("first_seed");
      if (!v.is_number_unsigned()) throw InputError(r.path_of("first_seed"), "a non-negative integer");
      s.first_seed = v.get<uint64_t>();
      // The last seed, first_seed + count - 1, must not wrap past 2^64 - 1 (to 0, 1, ...), as generate and label
      // refuse it.
      if (s.first_seed > std::numeric_limits<uint64_t>::max() - static_cast<uint64_t>(s.count - 1))
        throw InputError(r.path_of("first_seed"),
                         "first_seed + count - 1 must be at most 18446744073709551615 (seeds "
                         "do not wrap), got first_seed " +
                             std::to_string(s.first_seed) + " with count " + std::to_string(s.count));
    }
    if (r.has("vehicles")) {
      s.vehicles = io::read_int(r.require("vehicles"), r.path_of("vehicles"));
      if (*s.vehicles < 1) throw InputError(r.path_of("vehicles"), "at least 1");
    }
    s.label = s.family + "-" + std::to_string(s.users);
  }
  if (r.has("label")) s.label = io::read_string(r.require("label"), r.path_of("label"));
  return s;
}

json canonical_of(const Config& c) {
  json methods = json::array(), sets = json::array();
  for (const MethodEntry& m : c.methods)
    methods.push_back({{"label", m.label}, {"method", m.method}, {"options", m.options_json}, {"runs", m.runs}});
  for (const SetEntry& s : c.sets) {
    if (!s.dir.empty() && s.format == "nctd")
      sets.push_back({{"dir", s.dir}, {"label", s.label}});
    else if (!s.dir.empty())  // the import's settings decide the days, so a rerun must keep them
      sets.push_back({{"dir", s.dir},
                      {"label", s.label},
                      {"format", s.format},
                      {"distances", s.distances},
                      {"objective", s.objective}});
    else
      sets.push_back({{"family", s.family},
                      {"users", s.users},
                      {"count", s.count},
                      {"first_seed", s.first_seed},
                      {"vehicles", s.vehicles ? json(*s.vehicles) : json(nullptr)},
                      {"label", s.label}});
  }
  json out = {{"format", kConfigFormat}, {"name", c.name}, {"methods", methods}, {"sets", sets}};
  if (!c.bks.empty()) out["bks"] = c.bks;  // absent when not given: older campaigns' databases still match
  return out;
}

// The set's files: *.json days, Solomon's *.txt (any case: Gehring-Homberger's are .TXT), VRPLIB's *.vrptw / *.vrp.
std::vector<std::string> instance_files(const std::string& dir, const std::string& format) {
  std::vector<std::string> files;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    std::string ext = e.path().extension().string();
    for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    const bool wanted = format == "nctd"      ? ext == ".json"
                        : format == "solomon" ? ext == ".txt"
                                              : ext == ".vrptw" || ext == ".vrp";
    if (e.is_regular_file() && wanted) files.push_back(e.path().string());
  }
  std::sort(files.begin(), files.end());
  return files;
}

}  // namespace

Config parse_config(const json& j) {
  io::check_format(j, kConfigFormat);
  io::ObjectReader r(j, "", {"format", "name", "methods", "sets", "bks"});
  Config c;
  c.name = io::read_string(r.require("name"), "name");
  const json& methods = io::expect_array(r.require("methods"), "methods");
  const json& sets = io::expect_array(r.require("sets"), "sets");
  if (methods.empty()) throw InputError("methods", "at least one method");
  if (sets.empty()) throw InputError("sets", "at least one test set");
  std::set<std::string> labels;
  for (size_t i = 0; i < methods.size(); ++i) {
    c.methods.push_back(parse_method(methods[i], io::path_index("methods", i)));
    if (!labels.insert(c.methods.back().label).second)
      throw InputError(io::path_index("methods", i) + ".label",
                       "\"" + c.methods.back().label + "\" names two methods; give each its own label");
  }
  for (size_t i = 0; i < sets.size(); ++i) c.sets.push_back(parse_set(sets[i], io::path_index("sets", i)));
  if (r.has("bks")) {
    c.bks = io::read_string(r.require("bks"), "bks");
    std::error_code ec;
    if (!std::filesystem::is_regular_file(c.bks, ec)) throw InputError("bks", c.bks + " is not a file");
  }
  c.canonical = canonical_of(c);
  return c;
}

Config read_config(const std::string& path) {
  json j;
  try {
    j = io::parse_json_text(io::read_text_file(path));
  } catch (const InputError& e) {
    throw InputError(path, e.what());
  }
  try {
    return parse_config(j);
  } catch (const InputError& e) {
    throw InputError(path, e.what());
  }
}

std::vector<CampaignInstance> load_instances(const Config& config) {
  std::vector<CampaignInstance> out;
  std::set<std::string> names;
  auto add = [&](int set, Instance inst) {
    std::string name = inst.name();
    if (!names.insert(name).second)
      throw InputError(io::path_index("sets", static_cast<size_t>(set)),
                       "instance " + name + " is in two sets (cells are keyed by the instance's name)");
    out.push_back({set, std::move(name), std::move(inst)});
  };
  for (size_t s = 0; s < config.sets.size(); ++s) {
    const SetEntry& e = config.sets[s];
    if (!e.dir.empty()) {
      const std::vector<std::string> files = instance_files(e.dir, e.format);
      if (files.empty())
        throw InputError(io::path_index("sets", s) + ".dir", e.dir + " holds no " +
                                                                 (e.format == "nctd"      ? "*.json day"
                                                                  : e.format == "solomon" ? "*.txt file"
                                                                                          : "*.vrptw file"));
      for (const std::string& f : files) {
        if (e.format == "nctd") {
          add(static_cast<int>(s), io::load_instance(f));
          continue;
        }
        io::VrptwRequest v;
        v.path = f;
        v.format = e.format == "solomon" ? io::VrptwFormat::Solomon : io::VrptwFormat::Vrplib;
        v.distances = e.distances == "exact"    ? io::VrptwDistances::Exact
                      : e.distances == "dimacs" ? io::VrptwDistances::Dimacs
                                                : io::VrptwDistances::File;
        v.objective = e.objective == "vehicles-distance" ? io::VrptwObjective::VehiclesThenDistance
                                                         : io::VrptwObjective::Distance;
        add(static_cast<int>(s), io::build_instance(io::import_vrptw(v)));
      }
    } else {
      for (int i = 0; i < e.count; ++i) {
        gen::GenerateOptions g;
        g.family = *gen::parse_family(e.family);
        g.users = e.users;
        g.seed = e.first_seed + static_cast<uint64_t>(i);
        g.vehicles = e.vehicles;
        add(static_cast<int>(s), io::build_instance(gen::generate(g)));
      }
    }
  }
  return out;
}

std::vector<Cell> enumerate_cells(const Config& config, int instances) {
  std::vector<Cell> cells;
  for (int i = 0; i < instances; ++i)
    for (size_t m = 0; m < config.methods.size(); ++m)
      for (int r = 0; r < config.methods[m].runs; ++r)
        cells.push_back({static_cast<int>(cells.size()), static_cast<int>(m), i, r});
  return cells;
}

}  // namespace nctd::experiment
