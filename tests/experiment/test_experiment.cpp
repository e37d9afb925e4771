// The experiment runner (experiment/runner.h), its store and report: the
// config is checked by path, a killed run resumes without losing or
// duplicating a cell, shards merged equal one run, and the report's numbers
// equal a hand computation.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <set>

#include "core/errors.h"
#include "experiment/best_known.h"
#include "experiment/config.h"
#include "experiment/plots.h"
#include "experiment/report.h"
#include "experiment/runner.h"
#include "experiment/store.h"
#include "support/temp_dir.h"

namespace nctd::experiment {
namespace {

namespace fs = std::filesystem;

using nctd::testing::TempDir;

// Iteration budgets only: the cells' results do not depend on the load, so runs can be compared exactly.
const char* kConfig = R"({"format": "nctd-experiment/1", "name": "t",
  "methods": [{"label": "search-50", "method": "search", "options": {"max-iterations": 50}, "runs": 2},
              {"label": "insertion", "method": "insertion"}],
  "sets": [{"family": "uniform", "users": 8, "count": 3, "first_seed": 5}]})";

std::string write(const TempDir& dir, const std::string& name, const std::string& text) {
  std::ofstream(dir / name) << text;
  return dir / name;
}

// The cells' results without what a run measures (time, when, the curve's clock).
std::map<CellKey, std::tuple<bool, double, std::string, std::string>> results(const std::string& db) {
  std::map<CellKey, std::tuple<bool, double, std::string, std::string>> out;
  for (const CellRow& r : Store(db).rows())
    out[{r.method, r.instance, r.run}] = {r.feasible, r.objective, r.seed, r.options.dump()};
  return out;
}

void expect_refused(const std::string& text, const std::string& words) {
  try {
    parse_config(nlohmann::json::parse(text));
    FAIL() << "accepted: " << text;
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
  }
}

TEST(ExperimentConfig, RefusesMistakesNamingTheirPath) {
  const std::string head =
      R"({"format": "nctd-experiment/1", "name": "t", "sets": [{"family": "uniform", "users": 5, "count": 1}], )";
  expect_refused(head + R"("methods": [{"method": "nope"}]})", "methods[0].method");
  expect_refused(head + R"("methods": [{"method": "search", "options": {"big-m": 3}}]})", "does not read");
  expect_refused(head + R"("methods": [{"method": "search", "options": {"time-limit": -1}}]})",
                 "methods[0].options.time-limit");
  expect_refused(head + R"("methods": [{"method": "search", "options": {"warm-start": "a.json"}}]})", "one file");
  expect_refused(head + R"("methods": [{"method": "search"}, {"method": "search"}]})", "two methods");
  expect_refused(head + R"("methods": [{"method": "insertion", "runs": 3}]})", "takes no seed");
  expect_refused(head + R"("methods": [{"method": "search", "colour": 1}]})", "colour");
  expect_refused(R"({"format": "nctd-experiment/1", "name": "t", "methods": [{"method": "search"}],
                     "sets": [{"family": "gunma", "users": 5, "count": 1}]})",
                 "sets[0].family");
}

// Issue 31: seeds first_seed .. first_seed + count - 1 never wrap past 2^64 - 1 (to 0, 1, ...).
TEST(ExperimentConfig, SeedsThatWouldWrapAreRefused) {
  const std::string head = R"({"format": "nctd-experiment/1", "name": "t",
    "methods": [{"label": "insertion", "method": "insertion"}], "sets": [{"family": "uniform", "users": 8, )";
  expect_refused(head + R"("count": 6, "first_seed": 18446744073709551615}]})", "sets[0].first_seed");
  expect_refused(head + R"("count": 6, "first_seed": 18446744073709551611}]})", "do not wrap");
  EXPECT_NO_THROW(parse_config(nlohmann::json::parse(head + R"("count": 5, "first_seed": 18446744073709551611}]})")));
}

// Review of issue 31: a method's runs use seed + r, which wrapped for an options seed near 2^64 - 1.
TEST(ExperimentConfig, MethodSeedsThatWouldWrapOverTheRunsAreRefused) {
  auto config = [](const std::string& seed, int runs) {
    return R"({"format": "nctd-experiment/1", "name": "t", "methods": [{"method": "search", "runs": )" +
           std::to_string(runs) + R"(, "options": {"seed": )" + seed +
           R"(}}], "sets": [{"family": "uniform", "users": 8, "count": 1}]})";
  };
  expect_refused(config("18446744073709551615", 2), "methods[0].options.seed");
  expect_refused(config("18446744073709551611", 6), "seeds do not wrap");
  EXPECT_NO_THROW(parse_config(nlohmann::json::parse(config("18446744073709551611", 5))));
  EXPECT_NO_THROW(parse_config(nlohmann::json::parse(config("18446744073709551615", 1))));
}

TEST(ExperimentConfig, CellsAreInstanceMethodRunInOrderAndRunsGetSeedPlusR) {
  const Config c = parse_config(nlohmann::json::parse(kConfig));
  const std::vector<Cell> cells = enumerate_cells(c, 3);
  ASSERT_EQ(cells.size(), 9u);  // 3 instances x (2 + 1) runs
  EXPECT_EQ(cells[0].method, 0);
  EXPECT_EQ(cells[1].run, 1);
  EXPECT_EQ(cells[2].method, 1);
  EXPECT_EQ(cells[3].instance, 1);
  for (size_t i = 0; i < cells.size(); ++i) EXPECT_EQ(cells[i].index, static_cast<int>(i));
}

TEST(Experiment, AKilledRunResumesWithoutLosingOrDuplicatingACell) {
  TempDir dir("experiment-resume");
  const std::string config = write(dir, "t.json", kConfig);
  RunRequest whole;
  whole.config_path = config;
  whole.database = dir / "whole.db";
  const RunSummary w = run_experiment(whole);
  EXPECT_FALSE(w.interrupted);
  EXPECT_EQ(w.counts.done, 9);

  RunRequest part = whole;
  part.database = dir / "parts.db";
  part.jobs = 2;
  part.stop_after_cells = 4;
  const RunSummary a = run_experiment(part);
  EXPECT_TRUE(a.interrupted);
  EXPECT_GE(a.counts.done, 4);
  EXPECT_LT(a.counts.done, 9);
  part.stop_after_cells = -1;
  const RunSummary b = run_experiment(part);
  EXPECT_FALSE(b.interrupted);
  EXPECT_EQ(b.counts.kept, a.counts.done);
  EXPECT_EQ(b.counts.done, 9);
  EXPECT_EQ(Store(part.database).rows().size(), 9u);  // none twice (the key forbids it, and none is missing)
  EXPECT_EQ(results(part.database), results(whole.database));
  // A config changed since is refused by its first difference.
  const std::string other =
      write(dir, "other.json", std::string(kConfig).replace(std::string(kConfig).find("50}"), 2, "60"));
  RunRequest changed = whole;
  changed.config_path = other;
  try {
    run_experiment(changed);
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("methods[0].options.max-iterations"), std::string::npos) << e.what();
  }
}

TEST(Experiment, ShardsMergedEqualOneRun) {
  TempDir dir("experiment-shards");
  const std::string config = write(dir, "t.json", kConfig);
  RunRequest one;
  one.config_path = config;
  one.database = dir / "one.db";
  run_experiment(one);
  std::vector<std::string> shards;
  int cells = 0;
  for (int k = 1; k <= 3; ++k) {
    RunRequest r = one;
    r.database = dir / ("shard" + std::to_string(k) + ".db");
    r.shard = Shard{k, 3};
    cells += run_experiment(r).counts.total;
    shards.push_back(r.database);
  }
  EXPECT_EQ(cells, 9);
  EXPECT_EQ(merge_stores(shards, dir / "merged.db", false), 9);
  EXPECT_EQ(results(dir / "merged.db"), results(one.database));
  EXPECT_THROW(merge_stores(shards, dir / "merged.db", false), InputError);  // exists
  try {
    merge_stores({shards[0], shards[0]}, dir / "twice.db", false);
    FAIL() << "a shard given twice was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("disjoint"), std::string::npos) << e.what();
  }
}

CellRow cell(const std::string& method, const std::string& instance, int run, bool feasible, double mean, double max,
             double seconds) {
  CellRow r;
  r.method = method;
  r.instance = instance;
  r.run = run;
  r.set = "s";
  r.users = 5;
  r.feasible = feasible;
  r.mean_ot = feasible ? mean : 0;
  r.max_ot = feasible ? max : 0;
  r.ot = r.mean_ot + r.max_ot;
  r.objective = r.ot;
  r.seconds = seconds;
  return r;
}

TEST(ExperimentReport, NumbersEqualAHandComputationOnThreeInstances) {
  // Method A, two runs: i1 best run 1 (OT 10 + 20 = 30), i2 best run 0 (OT 40), i3 no feasible run.
  // Method B, one run: i1 OT 33, i2 OT 36, i3 OT 50. Best known: i1 30, i2 36, i3 50.
  const std::vector<CellRow> cells = {cell("A", "i1", 0, true, 12, 20, 1.0), cell("A", "i1", 1, true, 10, 20, 3.0),
                                      cell("A", "i2", 0, true, 15, 25, 2.0), cell("A", "i2", 1, true, 16, 26, 2.0),
                                      cell("A", "i3", 0, false, 0, 0, 4.0),  cell("A", "i3", 1, false, 0, 0, 6.0),
                                      cell("B", "i1", 0, true, 13, 20, 0.5), cell("B", "i2", 0, true, 14, 22, 0.5),
                                      cell("B", "i3", 0, true, 20, 30, 0.5)};
  const std::vector<ReportRow> rows = report_rows(cells);
  ASSERT_EQ(rows.size(), 2u);
  const ReportRow& a = rows[0];
  EXPECT_EQ(a.method, "A");
  EXPECT_EQ(a.instances, 3);
  EXPECT_EQ(a.runs, 6);
  EXPECT_EQ(a.solved, 2);
  EXPECT_NEAR(a.viol_pct, 100.0 / 3, 1e-9);
  EXPECT_NEAR(a.mean_ot, (10 + 15) / 2.0, 1e-9);
  EXPECT_NEAR(a.max_ot, (20 + 25) / 2.0, 1e-9);
  EXPECT_NEAR(a.ot, (30 + 40) / 2.0, 1e-9);
  EXPECT_NEAR(a.ratio_to_best, (30.0 / 30 + 40.0 / 36) / 2, 1e-9);
  EXPECT_NEAR(a.seconds_per_run, 18.0 / 6, 1e-9);
  const ReportRow& b = rows[1];
  EXPECT_EQ(b.solved, 3);
  EXPECT_EQ(b.viol_pct, 0);
  EXPECT_NEAR(b.ot, (33 + 36 + 50) / 3.0, 1e-9);
  EXPECT_NEAR(b.ratio_to_best, (33.0 / 30 + 1 + 1) / 3, 1e-9);
  const std::string md = report_markdown(rows);
  EXPECT_NE(md.find("| s | 5 | A | 3 | 6 | 33.3 | 12.500 | 22.500 | 35.000 | 1.0556 | 3.000 |"), std::string::npos)
      << md;
}

TEST(ExperimentReport, TheIterationTableCountsRunsFeasibleByIterationOneAndTwo) {
  auto run = [](const std::string& instance, int r, std::optional<int> iterations, double seconds) {
    CellRow c = cell("model", instance, r, iterations.has_value(), 10, 20, seconds);
    if (iterations) c.plan = R"({"stats": {"algorithm1_iterations": )" + std::to_string(*iterations) + "}}";
    return c;
  };
  // 4 runs: feasible at iteration 1 (1 s), 2 (3 s), 7 (9 s), and none.
  // The run without a plan comes first: it counts all the same.
  const std::vector<CellRow> cells = {run("i2", 1, std::nullopt, 12.0), run("i1", 0, 1, 1.0), run("i1", 1, 2, 3.0),
                                      run("i2", 0, 7, 9.0), cell("search", "i1", 0, true, 1, 1, 1)};
  const std::vector<IterationRow> rows = iteration_rows(cells);
  ASSERT_EQ(rows.size(), 1u);  // the search records no Algorithm 1 iterations
  EXPECT_EQ(rows[0].runs, 4);
  EXPECT_DOUBLE_EQ(rows[0].feasible_after_1_pct, 25);
  EXPECT_DOUBLE_EQ(rows[0].feasible_after_2_pct, 50);
  EXPECT_DOUBLE_EQ(rows[0].seconds_after_1, 1.0);
  EXPECT_DOUBLE_EQ(rows[0].seconds_after_2, 2.0);
}

TEST(ExperimentReport, TheEmbeddingTableListsTheModelMethodsByWidth) {
  auto run = [](const std::string& method, const std::string& instance, bool feasible, double mean, int d_h) {
    CellRow c = cell(method, instance, 0, feasible, mean, 10, 2.0);
    if (feasible) c.plan = R"({"stats": {"model_d_h": )" + std::to_string(d_h) + "}}";
    return c;
  };
  // Listed wide-first; the search has no width; "d512" never found a plan, so its width is unknown.
  const std::vector<CellRow> cells = {run("d256", "i1", true, 20, 256),         run("d256", "i2", false, 0, 256),
                                      run("d64", "i1", true, 30, 64),           run("d64", "i2", true, 40, 64),
                                      cell("search", "i2", 0, true, 25, 10, 1), run("d512", "i1", false, 0, 512)};
  const std::vector<EmbeddingRow> rows = embedding_rows(cells);
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].d_h, 64);
  EXPECT_EQ(rows[0].row.method, "d64");
  EXPECT_DOUBLE_EQ(rows[0].row.ot, (40.0 + 50.0) / 2);
  // Best known: i1 30 (d256), i2 35 (search).
  EXPECT_DOUBLE_EQ(rows[0].row.ratio_to_best, (40.0 / 30 + 50.0 / 35) / 2);
  EXPECT_EQ(rows[1].d_h, 256);
  EXPECT_DOUBLE_EQ(rows[1].row.viol_pct, 50);
  EXPECT_DOUBLE_EQ(rows[1].row.ot, 30);
  const std::string md = embedding_markdown(rows);
  EXPECT_NE(md.find("| s | 5 | 64 | d64 | 2 | 0.0 | 45.000 | 1.3810 | 2.000 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| s | 5 | 256 | d256 | 2 | 50.0 | 30.000 | 1.0000 | 2.000 |"), std::string::npos) << md;
}

TEST(ExperimentPlots, TheAnytimeCurveIsTheMeanRatioOfTheBestSoFar) {
  // Two instances of set s; best known objectives 30 (i1, by B) and 40 (i2, by A).
  CellRow a1 = cell("A", "i1", 0, true, 15, 20, 4.0);  // objective 35, found at 4 s; earlier 60 at 1 s
  a1.curve = {{1.0, 60, 0}, {4.0, 35, 0}};
  CellRow a2 = cell("A", "i2", 0, true, 15, 25, 2.0);  // objective 40 at 2 s
  a2.curve = {{2.0, 40, 0}};
  CellRow b1 = cell("B", "i1", 0, true, 10, 20, 0.5);  // objective 30 at the end (no event)
  const std::vector<CellRow> cells = {a1, a2, b1};
  const std::vector<double> a = anytime_curve(cells, "s", "A", {0.5, 1.5, 3.0, 5.0});
  EXPECT_DOUBLE_EQ(a[0], 0);                      // no plan yet
  EXPECT_DOUBLE_EQ(a[1], 60.0 / 30);              // i1 only
  EXPECT_DOUBLE_EQ(a[2], (60.0 / 30 + 1.0) / 2);  // i1 at 60, i2 at its best
  EXPECT_DOUBLE_EQ(a[3], (35.0 / 30 + 1.0) / 2);
  EXPECT_DOUBLE_EQ(anytime_curve(cells, "s", "B", {0.4, 0.5})[1], 1.0);
  const std::string svg = anytime_svg(cells, "s");
  EXPECT_EQ(svg.rfind("<svg", 0), 0u);
  EXPECT_NE(svg.find("</svg>"), std::string::npos);
  EXPECT_EQ(std::count(svg.begin(), svg.end(), '\n') > 5, true);
  EXPECT_NE(viol_svg(report_rows(cells)).find(">A</text>"), std::string::npos);
}

}  // namespace
}  // namespace nctd::experiment

namespace nctd::experiment {
namespace {

// issue 16: a dir of VRPTW files as a set, and the best-known table.
TEST(ExperimentPlots, SixteenMethodsGetSixteenDistinctColourAndMarkerPairs) {
  std::set<SeriesStyle> styles;
  std::set<Marker> markers;
  std::set<std::string> colours;
  for (size_t m = 0; m < 16; ++m) {
    styles.insert(series_style(m));
    markers.insert(series_style(m).marker);
    colours.insert(series_style(m).colour);
  }
  EXPECT_EQ(styles.size(), 16u);
  EXPECT_EQ(markers.size(), kMarkers);
  EXPECT_EQ(colours.size(), 10u);
  EXPECT_EQ(series_style(3).colour, series_style(3).colour);  // deterministic
  // The legend shows each method's marker: 16 methods' bars and legend entries carry their shapes.
  std::vector<ReportRow> rows;
  for (int m = 0; m < 16; ++m) {
    ReportRow r;
    r.set = "s";
    r.method = "m" + std::to_string(m);
    r.viol_pct = 10.0 * (m % 4);
    rows.push_back(r);
  }
  const std::string svg = viol_svg(rows);
  for (size_t m = 0; m < 16; ++m) {
    EXPECT_NE(svg.find(">m" + std::to_string(m) + "</text>"), std::string::npos);
    const std::string shape = marker_svg(series_style(m), 0, 0);
    EXPECT_NE(svg.find(shape.substr(0, shape.find(' '))), std::string::npos) << shape;
  }
  for (const char* element : {"<circle", "<polygon", "<path"}) EXPECT_NE(svg.find(element), std::string::npos);
  std::vector<CellRow> cells;
  for (int m = 0; m < 16; ++m) cells.push_back(cell("m" + std::to_string(m), "i1", 0, true, 5 + m, 5, 0.5));
  const std::string anytime = anytime_svg(cells, "s");
  EXPECT_GE(static_cast<size_t>(std::count(anytime.begin(), anytime.end(), '\n')), 16u * 2);
  for (const char* element : {"<circle", "<polygon", "<path", "<rect"})
    EXPECT_NE(anytime.find(element), std::string::npos);
}

TEST(ExperimentVrptw, ASetOfSolomonOrVrplibFilesIsImportedWithItsSettings) {
  const std::string dir = std::string(NCTD_TEST_DATA) + "/vrptw";
  auto config = [&](const std::string& set) {
    return parse_config(nlohmann::json::parse(
        R"({"format": "nctd-experiment/1", "name": "v", "methods": [{"method": "insertion"}], "sets": [)" + set +
        "]}"));
  };
  const Config solomon = config(R"({"dir": ")" + dir + R"(", "format": "solomon", "distances": "dimacs"})");
  const std::vector<CampaignInstance> days = load_instances(solomon);
  ASSERT_EQ(days.size(), 2u);  // C101.txt, R101.txt: the .vrptw copies are not Solomon's layout
  EXPECT_EQ(days[0].name, "C101");
  EXPECT_EQ(days[1].name, "R101");
  EXPECT_EQ(days[0].instance.num_users(), 100);
  EXPECT_NEAR(days[0].instance.travel(0, 5), 15.1, 1e-12);  // truncated
  EXPECT_EQ(solomon.canonical["sets"][0]["distances"], "dimacs");
  const Config vrplib = config(R"({"dir": ")" + dir + R"(", "format": "vrplib"})");
  const std::vector<CampaignInstance> same = load_instances(vrplib);
  ASSERT_EQ(same.size(), 2u);
  EXPECT_NEAR(same[0].instance.travel(0, 5), 15.1, 1e-12);  // the file's FLOOR_2D with SCALE 10
  // A plain dir keeps its old canonical form, so databases of earlier campaigns still match.
  const Config plain = config(R"({"dir": ")" + dir + R"("})");
  EXPECT_FALSE(plain.canonical["sets"][0].contains("format"));
  EXPECT_FALSE(plain.canonical.contains("bks"));
  expect_refused(R"({"format": "nctd-experiment/1", "name": "v", "methods": [{"method": "insertion"}],
                     "sets": [{"dir": ")" +
                     dir + R"(", "distances": "dimacs"}]})",
                 "sets[0].distances");
  expect_refused(R"({"format": "nctd-experiment/1", "name": "v", "methods": [{"method": "insertion"}],
                     "sets": [{"dir": ")" +
                     dir + R"(", "format": "tsplib"}]})",
                 "sets[0].format");
  expect_refused(R"({"format": "nctd-experiment/1", "name": "v", "methods": [{"method": "insertion"}],
                     "sets": [{"dir": ")" +
                     dir + R"(", "format": "solomon"}], "bks": "/nonexistent.csv"})",
                 "bks");
}

CellRow vrptw_cell(const std::string& method, const std::string& instance, int run, bool feasible,
                   const std::vector<double>& route_travel) {
  CellRow r;
  r.method = method;
  r.instance = instance;
  r.run = run;
  r.set = "solomon";
  r.feasible = feasible;
  nlohmann::json routes = nlohmann::json::array();
  for (double t : route_travel) routes.push_back({{"users", {"c1"}}, {"travel", t}});
  routes.push_back({{"users", nlohmann::json::array()}, {"travel", 0}});  // an unused vehicle
  if (feasible) r.plan = nlohmann::json{{"routes", routes}}.dump();
  return r;
}

TEST(ExperimentVrptw, TheGapTableEqualsAHandComputation) {
  const std::vector<BestKnown> best =
      parse_best_known("set,instance,vehicles,bks,convention\nS,A,2,100,dimacs\nS,B,3,200,dimacs\n", "bks.csv");
  ASSERT_EQ(best.size(), 2u);
  const std::vector<CellRow> cells = {
      vrptw_cell("m", "A", 0, true, {60, 45}),       // 105
      vrptw_cell("m", "A", 1, true, {50, 50.0}),     // 100: the best run, at the best-known value
      vrptw_cell("m", "B", 0, true, {100, 80, 30}),  // 210: +5 %
      vrptw_cell("m", "C", 0, true, {1}),            // no best-known row
      vrptw_cell("n", "A", 0, false, {}),
  };
  const GapTable t = gap_table(cells, best);
  ASSERT_EQ(t.rows.size(), 3u);
  EXPECT_EQ(t.rows[0].instance, "A");
  EXPECT_EQ(t.rows[0].runs, 2);
  EXPECT_DOUBLE_EQ(t.rows[0].distance, 100);
  EXPECT_EQ(t.rows[0].vehicles, 2);
  EXPECT_DOUBLE_EQ(t.rows[0].gap_pct, 0);
  EXPECT_DOUBLE_EQ(t.rows[1].distance, 210);
  EXPECT_EQ(t.rows[1].vehicles, 3);
  EXPECT_DOUBLE_EQ(t.rows[1].gap_pct, 5);
  EXPECT_FALSE(t.rows[2].feasible);
  EXPECT_EQ(t.missing, std::vector<std::string>{"C"});
  const std::string md = gap_markdown(t);
  // m: 2 instances, both solved, mean gap 2.5 %, max 5 %, one at the best-known value, 5 vehicles for 5.
  EXPECT_NE(md.find("| solomon | m | 2 | 2 | +2.500 | +5.000 | 1 | 1.000 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| solomon | n | 1 | 0 |"), std::string::npos) << md;
  EXPECT_NE(md.find("no best-known value for: C"), std::string::npos) << md;
  EXPECT_NE(gap_csv(t).find("solomon,m,B,1,true,210.000000,3,200,3,5.000000"), std::string::npos) << gap_csv(t);
}

TEST(ExperimentVrptw, ABrokenBestKnownFileIsNamedByLine) {
  auto error_of = [](const std::string& text) {
    try {
      parse_best_known(text, "bks.csv");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(error_of("a,b\n").find("line 1: expected the header"), std::string::npos);
  const std::string h = "set,instance,vehicles,bks,convention\n";
  EXPECT_NE(error_of(h + "S,A,2,-3,x\n").find("line 2: bks"), std::string::npos);
  EXPECT_NE(error_of(h + "S,A,2.5,3,x\n").find("line 2: vehicles"), std::string::npos);
  EXPECT_NE(error_of(h + "S,A,2,3\n").find("line 2: expected 5 fields"), std::string::npos);
  EXPECT_NE(error_of(h + "S,A,2,3,x\nS,A,2,4,x\n").find("line 3: instance A is listed twice"), std::string::npos);
}

}  // namespace
}  // namespace nctd::experiment

namespace nctd::experiment {
namespace {

// The shipped campaign runs from a fresh clone: its folder, files and best-known CSV are in the repository, and
// every instance has a best-known row.
TEST(ExperimentVrptw, TheShippedVrptwCampaignLoadsItsSixDaysAndTheirBestKnownValues) {
  const fs::path was = fs::current_path();
  fs::current_path(NCTD_SOURCE_DIR);  // the config's paths are relative to the repository root
  const Config c = read_config("experiments/vrptw.json");
  const std::vector<CampaignInstance> days = load_instances(c);
  const std::vector<BestKnown> best = read_best_known(c.bks);
  fs::current_path(was);
  ASSERT_EQ(days.size(), 6u);
  for (const CampaignInstance& d : days) {
    EXPECT_EQ(d.instance.num_users(), 100) << d.name;
    EXPECT_TRUE(std::any_of(best.begin(), best.end(), [&](const BestKnown& b) { return b.instance == d.name; }))
        << d.name;
    EXPECT_EQ(d.instance.params().weights.aggregate, Aggregate::Total) << d.name;
  }
  EXPECT_EQ(c.methods.size(), 2u);
}

}  // namespace
}  // namespace nctd::experiment
