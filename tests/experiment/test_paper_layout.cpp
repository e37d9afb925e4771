// The report's paper layout (experiment/paper_tables.h): a tiny campaign run
// into a temporary database, its tables in the paper's layout checked for
// their rows and column groups and for the default report's numbers; the
// LaTeX checked structurally; --dry-run's counts against the cells a run
// makes; a bad layout name.
#include <fmt/core.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <map>
#include <regex>
#include <set>
#include <sstream>

#include "core/errors.h"
#include "experiment/dry_run.h"
#include "experiment/grouped_table.h"
#include "experiment/paper_tables.h"
#include "experiment/report.h"
#include "experiment/runner.h"
#include "experiment/store.h"
#include "support/expect_error.h"
#include "support/temp_dir.h"

namespace nctd::experiment {
namespace {

using nctd::testing::TempDir;
using nlohmann::json;

// Fast methods with iteration budgets (results independent of the load), two regions at N 6, one at N 8, and
// a family of neither region. The config lists insertion first: the tables' method order is the config's.
const char* kTinyCampaign = R"({"format": "nctd-experiment/1", "name": "tiny",
  "methods": [{"label": "insertion", "method": "insertion"},
              {"label": "search_30", "method": "search", "options": {"max-iterations": 30}, "runs": 2},
              {"label": "search-tl", "method": "search", "options": {"max-iterations": 20, "time-limit": 0.5}}],
  "sets": [{"family": "maebashi-sim", "users": 6, "count": 2, "first_seed": 1},
           {"family": "sakai-sim", "users": 6, "count": 2, "first_seed": 1},
           {"family": "maebashi-sim", "users": 8, "count": 1, "first_seed": 1},
           {"family": "uniform", "users": 6, "count": 1, "first_seed": 3}]})";

std::vector<std::string> split_row(const std::string& line) {
  std::vector<std::string> out;
  std::string cell;
  for (size_t i = 1; i < line.size(); ++i) {
    if (line[i] == '|') {
      const size_t a = cell.find_first_not_of(' '), b = cell.find_last_not_of(' ');
      out.push_back(a == std::string::npos ? "" : cell.substr(a, b - a + 1));
      cell.clear();
    } else {
      cell += line[i];
    }
  }
  return out;
}

// A Markdown table as rows of cells keyed by heading (the separator line left out).
std::vector<std::map<std::string, std::string>> parse_markdown(const std::string& text) {
  std::istringstream in(text);
  std::vector<std::string> head;
  std::vector<std::map<std::string, std::string>> rows;
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("|", 0) != 0) continue;
    if (line.rfind("|---", 0) == 0) continue;
    const std::vector<std::string> cells = split_row(line);
    if (head.empty()) {
      head = cells;
      continue;
    }
    EXPECT_EQ(cells.size(), head.size()) << line;
    std::map<std::string, std::string> row;
    for (size_t i = 0; i < cells.size() && i < head.size(); ++i) row[head[i]] = cells[i];
    rows.push_back(row);
  }
  return rows;
}

// The LaTeX is well formed: \begin and \end nest, and every row of each tabular has its column count of cells
// (a \multicolumn{k} counting k).
void expect_well_formed_latex(const std::string& tex, int tabulars) {
  std::vector<std::string> open;
  static const std::regex env(R"(\\(begin|end)\{([a-z*]+)\})");
  for (auto it = std::sregex_iterator(tex.begin(), tex.end(), env); it != std::sregex_iterator(); ++it) {
    if ((*it)[1] == "begin") {
      open.push_back((*it)[2]);
    } else {
      ASSERT_FALSE(open.empty()) << "\\end{" << (*it)[2] << "} without its \\begin";
      EXPECT_EQ(open.back(), (*it)[2]);
      open.pop_back();
    }
  }
  EXPECT_TRUE(open.empty());
  std::istringstream in(tex);
  int columns = -1, seen = 0, rows = 0;
  static const std::regex spec(R"(\\begin\{tabular\}\{([^}]*)\})"), multicolumn(R"(\\multicolumn\{(\d+)\})");
  std::smatch m;
  for (std::string line; std::getline(in, line);) {
    if (std::regex_search(line, m, spec)) {
      columns = 0;
      for (char c : m[1].str()) columns += c == 'c' || c == 'l' || c == 'r';
      ++seen;
      continue;
    }
    const size_t end = line.find("\\\\");
    if (end == std::string::npos || columns < 0) continue;
    const std::string body = line.substr(0, end);
    int cells = 1;
    for (size_t i = 0; i < body.size(); ++i) cells += body[i] == '&' && (i == 0 || body[i - 1] != '\\');
    for (auto it = std::sregex_iterator(body.begin(), body.end(), multicolumn); it != std::sregex_iterator(); ++it)
      cells += std::stoi((*it)[1]) - 1;
    EXPECT_EQ(cells, columns) << line;
    ++rows;
  }
  EXPECT_EQ(seen, tabulars);
  EXPECT_GT(rows, 0);
}

struct TinyCampaign {
  TempDir dir{"experiment-paper"};
  std::string db;
  RunSummary run;
  std::vector<CellRow> cells;
  json config;
  TinyCampaign() {
    RunRequest r;
    r.config_path = dir.write("tiny.json", kTinyCampaign);
    r.database = db = dir / "tiny.db";
    run = run_experiment(r);
    const Store store(db);
    cells = store.rows();
    config = store.config();
  }
};

TEST(ExperimentPaperLayout, TheResultsTableHoldsTheDefaultReportsNumbersByNAndRegion) {
  const TinyCampaign c;
  ASSERT_FALSE(c.run.interrupted);
  const std::vector<ReportRow> rows = report_rows(c.cells);
  const PaperTables tables = paper_tables(c.config, rows, iteration_rows(c.cells), embedding_rows(c.cells));
  const GroupedTable& t = tables.results;
  EXPECT_EQ(t.groups, (std::vector<std::string>{"Gunma", "Osaka", "uniform"}));
  ASSERT_EQ(t.blocks.size(), 2u);  // N 6 and N 8
  for (size_t b = 0; b < 2; ++b) {
    ASSERT_EQ(t.blocks[b].size(), 3u);
    for (size_t r = 0; r < 3; ++r) {
      EXPECT_EQ(t.blocks[b][r].stub[0], b == 0 ? "6" : "8");
      EXPECT_EQ(t.blocks[b][r].stub[1], (std::vector<std::string>{"insertion", "search_30", "search-tl"})[r]);
      EXPECT_EQ(t.blocks[b][r].cells.size(), 3 * t.columns.size());
    }
  }
  // Every figure of the paper layout is the default report's, cell for cell.
  const auto by_set = parse_markdown(report_markdown(rows));
  const auto paper = parse_markdown(grouped_markdown(t));
  ASSERT_EQ(by_set.size(), rows.size());
  ASSERT_EQ(paper.size(), 6u);
  const std::map<std::string, std::pair<std::string, std::string>> place = {{"maebashi-sim-6", {"Gunma", "6"}},
                                                                            {"sakai-sim-6", {"Osaka", "6"}},
                                                                            {"maebashi-sim-8", {"Gunma", "8"}},
                                                                            {"uniform-6", {"uniform", "6"}}};
  int compared = 0;
  std::string n;
  for (const auto& line : paper) {
    if (!line.at("N").empty()) n = line.at("N");  // the block's first row names N
    for (const auto& r : by_set) {
      const auto& [group, users] = place.at(r.at("set"));
      if (r.at("method") != line.at("method") || users != n) continue;
      for (const char* col : {"MeanOT", "MaxOT", "OT", "OT / best known", "time per run s", "Viol.%"})
        EXPECT_EQ(line.at(group + " " + col), r.at(col)) << group << " " << col << " N " << n;
      ++compared;
    }
  }
  EXPECT_EQ(compared, static_cast<int>(rows.size()));
  // N 8 has Gunma data only: the other groups' cells are empty.
  EXPECT_EQ(paper[3].at("Osaka OT"), "");
  EXPECT_NE(paper[3].at("Gunma OT"), "");
  EXPECT_TRUE(tables.iterations.blocks.empty());  // no learned dispatcher in this campaign
  EXPECT_TRUE(tables.embedding.blocks.empty());

  const std::string tex = paper_latex(tables);
  expect_well_formed_latex(tex, 1);
  EXPECT_NE(tex.find("\\multicolumn{6}{c|}{Gunma}"), std::string::npos) << tex;
  EXPECT_NE(tex.find("\\multicolumn{6}{c}{uniform}"), std::string::npos) << tex;
  EXPECT_NE(tex.find("\\multirow{3}{*}{6} & insertion"), std::string::npos) << tex;
  EXPECT_NE(tex.find("search\\_30"), std::string::npos) << tex;  // escaped
  EXPECT_NE(tex.find("\\hline\\hline"), std::string::npos) << tex;
}

TEST(ExperimentPaperLayout, ADryRunCountsTheCellsARunMakesAndWritesNothing) {
  TempDir dir("experiment-dry-run");
  RunRequest r;
  r.config_path = dir.write("tiny.json", kTinyCampaign);
  r.database = dir / "tiny.db";
  r.jobs = 2;
  const DryRun before = dry_run(r);
  EXPECT_FALSE(std::filesystem::exists(r.database));  // no database made
  EXPECT_FALSE(before.database_exists);
  ASSERT_EQ(before.methods.size(), 3u);
  // 6 instances; search_30 runs twice.
  EXPECT_EQ(before.methods[0].cells, 6);
  EXPECT_EQ(before.methods[1].cells, 12);
  EXPECT_EQ(before.methods[2].cells, 6);
  EXPECT_EQ(before.cells, 24);
  EXPECT_EQ(before.finished, 0);
  // An iteration budget without a time limit, and no finished cell: unknown; a time limit: that per cell.
  EXPECT_FALSE(before.methods[0].seconds_per_cell);
  EXPECT_FALSE(before.methods[1].seconds_per_cell);
  EXPECT_EQ(before.unknown, (std::vector<std::string>{"insertion", "search_30"}));
  ASSERT_TRUE(before.methods[2].seconds_per_cell);
  EXPECT_DOUBLE_EQ(*before.methods[2].seconds_per_cell, 0.5);
  EXPECT_DOUBLE_EQ(before.known_seconds, 6 * 0.5 / 2);  // --jobs 2, no MILP
  EXPECT_NE(dry_run_text(before).find("unknown"), std::string::npos);

  // A run stopped after 5 cells: the dry run counts them finished and estimates from them.
  r.stop_after_cells = 5;
  const RunSummary partial = run_experiment(r);
  const DryRun middle = dry_run(r);
  EXPECT_EQ(middle.cells, partial.counts.total);
  EXPECT_EQ(middle.finished, partial.counts.done);
  EXPECT_EQ(middle.finished, static_cast<int>(Store(r.database).rows().size()));
  r.stop_after_cells = -1;
  const RunSummary whole = run_experiment(r);
  const DryRun after = dry_run(r);
  EXPECT_EQ(after.cells, whole.counts.total);
  EXPECT_EQ(after.finished, after.cells);
  EXPECT_EQ(after.finished, static_cast<int>(Store(r.database).rows().size()));
  for (const DryRunMethod& m : after.methods) {
    EXPECT_EQ(m.finished, m.cells);
    EXPECT_TRUE(m.seconds_per_cell) << m.label;  // from the finished cells now
  }
  EXPECT_EQ(after.methods[0].basis, "mean of 6 finished cells");
  // A time limit stays the figure (an upper bound); the finished cells' mean is shown beside it.
  EXPECT_DOUBLE_EQ(*after.methods[2].seconds_per_cell, 0.5);
  EXPECT_EQ(after.methods[2].basis.rfind("time limit (finished cells: ", 0), 0u) << after.methods[2].basis;
  EXPECT_NE(dry_run_text(after).find("nothing left"), std::string::npos);

  // A shard: the dry run's cells are the shard's.
  r.shard = Shard{2, 3};
  r.database = dir / "shard.db";
  const DryRun shard = dry_run(r);
  EXPECT_EQ(shard.cells, run_experiment(r).counts.total);
  // A database of another campaign is refused as the run refuses it.
  r.config_path =
      dir.write("other.json", std::regex_replace(kTinyCampaign, std::regex("\"count\": 2"), "\"count\": 1"));
  testing::expect_input_error([&] { dry_run(r); }, r.database, "another configuration");
}

TEST(ExperimentPaperLayout, MilpCellsRunOneAtATimeInTheEstimate) {
  TempDir dir("experiment-dry-milp");
  RunRequest r;
  r.config_path = dir.write("m.json", R"({"format": "nctd-experiment/1", "name": "m",
    "methods": [{"label": "milp-2s", "method": "milp", "options": {"time-limit": 2}},
                {"label": "search-1s", "method": "search", "options": {"time-limit": 1}}],
    "sets": [{"family": "uniform", "users": 5, "count": 4, "first_seed": 1}]})");
  r.database = dir / "m.db";
  r.jobs = 4;
  const DryRun d = dry_run(r);
  EXPECT_TRUE(d.methods[0].exclusive);
  EXPECT_FALSE(d.methods[1].exclusive);
  EXPECT_DOUBLE_EQ(d.known_seconds, 4 * 2.0);  // max(8, (8 + 4) / 4)
  r.jobs = 1;
  EXPECT_DOUBLE_EQ(dry_run(r).known_seconds, 4 * 2.0 + 4 * 1.0);
  EXPECT_FALSE(std::filesystem::exists(r.database));
}

CellRow cell(const std::string& set, int users, const std::string& method, const std::string& instance, double ot,
             double seconds = 1) {
  CellRow c;
  c.set = set;
  c.users = users;
  c.method = method;
  c.instance = instance;
  c.feasible = ot > 0;
  c.mean_ot = ot / 2;
  c.max_ot = ot / 2;
  c.ot = c.objective = ot > 0 ? ot : 0;
  c.seconds = seconds;
  return c;
}

TEST(ExperimentPaperLayout, RegionsLabelsAndTheConfigsMethodOrderPlaceTheRows) {
  // The cells name "b" before "a"; the config lists a first. A set with its own label and a directory set
  // are groups of their own; a directory set labelled "Osaka" at N 30 would share (Osaka, 30) with sakai-sim-30,
  // which then goes by its label.
  const json config = json::parse(R"({"methods": [{"label": "a"}, {"label": "b"}],
    "sets": [{"family": "sakai-sim", "users": 20, "label": "sakai-sim-20"},
             {"family": "maebashi-sim", "users": 20, "label": "gunma-extra"},
             {"dir": "days", "label": "days"},
             {"family": "sakai-sim", "users": 30, "label": "sakai-sim-30"},
             {"dir": "x/Osaka", "label": "Osaka"}]})");
  const std::vector<CellRow> cells = {cell("sakai-sim-20", 20, "b", "s1", 50), cell("sakai-sim-20", 20, "a", "s1", 40),
                                      cell("gunma-extra", 20, "a", "g1", 30),  cell("days", 12, "a", "d1", 20),
                                      cell("sakai-sim-30", 30, "a", "t1", 60), cell("Osaka", 30, "a", "u1", 0)};
  const PaperLayout layout = paper_layout(config, report_rows(cells));
  EXPECT_EQ(layout.methods, (std::vector<std::string>{"a", "b"}));
  EXPECT_EQ(layout.groups, (std::vector<std::string>{"Osaka", "gunma-extra", "days", "sakai-sim-30"}));
  EXPECT_EQ(layout.sizes, (std::vector<int>{12, 20, 30}));
  const GroupedTable t = results_table(layout, report_rows(cells));
  ASSERT_EQ(t.blocks.size(), 3u);
  ASSERT_EQ(t.blocks[1].size(), 2u);
  EXPECT_EQ(t.blocks[1][0].stub[1], "a");
  EXPECT_EQ(t.blocks[1][1].stub[1], "b");
  EXPECT_EQ(t.blocks[1][0].cells[2], "40.000");  // Osaka OT
  EXPECT_EQ(t.blocks[1][1].cells[6], "");        // b has no gunma-extra row
  // N 30: the "Osaka" directory's method without a feasible plan: "-" for its figures, Viol.% as the default.
  ASSERT_EQ(t.blocks[2].size(), 1u);
  const std::vector<std::string>& n30 = t.blocks[2][0].cells;
  EXPECT_EQ(n30[2], "-");
  EXPECT_EQ(n30[5], "100.0");
  EXPECT_EQ(n30[3 * 6 + 2], "60.000");
  expect_well_formed_latex(grouped_latex(t), 1);
}

TEST(ExperimentPaperLayout, TheIterationAndEmbeddingTablesInThePaperLayout) {
  TempDir dir("experiment-paper-widths");
  std::filesystem::create_directories(dir / "m96");
  dir.write("m96/config.json", R"({"policy": {"d_h": 96, "heads": 8}})");
  auto model = [&](const std::string& set, int users, const std::string& label, const std::string& instance, double ot,
                   int iterations, std::optional<int> d_h, const std::string& path) {
    CellRow c = cell(set, users, label, instance, ot, iterations);
    c.method_name = "model";
    c.options = {{"model", path}};
    if (c.feasible) c.plan = json{{"stats", {{"algorithm1_iterations", iterations}}}}.dump();
    if (c.feasible && d_h)
      c.plan = json{{"stats", {{"algorithm1_iterations", iterations}, {"model_d_h", *d_h}}}}.dump();
    return c;
  };
  // d256 records its width; m96 has no plan but its run directory's config.json says 96; lost has neither.
  const std::vector<CellRow> cells = {model("maebashi-sim-20", 20, "d256", "g1", 40, 1, 256, "x"),
                                      model("maebashi-sim-20", 20, "d256", "g2", 42, 3, 256, "x"),
                                      model("sakai-sim-20", 20, "d256", "o1", 50, 2, 256, "x"),
                                      model("maebashi-sim-20", 20, "m96", "g1", 0, 0, std::nullopt, dir / "m96"),
                                      model("maebashi-sim-20", 20, "lost", "g1", 0, 0, std::nullopt, dir / "nowhere"),
                                      cell("maebashi-sim-20", 20, "search", "g1", 39)};
  const json config = json::parse(R"({"methods": [{"label": "lost"}, {"label": "d256"}, {"label": "m96"},
    {"label": "search"}], "sets": [{"family": "maebashi-sim", "users": 20, "label": "maebashi-sim-20"},
    {"family": "sakai-sim", "users": 20, "label": "sakai-sim-20"}]})");
  const std::vector<EmbeddingRow> widths = embedding_rows(cells);
  const PaperTables tables = paper_tables(config, report_rows(cells), iteration_rows(cells), widths);

  const GroupedTable& e = tables.embedding;
  ASSERT_EQ(e.blocks.size(), 1u);
  ASSERT_EQ(e.blocks[0].size(), 3u);  // by d_h, the unknown width last
  EXPECT_EQ(e.blocks[0][0].stub, (std::vector<std::string>{"20", "96", "m96"}));
  EXPECT_EQ(e.blocks[0][1].stub, (std::vector<std::string>{"20", "256", "d256"}));
  EXPECT_EQ(e.blocks[0][2].stub, (std::vector<std::string>{"20", "-", "lost"}));
  for (const EmbeddingRow& w : widths)
    if (w.row.method == "d256" && w.row.set == "maebashi-sim-20") {
      EXPECT_EQ(e.blocks[0][1].cells[0], fmt::format("{:.3f}", w.row.ot));
      EXPECT_EQ(e.blocks[0][1].cells[1], fmt::format("{:.4f}", w.row.ratio_to_best));
    }
  EXPECT_EQ(e.blocks[0][0].cells[2], "100.0");  // m96: Viol.% in Gunma

  const GroupedTable& it = tables.iterations;
  const std::vector<IterationRow> iterations = iteration_rows(cells);
  ASSERT_EQ(iterations.size(), 2u);  // d256 in both regions: only its plans record Algorithm 1's iterations
  ASSERT_EQ(it.blocks.size(), 2u);   // iteration 1 and 2
  EXPECT_EQ(it.stub.size(), 2u);     // one method: no method column
  for (const auto& block : it.blocks) {
    ASSERT_EQ(block.size(), 1u);  // N 20
    const bool first = block[0].stub[0] == "Iteration 1";
    EXPECT_EQ(block[0].stub[1], "20");
    for (const IterationRow& r : iterations) {
      const size_t g = r.set == "maebashi-sim-20" ? 0 : 1;
      EXPECT_EQ(block[0].cells[2 * g], fmt::format("{:.1f}", first ? r.feasible_after_1_pct : r.feasible_after_2_pct));
      EXPECT_EQ(block[0].cells[2 * g + 1],
                fmt::format("{:.0f}", 1000 * (first ? r.seconds_after_1 : r.seconds_after_2)));
    }
  }
  const std::string tex = paper_latex(tables);
  expect_well_formed_latex(tex, 3);
  EXPECT_NE(tex.find("Iteration 1"), std::string::npos);
  const std::string md = paper_markdown(tables);
  EXPECT_NE(md.find("Table \"iter_process\""), std::string::npos) << md;
  EXPECT_NE(md.find("Table \"difembed\""), std::string::npos) << md;
}

TEST(ExperimentPaperLayout, AnUnknownLayoutIsRefusedNamingTheOption) {
  EXPECT_EQ(parse_layout("sets"), ReportLayout::Sets);
  EXPECT_EQ(parse_layout("paper"), ReportLayout::Paper);
  testing::expect_input_error([] { parse_layout("papr"); }, "--layout", "not a layout: sets");
}

}  // namespace
}  // namespace nctd::experiment
