#include "gen/town_centroids.h"

#include <cstdlib>
#include <fstream>
#include <sstream>

#include "core/errors.h"

#ifndef NCTD_DATA_DIR
#define NCTD_DATA_DIR "data"
#endif

namespace nctd::gen {

namespace {

constexpr const char* kFileName = "town_centroids_maebashi_sakai.csv";

std::vector<std::string> split_csv_line(const std::string& line) {
  // The file has no quoted fields (town names contain no commas).
  std::vector<std::string> fields;
  std::stringstream ss(line);
  std::string field;
  while (std::getline(ss, field, ',')) fields.push_back(field);
  if (!line.empty() && line.back() == ',') fields.emplace_back();
  return fields;
}

double parse_degrees(const std::string& text, const std::string& where) {
  try {
    size_t used = 0;
    const double v = std::stod(text, &used);
    if (used == text.size()) return v;
  } catch (const std::exception&) {
  }
  throw InputError(where, "not a number: \"" + text + "\"");
}

}  // namespace

std::string data_dir() {
  const char* env = std::getenv("NCTD_DATA_DIR");
  return (env && *env) ? std::string(env) : std::string(NCTD_DATA_DIR);
}

std::vector<TownCentroid> load_town_centroids(const std::string& city) {
  const std::string path = data_dir() + "/" + kFileName;
  std::ifstream in(path);
  if (!in) throw InputError(path, "cannot read the town centroids (set NCTD_DATA_DIR to the directory holding it)");
  std::string line;
  std::getline(in, line);  // header: city,ward,town,lat,lng
  std::vector<TownCentroid> towns;
  for (int row = 2; std::getline(in, line); ++row) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    const std::string where = path + ":" + std::to_string(row);
    const auto f = split_csv_line(line);
    if (f.size() != 5) throw InputError(where, "expected 5 fields (city,ward,town,lat,lng)");
    if (f[0] != city) continue;
    towns.push_back({f[0], f[1], f[2], parse_degrees(f[3], where), parse_degrees(f[4], where)});
  }
  if (towns.empty()) throw InputError(path, "no towns of " + city);
  return towns;
}

}  // namespace nctd::gen
