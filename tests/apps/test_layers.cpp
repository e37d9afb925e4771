// docs/ARCHITECTURE.md, "Layers": every include of another folder of src/ points down the list, and the
// third-party headers stay in the folders the page names. Reads the sources themselves, so a new include
// that breaks the layering fails here.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

// Bottom to top, as docs/ARCHITECTURE.md lists them.
const std::vector<std::string> kLayers = {"core",   "io",     "search",     "evo",   "gen",     "milp", "exact",
                                          "engine", "report", "experiment", "learn", "service", "apps"};

int rank_of(const std::string& layer) {
  for (size_t i = 0; i < kLayers.size(); ++i)
    if (kLayers[i] == layer) return static_cast<int>(i);
  return -1;
}

struct Include {
  std::string file;  // relative to src/
  std::string header;
};

std::vector<Include> includes_of_src() {
  std::vector<Include> out;
  const fs::path src = fs::path(NCTD_SOURCE_DIR) / "src";
  for (const auto& entry : fs::recursive_directory_iterator(src)) {
    const std::string ext = entry.path().extension().string();
    if (!entry.is_regular_file() || (ext != ".h" && ext != ".cpp")) continue;
    std::ifstream in(entry.path());
    static const std::regex include(R"(^\s*#\s*include\s*["<]([^">]+)[">])");
    std::smatch m;
    for (std::string line; std::getline(in, line);)
      if (std::regex_search(line, m, include)) out.push_back({fs::relative(entry.path(), src).string(), m[1]});
  }
  return out;
}

std::string folder_of(const std::string& path) { return path.substr(0, path.find('/')); }

TEST(Layers, IncludesPointDown) {
  const std::vector<Include> all = includes_of_src();
  ASSERT_GT(all.size(), 500u);  // the sources were found
  for (const Include& inc : all) {
    const std::string from = folder_of(inc.file), to = folder_of(inc.header);
    if (inc.header.find('/') == std::string::npos || rank_of(to) < 0) continue;  // a library's own header
    ASSERT_GE(rank_of(from), 0) << inc.file << ": a folder docs/ARCHITECTURE.md does not list";
    EXPECT_LE(rank_of(to), rank_of(from)) << inc.file << " includes " << inc.header << ": " << to << " is above "
                                          << from << " in docs/ARCHITECTURE.md's layers";
  }
}

TEST(Layers, ThirdPartyHeadersStayInTheirFolders) {
  // header prefix -> the only place (a prefix of the path under src/) that may include it
  const std::map<std::string, std::vector<std::string>> allowed = {
      {"torch/", {"learn/torch/"}}, {"ATen/", {"learn/torch/"}}, {"coin/", {"milp/"}},
      {"Cbc", {"milp/"}},           {"Clp", {"milp/"}},          {"Osi", {"milp/"}},
      {"Coin", {"milp/"}},          {"httplib.h", {"service/"}}, {"sqlite3.h", {"experiment/"}},
      {"GeographicLib/", {"io/"}},
  };
  for (const Include& inc : includes_of_src())
    for (const auto& [prefix, places] : allowed) {
      if (inc.header.rfind(prefix, 0) != 0) continue;
      bool ok = false;
      for (const std::string& place : places) ok = ok || inc.file.rfind(place, 0) == 0;
      EXPECT_TRUE(ok) << inc.file << " includes " << inc.header << ", which only " << places.front() << " may";
    }
}

}  // namespace
