#pragma once
// A table laid out as the paper's are (nctd_paper.tex, Tables "results",
// "iter_process", "difembed"): row-label ("stub") columns on the left, then
// column groups (a region: Gunma, Osaka, ...) that each hold the same
// columns; rows come in blocks whose first stub cell spans the block (LaTeX
// \multirow: N, or "Iteration 1"). Rendered as Markdown (one header row,
// "GROUP COLUMN" headings, the spanning cell on the block's first row only)
// or as a LaTeX tabular in the paper's style (vertical rules between the
// groups, \hline, \multicolumn headings, \cline; needs \usepackage{multirow}).
#include <string>
#include <vector>

namespace nctd::experiment {

struct TableColumn {
  std::string markdown;  // e.g. "MeanOT"
  std::string latex;     // LaTeX as is, e.g. "Viol.~\\%"
};

struct GroupedTable {
  std::vector<TableColumn> stub;     // the row-label columns; the first spans each block
  std::vector<std::string> groups;   // the column groups' names (plain text)
  std::vector<TableColumn> columns;  // each group's columns
  struct Row {
    std::vector<std::string> stub;   // one per stub column (plain text; the first is read from the block's first row)
    std::vector<std::string> cells;  // groups.size() * columns.size(), group by group (plain text, "" when none)
  };
  std::vector<std::vector<Row>> blocks;
  bool double_rule_between_blocks = false;  // \hline\hline between blocks (the paper's Table "results")
};

std::string grouped_markdown(const GroupedTable& table);
std::string grouped_latex(const GroupedTable& table);
// Plain text for LaTeX: \ { } $ & # ^ _ ~ % escaped.
std::string latex_escape(const std::string& text);

}  // namespace nctd::experiment
