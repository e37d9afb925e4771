#include "experiment/report.h"

#include <fmt/core.h>

#include <limits>
#include <map>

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
