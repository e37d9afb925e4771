#pragma once
// `nctd experiment report DB --layout paper`: the report's tables in the
// paper's layout (nctd_paper.tex; experiment/grouped_table.h renders them):
//   results_table    Table "results": a block of rows per N, one row per
//                    method (the config's order), a column group per region
//                    holding MeanOT, MaxOT, OT, OT / best known, time per run
//                    and Viol.% (report.h's figures, not recomputed).
//   iteration_table  Table "iter_process": a block per iteration (1, 2), a
//                    row per N (and method, when several record Algorithm
//                    1's iterations), per region the share of runs feasible
//                    by then and their mean time in ms.
//   embedding_table  Table "difembed": a block per N, a row per learned
//                    dispatcher in order of d_h, per region OT, OT / best
//                    known and Viol.%.
// Regions: the paper's Gunma data is the family maebashi-sim, its Osaka data
// sakai-sim; a set of another family is grouped under its family's name, a
// set read from a directory (or given its own label) under its label. Two
// sets that would share a group and an N are both shown under their labels.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "experiment/grouped_table.h"
#include "experiment/report.h"

namespace nctd::experiment {

// "Gunma" for maebashi-sim, "Osaka" for sakai-sim, else the family itself.
std::string region_of(const std::string& family);

// Where each set of a campaign goes in the paper's tables, and the methods' order.
struct PaperLayout {
  std::vector<std::string> methods;  // the config's order, then any other label the rows hold
  struct Place {
    std::string set;    // the set's label (the cells' key)
    std::string group;  // the column group
    int users = 0;      // N: the block
  };
  std::vector<Place> sets;          // in the config's order (sets without rows left out)
  std::vector<std::string> groups;  // in order of first appearance
  std::vector<int> sizes;           // the N of the blocks, ascending
  const Place* place_of(const std::string& set) const;
};
// From a campaign database's configuration (Store::config(): the normalised
// JSON) and the report's rows (a set read from a directory takes the N of its rows).
PaperLayout paper_layout(const nlohmann::json& config, const std::vector<ReportRow>& rows);

GroupedTable results_table(const PaperLayout& layout, const std::vector<ReportRow>& rows);
GroupedTable iteration_table(const PaperLayout& layout, const std::vector<IterationRow>& rows);
GroupedTable embedding_table(const PaperLayout& layout, const std::vector<EmbeddingRow>& rows);

// The three tables of a campaign (empty blocks: the campaign has no such figures).
struct PaperTables {
  GroupedTable results, iterations, embedding;
};
PaperTables paper_tables(const nlohmann::json& config, const std::vector<ReportRow>& rows,
                         const std::vector<IterationRow>& iterations, const std::vector<EmbeddingRow>& widths);
// Each table that has rows, under a title line; the LaTeX has one tabular per table, each under a comment.
std::string paper_markdown(const PaperTables& tables);
std::string paper_latex(const PaperTables& tables);

// The report's layouts (--layout): "sets" (one row per set and method, the default) or "paper".
enum class ReportLayout { Sets, Paper };
// InputError naming --layout for any other name.
ReportLayout parse_layout(const std::string& name);

}  // namespace nctd::experiment
