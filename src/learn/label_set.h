#pragma once
// The labelled-set file, "nctd-labels/1" (docs/LABELS.md): JSON Lines, one
// header object on the first line, then one record per instance. A record
// holds the whole instance (a set is self-contained), the labeller's best
// plan as routes and as the visiting sequence of SPEC §4 (learn/sequence.h),
// and the evaluator's objective of that plan. Every line is written by
// header_line / record_line, so equal content gives equal bytes: a set made
// in shards and merged is byte-identical to one made in one run (runtime_ms
// aside, which is a measurement).
//
// Reading is in two steps: parse_* checks the structure (types, unknown
// keys, ids) and names the JSON path; validate_record checks the meaning
// (the instance is valid, the plan is feasible and has the recorded
// objective, the sequence is the plan's). read_label_set does both, for
// every record of a finished file.
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/instance.h"
#include "core/shard.h"
#include "core/solution.h"
#include "core/status.h"
#include "learn/sequence.h"

namespace nctd::learn {

inline constexpr const char* kLabelSetFormat = "nctd-labels/1";

// Where the instances come from. Generated: instance i is gen::generate with
// seed first_seed + i (as `nctd generate --count`), so the header alone
// determines them. Files: instance i is the i-th file given.
struct LabelSource {
  enum class Kind { Generated, Files };
  Kind kind = Kind::Generated;
  int count = 0;
  // Generated only.
  std::string family;             // gen::family_name
  int users = 0;                  // N
  uint64_t first_seed = 1;        // instance i: seed first_seed + i
  std::optional<int> vehicles;    // nullopt: the generator's default (paper table)
  std::optional<double> side_km;  // uniform only
  bool operator==(const LabelSource&) const = default;
};

// Shards of a labelling run (core/shard.h).
using nctd::parse_shard;
using nctd::Shard;

struct LabellerSettings {
  std::string method;  // an engine method: "search" or "milp"
  // Every option the labeller read, with the value it used (given or
  // default; null: none, e.g. no time limit), keyed by the registry's names.
  nlohmann::json options = nlohmann::json::object();
  bool operator==(const LabellerSettings&) const = default;
};

struct LabelSetHeader {
  LabelSource source;
  LabellerSettings labeller;
  // How each record's routes are ordered in its sequence (learn/sequence.h).
  // Sets written before the field existed read as PlanVehicles.
  RouteOrder route_order = RouteOrder::FirstPickup;
  std::string nctd_version;
  std::optional<Shard> shard;  // nullopt: the whole set
  bool operator==(const LabelSetHeader&) const = default;
};

// The evaluator's figures of a label's plan (SPEC §3), with the instance's weights.
struct LabelObjective {
  double mean_ot = 0, max_ot = 0, ot = 0, weighted = 0;
  bool operator==(const LabelObjective&) const = default;
};

struct LabelRecord {
  int index = 0;  // position in the set, 0-based
  std::string name;
  InstanceSpec instance;
  Status status = Status::NoSolution;  // feasible / optimal with a plan; no_solution / infeasible without
  // With a plan (status feasible or optimal): its objective and routes (route
  // r on vehicle r when there is a sequence). Without: both absent.
  std::optional<LabelObjective> objective;
  std::optional<std::vector<Route>> routes;
  // The plan as one visiting sequence; nullopt without a plan, or when its
  // routes cannot be put on vehicles 0..R-1 (note says why).
  std::optional<std::vector<int>> sequence;
  std::string note;              // "" when there is nothing to explain
  double runtime_ms = 0;         // the labeller's wall clock for this instance
  std::optional<uint64_t> seed;  // the labeller's seed (null: it reads none)
  bool has_plan() const { return routes.has_value(); }
  bool operator==(const LabelRecord&) const = default;
};

struct LabelSet {
  LabelSetHeader header;
  std::vector<LabelRecord> records;  // sorted by index, one per index of the header's shard
};

// The indices a header's shard holds, ascending.
std::vector<int> shard_indices(const LabelSetHeader& header);

// One line each, "\n"-terminated, compact JSON in the documented key order.
std::string header_line(const LabelSetHeader& header);
std::string record_line(const LabelRecord& record);

// Structural reading; InputError naming the JSON path ("source.count",
// "routes[1].users[0]", "instance.users[3].pickup").
LabelSetHeader parse_header(const nlohmann::json& j);
LabelRecord parse_record(const nlohmann::json& j);

// The meaning of a record: the instance is valid (SPEC §7); with a plan, the
// evaluator finds it feasible with the recorded objective, and the sequence
// (if any) gives back exactly the routes; the record's name is the
// instance's. InputError naming the field.
void validate_record(const LabelRecord& record);

// The first field in which two headers differ ("labeller.options.time-limit")
// and its value in each (JSON text, "absent" where one lacks it); nullopt
// when equal. ignore_shard: compare everything but the shard (merging).
struct HeaderDifference {
  std::string field, here, there;
};
std::optional<HeaderDifference> header_difference(const LabelSetHeader& here, const LabelSetHeader& there,
                                                  bool ignore_shard);

// A finished set: the header, then every index of its shard exactly once,
// ascending; every record parsed and validated. InputError naming the file
// and line ("labels.jsonl:3: routes[0].vehicle: ...").
LabelSet read_label_set(const std::string& path);

// The file's text (header_line, then record_line of each record); InputError
// unless the records are exactly the header's shard indices, ascending.
std::string label_set_text(const LabelSet& set);

}  // namespace nctd::learn
