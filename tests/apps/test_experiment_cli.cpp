// `nctd experiment` from the shell: --dry-run writes nothing, the report's
// --layout paper and --latex, and a bad layout name exits 2 naming --layout.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "support/cli_run.h"
#include "support/temp_dir.h"

namespace {

namespace fs = std::filesystem;
using nctd::testing::CliRun;
using nctd::testing::run_nctd;

const char* kCampaign = R"({"format": "nctd-experiment/1", "name": "cli",
  "methods": [{"label": "insertion", "method": "insertion"},
              {"label": "search-20", "method": "search", "options": {"max-iterations": 20}}],
  "sets": [{"family": "maebashi-sim", "users": 6, "count": 2, "first_seed": 1},
           {"family": "sakai-sim", "users": 6, "count": 1, "first_seed": 1}]})";

TEST(ExperimentCli, ADryRunCountsTheCellsAndCreatesNoDatabase) {
  const nctd::testing::TempDir dir("cli-experiment-dry");
  const std::string config = dir.write("cli.json", kCampaign), db = dir / "cli.db";
  CliRun r = run_nctd("experiment " + config + " --dry-run --db " + db + " --jobs 2");
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("| insertion | 3 | 0 | 3 |"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("| total | 6 | 0 | 6 |"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("unknown"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(db));
  r = run_nctd("experiment " + config + " --db " + db + " -q");
  ASSERT_EQ(r.code, 0) << r.out;
  r = run_nctd("experiment " + config + " --dry-run --db " + db);
  EXPECT_NE(r.out.find("| total | 6 | 6 | 0 |"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("nothing left to run"), std::string::npos) << r.out;
}

TEST(ExperimentCli, ThePaperLayoutPrintsRegionsAndWritesLatex) {
  const nctd::testing::TempDir dir("cli-experiment-paper");
  const std::string config = dir.write("cli.json", kCampaign), db = dir / "cli.db", tex = dir / "t.tex";
  ASSERT_EQ(run_nctd("experiment " + config + " --db " + db + " -q").code, 0);
  CliRun r = run_nctd("experiment report " + db + " --layout paper --latex " + tex);
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("| N | method | Gunma MeanOT |"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("Osaka Viol.%"), std::string::npos) << r.out;
  std::stringstream text;
  text << std::ifstream(tex).rdbuf();
  EXPECT_NE(text.str().find("\\begin{tabular}"), std::string::npos) << text.str();
  EXPECT_NE(text.str().find("\\multicolumn{6}{c|}{Gunma}"), std::string::npos) << text.str();
  // The default layout is unchanged: a row per set and method.
  r = run_nctd("experiment report " + db);
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("| set | N | method |"), std::string::npos) << r.out;
}

TEST(ExperimentCli, AnUnknownLayoutOrLatexWithoutThePaperLayoutExitsTwoNamingTheOption) {
  CliRun r = run_nctd("experiment report nowhere.db --layout papers");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("--layout"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("not a layout"), std::string::npos) << r.out;
  r = run_nctd("experiment report nowhere.db --latex t.tex");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("--latex"), std::string::npos) << r.out;
  r = run_nctd("experiment report --help");
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.out.find("--layout"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("Osaka = sakai-sim"), std::string::npos) << r.out;
}

}  // namespace
