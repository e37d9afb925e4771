#pragma once
// A campaign's results: one SQLite file (Debian libsqlite3-dev) holding the
// configuration it was made for (meta), one row per finished cell with the
// machine, the nctd commit and the method's full options, and the cell's
// progress events (anytime curves). A cell is written in one transaction
// when it finishes, so a killed run loses only the cells that were running,
// and a file is always a consistent set of finished cells.
#include <sqlite3.h>

#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <string>
#include <tuple>
#include <vector>

#include "core/shard.h"

namespace nctd::experiment {

inline constexpr const char* kStoreFormat = "nctd-experiment-db/1";

struct CurvePoint {
  double seconds = 0, objective = 0, bound = 0;
};

struct CellRow {
  std::string method;  // the method entry's label
  std::string instance;
  int run = 0;
  std::string set;  // the set's label
  int users = 0;
  std::string method_name;  // the engine method
  std::string seed;         // decimal
  nlohmann::json options;   // every option the solve got
  std::string status;       // engine status name
  bool feasible = false;
  double objective = 0, mean_ot = 0, max_ot = 0, ot = 0;  // of the evaluator (0 when infeasible)
  double seconds = 0;
  long iterations = 0;
  std::string stop_reason;
  std::string plan;  // the solution JSON (empty when none)
  std::string machine, commit, finished_at;
  std::vector<CurvePoint> curve;
  bool operator==(const CellRow&) const = default;
};
using CellKey = std::tuple<std::string, std::string, int>;  // method label, instance, run

class Store {
 public:
  // Opens (creating when absent) the file for this configuration. A file made
  // for another configuration is refused, naming the first difference.
  Store(const std::string& path, const nlohmann::json& config);
  // Opens an existing file as it is (report, merge).
  explicit Store(const std::string& path);
  ~Store();
  Store(const Store&) = delete;
  Store& operator=(const Store&) = delete;

  const nlohmann::json& config() const { return config_; }
  std::set<CellKey> finished() const;
  void add(const CellRow& row);  // one transaction; InputError when the cell is there already
  std::vector<CellRow> rows() const;

 private:
  void open(const std::string& path);
  void exec(const std::string& sql);
  sqlite3* db_ = nullptr;
  std::string path_;
  nlohmann::json config_;
};

// The first difference between two configurations ("methods[0].options"), empty when equal.
std::string first_difference(const nlohmann::json& a, const nlohmann::json& b, const std::string& path = "");

// Joins shard files (same configuration) into output (which must not exist
// unless force): InputError naming the file for another configuration or a
// cell found in two inputs with different results. Returns the cells written.
int merge_stores(const std::vector<std::string>& inputs, const std::string& output, bool force);

}  // namespace nctd::experiment
