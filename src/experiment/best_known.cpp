#include "experiment/best_known.h"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <nlohmann/json.hpp>
#include <tuple>

#include "core/errors.h"
#include "io/csv.h"
#include "io/files.h"

namespace nctd::experiment {

namespace {

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// A gap within this (percent) is the best-known value: a one-decimal distance of about 1000 rounds by 0.005 %.
constexpr double kAtBestPct = 0.005;

}  // namespace

std::vector<BestKnown> parse_best_known(const std::string& text, const std::string& path) {
  const std::vector<io::CsvRow> rows = io::parse_csv(text, path);
  auto fail = [&](int line, const std::string& why) -> void {
    throw InputError(path, "line " + std::to_string(line) + ": " + why);
  };
  const std::vector<std::string> header = {"set", "instance", "vehicles", "bks", "convention"};
  if (rows.empty()) throw InputError(path, "empty: expected the header set,instance,vehicles,bks,convention");
  std::vector<std::string> got;
  for (const std::string& f : rows.front().fields) got.push_back(lower(f));
  if (got != header) fail(rows.front().line, "expected the header set,instance,vehicles,bks,convention");
  std::vector<BestKnown> out;
  std::map<std::string, int> seen;
  for (size_t i = 1; i < rows.size(); ++i) {
    const io::CsvRow& r = rows[i];
    if (r.fields.size() != header.size())
      fail(r.line, "expected 5 fields (set,instance,vehicles,bks,convention), got " + std::to_string(r.fields.size()));
    BestKnown b;
    b.set = r.fields[0];
    b.instance = r.fields[1];
    b.convention = r.fields[4];
    char* end = nullptr;
    const double v = std::strtod(r.fields[2].c_str(), &end);
    if (r.fields[2].empty() || *end != '\0' || !(v >= 1) || v != std::floor(v) || v > 1e6)
      fail(r.line, "vehicles: expected a positive integer, got \"" + r.fields[2] + "\"");
    b.vehicles = static_cast<int>(v);
    b.value = std::strtod(r.fields[3].c_str(), &end);
    if (r.fields[3].empty() || *end != '\0' || !std::isfinite(b.value) || b.value <= 0)
      fail(r.line, "bks: expected a positive number, got \"" + r.fields[3] + "\"");
    if (b.instance.empty()) fail(r.line, "instance: empty");
    if (const auto [it, fresh] = seen.emplace(b.instance, r.line); !fresh)
      fail(r.line, "instance " + b.instance + " is listed twice (also line " + std::to_string(it->second) + ")");
    out.push_back(std::move(b));
  }
  return out;
}

std::vector<BestKnown> read_best_known(const std::string& path) {
  return parse_best_known(io::read_text_file(path), path);
}

GapTable gap_table(const std::vector<CellRow>& cells, const std::vector<BestKnown>& best) {
  std::map<std::string, const BestKnown*> by_instance;
  for (const BestKnown& b : best) by_instance[b.instance] = &b;
  GapTable t;
  std::map<std::tuple<std::string, std::string, std::string>, size_t> at;  // (set, method, instance) -> row
  for (const CellRow& c : cells) {
    const auto known = by_instance.find(c.instance);
    if (known == by_instance.end()) {
      if (std::find(t.missing.begin(), t.missing.end(), c.instance) == t.missing.end()) t.missing.push_back(c.instance);
      continue;
    }
    auto [it, fresh] = at.emplace(std::tuple{c.set, c.method, c.instance}, t.rows.size());
    if (fresh) {
      GapRow g;
      g.set = c.set;
      g.method = c.method;
      g.instance = c.instance;
      g.bks = known->second->value;
      g.bks_vehicles = known->second->vehicles;
      g.convention = known->second->convention;
      t.rows.push_back(std::move(g));
    }
    GapRow& g = t.rows[it->second];
    ++g.runs;
    if (!c.feasible || c.plan.empty()) continue;
    const nlohmann::json plan = nlohmann::json::parse(c.plan);
    double distance = 0;
    int vehicles = 0;
    for (const nlohmann::json& r : plan.at("routes"))
      if (!r.at("users").empty()) {
        distance += r.at("travel").get<double>();
        ++vehicles;
      }
    if (!g.feasible || distance < g.distance) {
      g.feasible = true;
      g.distance = distance;
      g.vehicles = vehicles;
      g.gap_pct = 100 * (distance - g.bks) / g.bks;
    }
  }
  return t;
}

std::string gap_markdown(const GapTable& t) {
  std::string s =
      "| set | method | instance | runs | distance | vehicles | best known | its vehicles | gap % |\n"
      "|---|---|---|---|---|---|---|---|---|\n";
  for (const GapRow& r : t.rows)
    s += r.feasible ? fmt::format("| {} | {} | {} | {} | {:.1f} | {} | {} | {} | {:+.3f} |\n", r.set, r.method,
                                  r.instance, r.runs, r.distance, r.vehicles, r.bks, r.bks_vehicles,
                                  std::fabs(r.gap_pct) < 5e-4 ? 0.0 : r.gap_pct)
                    : fmt::format("| {} | {} | {} | {} | - | - | {} | {} | no feasible plan |\n", r.set, r.method,
                                  r.instance, r.runs, r.bks, r.bks_vehicles);
  // Per set and method, in the order they first appear.
  struct Sum {
    std::string set, method;
    int instances = 0, solved = 0, at_best = 0;
    double gap = 0, max_gap = -1e300, vehicles = 0, bks_vehicles = 0;
  };
  std::vector<Sum> sums;
  for (const GapRow& r : t.rows) {
    auto it =
        std::find_if(sums.begin(), sums.end(), [&](const Sum& x) { return x.set == r.set && x.method == r.method; });
    if (it == sums.end()) it = sums.insert(sums.end(), Sum{r.set, r.method});
    ++it->instances;
    if (!r.feasible) continue;
    ++it->solved;
    it->gap += r.gap_pct;
    it->max_gap = std::max(it->max_gap, r.gap_pct);
    it->at_best += r.gap_pct <= kAtBestPct ? 1 : 0;
    it->vehicles += r.vehicles;
    it->bks_vehicles += r.bks_vehicles;
  }
  s += "\n| set | method | instances | solved | mean gap % | max gap % | at best known | vehicles / best known's |\n"
       "|---|---|---|---|---|---|---|---|\n";
  for (const Sum& x : sums)
    s += x.solved
             ? fmt::format("| {} | {} | {} | {} | {:+.3f} | {:+.3f} | {} | {:.3f} |\n", x.set, x.method, x.instances,
                           x.solved, x.gap / x.solved, x.max_gap, x.at_best, x.vehicles / x.bks_vehicles)
             : fmt::format("| {} | {} | {} | 0 | - | - | 0 | - |\n", x.set, x.method, x.instances);
  std::vector<std::string> conventions;
  for (const GapRow& r : t.rows)
    if (std::find(conventions.begin(), conventions.end(), r.convention) == conventions.end())
      conventions.push_back(r.convention);
  for (const std::string& c : conventions) s += "\nbest-known convention: " + c + "\n";
  if (!t.missing.empty()) {
    s += "\nno best-known value for:";
    for (const std::string& m : t.missing) s += " " + m;
    s += "\n";
  }
  return s;
}

std::string gap_csv(const GapTable& t) {
  std::string s = "set,method,instance,runs,feasible,distance,vehicles,bks,bks_vehicles,gap_pct\n";
  for (const GapRow& r : t.rows)
    s += fmt::format("{},{},{},{},{},{},{},{},{},{}\n", io::csv_field(r.set), io::csv_field(r.method),
                     io::csv_field(r.instance), r.runs, r.feasible ? "true" : "false",
                     r.feasible ? fmt::format("{:.6f}", r.distance) : "", r.feasible ? std::to_string(r.vehicles) : "",
                     r.bks, r.bks_vehicles, r.feasible ? fmt::format("{:.6f}", r.gap_pct) : "");
  return s;
}

}  // namespace nctd::experiment
