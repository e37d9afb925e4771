#include "experiment/report.h"

#include <fmt/core.h>

#include <algorithm>
#include <array>
#include <filesystem>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <tuple>

#include "io/files.h"

namespace nctd::experiment {

std::vector<ReportRow> report_rows(const std::vector<CellRow>& cells) {
  // The best known OT of each instance, over every feasible run of every method.
  std::map<std::string, double> best_known;
  for (const CellRow& c : cells)
    if (c.feasible) {
      auto [it, fresh] = best_known.try_emplace(c.instance, c.ot);
      if (!fresh) it->second = std::min(it->second, c.ot);
    }
  // The best run (least objective) per (set, method, instance); rows in the order they first appear.
  struct Group {
    ReportRow row;
    std::map<std::string, const CellRow*> best;  // instance -> best feasible run (nullptr: none yet)
    double seconds = 0;
  };
  std::vector<Group> groups;
  std::map<std::pair<std::string, std::string>, size_t> index;
  for (const CellRow& c : cells) {
    const auto key = std::make_pair(c.set, c.method);
    auto it = index.find(key);
    if (it == index.end()) {
      it = index.emplace(key, groups.size()).first;
      groups.push_back({});
      groups.back().row.set = c.set;
      groups.back().row.method = c.method;
      groups.back().row.users = c.users;
    }
    Group& g = groups[it->second];
    ++g.row.runs;
    g.seconds += c.seconds;
    const CellRow*& best = g.best[c.instance];
    if (c.feasible && (!best || c.objective < best->objective)) best = &c;
  }
  std::vector<ReportRow> out;
  for (Group& g : groups) {
    ReportRow& r = g.row;
    r.instances = static_cast<int>(g.best.size());
    double ratio = 0;
    for (const auto& [instance, best] : g.best) {
      if (!best) continue;
      ++r.solved;
      r.mean_ot += best->mean_ot;
      r.max_ot += best->max_ot;
      r.ot += best->ot;
      ratio += best_known.at(instance) > 0 ? best->ot / best_known.at(instance) : 1;
    }
    if (r.solved > 0) {
      r.mean_ot /= r.solved;
      r.max_ot /= r.solved;
      r.ot /= r.solved;
      r.ratio_to_best = ratio / r.solved;
    }
    r.viol_pct = r.instances > 0 ? 100.0 * (r.instances - r.solved) / r.instances : 0;
    r.seconds_per_run = r.runs > 0 ? g.seconds / r.runs : 0;
    out.push_back(r);
  }
  return out;
}

namespace {

// A figure the method recorded in its plan's "stats" (none without a feasible plan).
std::optional<double> plan_stat(const CellRow& c, const char* name) {
  if (!c.feasible || c.plan.empty()) return std::nullopt;
  const nlohmann::json plan = nlohmann::json::parse(c.plan);
  if (!plan.contains("stats") || !plan["stats"].contains(name)) return std::nullopt;
  return plan["stats"][name].get<double>();
}

}  // namespace

std::vector<IterationRow> iteration_rows(const std::vector<CellRow>& cells) {
  auto iterations_of = [](const CellRow& c) { return plan_stat(c, "algorithm1_iterations"); };
  // The methods with Algorithm 1: any of their plans records its iterations.
  std::set<std::string> with_iterations;
  for (const CellRow& c : cells)
    if (iterations_of(c)) with_iterations.insert(c.method);
  std::vector<IterationRow> out;
  std::map<std::pair<std::string, std::string>, size_t> index;
  std::vector<std::array<int, 2>> counts;
  for (const CellRow& c : cells) {
    if (!with_iterations.count(c.method)) continue;
    const auto key = std::make_pair(c.set, c.method);
    auto it = index.find(key);
    if (it == index.end()) {
      it = index.emplace(key, out.size()).first;
      out.push_back({c.set, c.method});
      counts.push_back({0, 0});
    }
    IterationRow& r = out[it->second];
    ++r.runs;
    const std::optional<double> iterations = iterations_of(c);
    for (int k = 1; k <= 2; ++k)
      if (iterations && *iterations <= k) {
        ++counts[it->second][static_cast<size_t>(k - 1)];
        (k == 1 ? r.seconds_after_1 : r.seconds_after_2) += c.seconds;
      }
  }
  for (size_t i = 0; i < out.size(); ++i) {
    IterationRow& r = out[i];
    const auto [one, two] = counts[i];
    r.feasible_after_1_pct = 100.0 * one / r.runs;
    r.feasible_after_2_pct = 100.0 * two / r.runs;
    r.seconds_after_1 = one > 0 ? r.seconds_after_1 / one : 0;
    r.seconds_after_2 = two > 0 ? r.seconds_after_2 / two : 0;
  }
  return out;
}

namespace {

// The policy.d_h of the config.json in the run directory a learned dispatcher's "model" option names
// (learn/torch/training_loop.cpp writes the run's settings there); a model named by its file, a directory
// without one or anything unreadable: unknown.
std::optional<int> model_directory_width(const CellRow& c) {
  if (c.method_name != "model" || !c.options.is_object() || !c.options.contains("model") ||
      !c.options["model"].is_string())
    return std::nullopt;
  const std::string file = c.options["model"].get<std::string>() + "/config.json";
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) return std::nullopt;
  try {
    const nlohmann::json meta = nlohmann::json::parse(io::read_text_file(file));
    const nlohmann::json& d_h = meta.at("policy").at("d_h");
    if (d_h.is_number_integer() && d_h.get<int>() > 0) return d_h.get<int>();
  } catch (const std::exception&) {
  }
  return std::nullopt;
}

}  // namespace

std::optional<int> model_width(const CellRow& c) {
  if (const std::optional<double> d_h = plan_stat(c, "model_d_h")) return static_cast<int>(*d_h);
  return model_directory_width(c);
}

std::vector<EmbeddingRow> embedding_rows(const std::vector<CellRow>& cells) {
  std::map<std::string, int> width;  // method label -> the model's d_h (0: a learned dispatcher's, unknown)
  for (const CellRow& c : cells)
    if (const std::optional<double> d_h = plan_stat(c, "model_d_h")) width.emplace(c.method, static_cast<int>(*d_h));
  // A learned dispatcher without a recorded width: its run directory's, read once per method.
  for (const CellRow& c : cells)
    if (c.method_name == "model" && !width.count(c.method)) width[c.method] = model_directory_width(c).value_or(0);
  std::vector<EmbeddingRow> out;
  std::vector<std::string> sets;  // in the order they first appear
  for (const ReportRow& r : report_rows(cells)) {
    if (std::find(sets.begin(), sets.end(), r.set) == sets.end()) sets.push_back(r.set);
    if (width.count(r.method)) out.push_back({r, width.at(r.method)});
  }
  auto set_order = [&](const std::string& set) { return std::find(sets.begin(), sets.end(), set) - sets.begin(); };
  std::stable_sort(out.begin(), out.end(), [&](const EmbeddingRow& a, const EmbeddingRow& b) {
    return std::make_tuple(set_order(a.row.set), a.d_h <= 0, a.d_h) <
           std::make_tuple(set_order(b.row.set), b.d_h <= 0, b.d_h);
  });
  return out;
}

std::string embedding_markdown(const std::vector<EmbeddingRow>& rows) {
  std::string s =
      "| set | N | d_h | method | instances | Viol.% | OT | OT / best known | time per run s |\n"
      "|---|---|---|---|---|---|---|---|---|\n";
  for (const EmbeddingRow& e : rows) {
    const ReportRow& r = e.row;
    const bool any = r.solved > 0;
    s += fmt::format("| {} | {} | {} | {} | {} | {:.1f} | {} | {} | {:.3f} |\n", r.set, r.users,
                     e.d_h > 0 ? std::to_string(e.d_h) : "-", r.method, r.instances, r.viol_pct,
                     any ? fmt::format("{:.3f}", r.ot) : "-", any ? fmt::format("{:.4f}", r.ratio_to_best) : "-",
                     r.seconds_per_run);
  }
  return s;
}

std::string iteration_markdown(const std::vector<IterationRow>& rows) {
  std::string s =
      "| set | method | runs | feasible after iteration 1 | time s | feasible after iteration 2 | time s |\n"
      "|---|---|---|---|---|---|---|\n";
  for (const IterationRow& r : rows)
    s += fmt::format("| {} | {} | {} | {:.1f}% | {:.3f} | {:.1f}% | {:.3f} |\n", r.set, r.method, r.runs,
                     r.feasible_after_1_pct, r.seconds_after_1, r.feasible_after_2_pct, r.seconds_after_2);
  return s;
}

std::string report_markdown(const std::vector<ReportRow>& rows) {
  std::string s =
      "| set | N | method | instances | runs | Viol.% | MeanOT | MaxOT | OT | OT / best known | time per run s |\n"
      "|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const ReportRow& r : rows) {
    const bool any = r.solved > 0;
    s += fmt::format("| {} | {} | {} | {} | {} | {:.1f} | {} | {} | {} | {} | {:.3f} |\n", r.set, r.users, r.method,
                     r.instances, r.runs, r.viol_pct, any ? fmt::format("{:.3f}", r.mean_ot) : "-",
                     any ? fmt::format("{:.3f}", r.max_ot) : "-", any ? fmt::format("{:.3f}", r.ot) : "-",
                     any ? fmt::format("{:.4f}", r.ratio_to_best) : "-", r.seconds_per_run);
  }
  return s;
}

std::string report_csv(const std::vector<ReportRow>& rows) {
  std::string s = "set,users,method,instances,runs,solved,viol_pct,mean_ot,max_ot,ot,ratio_to_best,seconds_per_run\n";
  for (const ReportRow& r : rows)
    s += fmt::format("{},{},{},{},{},{},{:.4f},{:.6f},{:.6f},{:.6f},{:.6f},{:.6f}\n", r.set, r.users, r.method,
                     r.instances, r.runs, r.solved, r.viol_pct, r.mean_ot, r.max_ot, r.ot, r.ratio_to_best,
                     r.seconds_per_run);
  return s;
}

}  // namespace nctd::experiment
