#pragma once
// The VRPTW benchmark table (issue 16, docs/VRPTW.md): each plan's total distance and vehicles against a
// best-known CSV that the user supplies (`set,instance,vehicles,bks,convention`, e.g. the one beside the
// Solomon samples), per method and instance, and a summary per set and method.
#include <string>
#include <vector>

#include "experiment/store.h"

namespace nctd::experiment {

struct BestKnown {
  std::string set, instance;
  int vehicles = 0;
  double value = 0;
  std::string convention;  // as the file says it ("distance-only;dist truncated to 0.1 (DIMACS)")
};

// The file's rows. InputError naming the file and line for a missing header, a wrong number of fields, a
// value that is not a positive number, vehicles that are not a positive integer, or an instance twice.
std::vector<BestKnown> parse_best_known(const std::string& text, const std::string& path);
std::vector<BestKnown> read_best_known(const std::string& path);

// Per set, method and instance with a best-known row (matched by the instance's name; the CSV's set column
// is the file's own label and is only printed): the best feasible run (least distance); distance = the sum
// of the plan's route travel (what the literature reports, whatever the objective's vehicle cost), vehicles =
// its non-empty routes, gap = 100 (distance - bks) / bks. An instance the method never solved has
// feasible = false. Instances without a row are left out (missing counts them).
struct GapRow {
  std::string set, method, instance;
  bool feasible = false;
  int runs = 0;
  double distance = 0;
  int vehicles = 0;
  double bks = 0;
  int bks_vehicles = 0;
  double gap_pct = 0;
  std::string convention;
};
struct GapTable {
  std::vector<GapRow> rows;
  std::vector<std::string> missing;  // instances of the campaign without a best-known row
};
GapTable gap_table(const std::vector<CellRow>& cells, const std::vector<BestKnown>& best);

// The per-instance rows, then per set and method: instances, solved, mean and max gap, how many at the
// best-known value (gap within 0.005 %, the rounding of a one-decimal distance), mean vehicles against
// the best-known ones.
std::string gap_markdown(const GapTable& table);
std::string gap_csv(const GapTable& table);

}  // namespace nctd::experiment
