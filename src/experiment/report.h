#pragma once
// `nctd experiment report DB`: the paper's Table "results" columns from a
// campaign database, per test set and method: instances, Viol.% (instances
// without a feasible plan in any run), MeanOT, MaxOT and OT of the best run
// per instance (the paper's protocol), averaged over the instances the method
// solved, time per run, and the ratio to the best known plan of each
// instance (the least OT any method's run found in the campaign), averaged
// over the same instances: absolute OT is not comparable across data sets,
// ratios are.
#include <optional>
#include <string>
#include <vector>

#include "experiment/store.h"

namespace nctd::experiment {

struct ReportRow {
  std::string set, method;
  int users = 0;
  int instances = 0;  // instances with at least one finished run of this method
  int runs = 0;       // finished runs
  int solved = 0;     // instances with a feasible best run
  double viol_pct = 0;
  double mean_ot = 0, max_ot = 0, ot = 0;  // over the solved instances
  double seconds_per_run = 0;
  double ratio_to_best = 0;  // mean over the solved instances of OT / best known OT
};

std::vector<ReportRow> report_rows(const std::vector<CellRow>& cells);

// The paper's Table "iter_process" for the methods whose plans record
// Algorithm 1's iterations (stats.algorithm1_iterations: the learned
// dispatcher): of all runs, the share with a feasible plan by iteration 1
// and by iteration 2, and the mean time of those runs.
struct IterationRow {
  std::string set, method;
  int runs = 0;
  double feasible_after_1_pct = 0, feasible_after_2_pct = 0;
  double seconds_after_1 = 0, seconds_after_2 = 0;  // mean over those runs (0 when none)
};
std::vector<IterationRow> iteration_rows(const std::vector<CellRow>& cells);
// The paper's Table "difembed": the report rows of the methods whose plans
// record their model's embedding width (stats.model_d_h: the learned
// dispatcher), per set in order of d_h. A learned dispatcher (engine method
// "model") none of whose runs found a plan takes the width from the
// config.json of the run directory its "model" option names (relative to
// the working directory); where that is not found either, its d_h is 0
// (unknown, printed "-") and it comes last.
struct EmbeddingRow {
  ReportRow row;
  int d_h = 0;
};
// The width of one cell's model (nullopt: unknown), as above.
std::optional<int> model_width(const CellRow& cell);
std::vector<EmbeddingRow> embedding_rows(const std::vector<CellRow>& cells);
std::string embedding_markdown(const std::vector<EmbeddingRow>& rows);

std::string iteration_markdown(const std::vector<IterationRow>& rows);
std::string report_markdown(const std::vector<ReportRow>& rows);
std::string report_csv(const std::vector<ReportRow>& rows);

}  // namespace nctd::experiment
