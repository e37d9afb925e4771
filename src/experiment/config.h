#pragma once
// An experiment campaign's configuration, "nctd-experiment/1" (JSON; files in
// experiments/, docs/EXPERIMENTS.md): which methods, with which options and
// how many runs, on which test sets. The campaign is the cross product:
// one cell per (method, instance, run); run r of a method uses seed + r (the
// paper's protocol: stochastic methods run several times, the best counts).
//
//   {"format": "nctd-experiment/1", "name": "paper-small",
//    "methods": [{"label": "search-1s", "method": "search", "options": {"time-limit": 1}},
//                {"label": "model", "method": "model", "runs": 5,
//                 "options": {"model": "models/maebashi-sim-20-d128"}}],
//    "sets": [{"family": "maebashi-sim", "users": 20, "count": 10, "first_seed": 1},
//             {"dir": "data/some-days"},
//             {"dir": "data/vrptw/solomon", "format": "solomon", "distances": "dimacs"}],
//    "bks": "data/vrptw/solomon/bks.csv"}
//
// Options are the registry's (engine/registry.cpp) and are checked exactly as
// `nctd solve` checks them; a value may be a JSON number, string or boolean.
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "core/instance.h"
#include "engine/options.h"

namespace nctd::experiment {

inline constexpr const char* kConfigFormat = "nctd-experiment/1";

struct MethodEntry {
  std::string label;   // the name in the tables (unique)
  std::string method;  // a registered engine method
  engine::OptionValues options;
  nlohmann::json options_json = nlohmann::json::object();  // as given (what the store records)
  int runs = 1;
  uint64_t seed = 1;  // run r: seed + r
};

struct SetEntry {
  // Generated: family, users, count, first_seed (instance i: seed first_seed + i), vehicles.
  std::string family;
  int users = 0, count = 0;
  uint64_t first_seed = 1;
  std::optional<int> vehicles;
  // Or a directory of instance files (*.json, in name order), relative to the working directory.
  std::string dir;
  // The files' format (issue 16, docs/VRPTW.md): "nctd" (*.json days), "solomon" (*.txt, any case) or
  // "vrplib" (*.vrptw, *.vrp), imported as `nctd import --format` does with these distances ("file",
  // "exact", "dimacs") and objective ("distance", "vehicles-distance").
  std::string format = "nctd";
  std::string distances = "file";
  std::string objective = "distance";
  std::string label;  // "maebashi-sim-20" or the directory's name, unless given
};

struct Config {
  std::string name;
  std::vector<MethodEntry> methods;
  std::vector<SetEntry> sets;
  // Optional: a best-known CSV (set,instance,vehicles,bks,convention), relative to the working directory; the
  // report then prints each plan's distance against it (experiment/report.h, bks_rows).
  std::string bks;
  nlohmann::json canonical;  // the parsed configuration, normalised: what resuming and merging compare
};

// InputError naming the JSON path (e.g. "methods[1].options.time-limit") for
// anything malformed: unknown keys, an unknown method, an option the method
// does not read, a bad value, duplicate labels.
Config parse_config(const nlohmann::json& j);
Config read_config(const std::string& path);

// One instance of a campaign.
struct CampaignInstance {
  int set = 0;  // index into Config::sets
  std::string name;
  Instance instance;
};
// Every instance of every set, in order (generated, or read from the files).
// InputError for an instance name that appears twice (cells are keyed by it).
std::vector<CampaignInstance> load_instances(const Config& config);

// A cell: method m on instance i, run r; cells are enumerated instance by
// instance, method by method, run by run (the order shards are cut in).
struct Cell {
  int index = 0;
  int method = 0, instance = 0, run = 0;
};
std::vector<Cell> enumerate_cells(const Config& config, int instances);

}  // namespace nctd::experiment
