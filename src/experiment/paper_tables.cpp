#include "experiment/paper_tables.h"

#include <fmt/core.h>

#include <algorithm>
#include <map>

#include "core/errors.h"

namespace nctd::experiment {

namespace {

using nlohmann::json;

template <typename T>
void add_unique(std::vector<T>& v, const T& x) {
  if (std::find(v.begin(), v.end(), x) == v.end()) v.push_back(x);
}

// The block of rows of one N: methods (in the layout's order) that have a row of this N in some group.
template <typename Row, typename CellsOf>
std::vector<GroupedTable::Row> method_rows(const PaperLayout& layout, const std::vector<Row>& rows, int users,
                                           const std::vector<std::string>& methods, const CellsOf& cells_of,
                                           size_t columns) {
  std::vector<GroupedTable::Row> out;
  for (const std::string& method : methods) {
    GroupedTable::Row line;
    line.cells.assign(layout.groups.size() * columns, "");
    bool any = false;
    for (const Row& r : rows) {
      const PaperLayout::Place* p = layout.place_of(r.set);
      if (!p || p->users != users || r.method != method) continue;
      const size_t g =
          static_cast<size_t>(std::find(layout.groups.begin(), layout.groups.end(), p->group) - layout.groups.begin());
      const std::vector<std::string> cells = cells_of(r);
      std::copy(cells.begin(), cells.end(), line.cells.begin() + static_cast<long>(g * columns));
      any = true;
    }
    if (!any) continue;
    line.stub = {std::to_string(users), method};
    out.push_back(std::move(line));
  }
  return out;
}

}  // namespace

std::string region_of(const std::string& family) {
  if (family == "maebashi-sim") return "Gunma";
  if (family == "sakai-sim") return "Osaka";
  return family;
}

const PaperLayout::Place* PaperLayout::place_of(const std::string& set) const {
  for (const Place& p : sets)
    if (p.set == set) return &p;
  return nullptr;
}

PaperLayout paper_layout(const json& config, const std::vector<ReportRow>& rows) {
  PaperLayout l;
  if (config.contains("methods"))
    for (const json& m : config["methods"]) add_unique(l.methods, m.value("label", std::string()));
  for (const ReportRow& r : rows) add_unique(l.methods, r.method);
  auto users_in_rows = [&](const std::string& set) {
    for (const ReportRow& r : rows)
      if (r.set == set) return r.users;
    return -1;  // no rows: the set is left out
  };
  auto add_place = [&](const std::string& label, const std::string& group, int users) {
    if (users < 0 || l.place_of(label)) return;
    l.sets.push_back({label, group, users});
  };
  if (config.contains("sets"))
    for (const json& s : config["sets"]) {
      const std::string label = s.value("label", std::string());
      if (s.contains("family") && s["family"].is_string() && s.contains("users") && s["users"].is_number()) {
        const std::string family = s["family"].get<std::string>();
        const int users = s["users"].get<int>();
        // A set given its own label is shown under it; the default label (family-N) stands for the region.
        const bool default_label = label == family + "-" + std::to_string(users);
        add_place(label, default_label ? region_of(family) : label, users_in_rows(label) < 0 ? -1 : users);
      } else {
        add_place(label, label, users_in_rows(label));
      }
    }
  for (const ReportRow& r : rows) add_place(r.set, r.set, r.users);  // a set the configuration does not name
  // Two sets in one group and N would share cells: both are shown under their labels.
  std::map<std::pair<std::string, int>, int> count;
  for (const PaperLayout::Place& p : l.sets) ++count[{p.group, p.users}];
  for (PaperLayout::Place& p : l.sets)
    if (count[{p.group, p.users}] > 1) p.group = p.set;
  for (const PaperLayout::Place& p : l.sets) {
    add_unique(l.groups, p.group);
    add_unique(l.sizes, p.users);
  }
  std::sort(l.sizes.begin(), l.sizes.end());
  return l;
}

GroupedTable results_table(const PaperLayout& layout, const std::vector<ReportRow>& rows) {
  GroupedTable t;
  t.stub = {{"N", "$N_U$"}, {"method", "Method"}};
  t.groups = layout.groups;
  t.columns = {{"MeanOT", "MeanOT [min.]"},      {"MaxOT", "MaxOT [min.]"},      {"OT", "OT [min.]"},
               {"OT / best known", "OT / best"}, {"time per run s", "Time [s]"}, {"Viol.%", "Viol.~\\%"}};
  t.double_rule_between_blocks = true;
  auto cells_of = [](const ReportRow& r) -> std::vector<std::string> {
    const bool any = r.solved > 0;
    auto figure = [any](double v, const char* f) { return any ? fmt::format(fmt::runtime(f), v) : std::string("-"); };
    return {figure(r.mean_ot, "{:.3f}"),
            figure(r.max_ot, "{:.3f}"),
            figure(r.ot, "{:.3f}"),
            figure(r.ratio_to_best, "{:.4f}"),
            fmt::format("{:.3f}", r.seconds_per_run),
            fmt::format("{:.1f}", r.viol_pct)};
  };
  for (int users : layout.sizes) {
    std::vector<GroupedTable::Row> block = method_rows(layout, rows, users, layout.methods, cells_of, t.columns.size());
    if (!block.empty()) t.blocks.push_back(std::move(block));
  }
  return t;
}

GroupedTable iteration_table(const PaperLayout& layout, const std::vector<IterationRow>& rows) {
  std::vector<std::string> methods;  // those with rows, in the layout's order
  for (const std::string& m : layout.methods)
    for (const IterationRow& r : rows)
      if (r.method == m) add_unique(methods, m);
  const bool several = methods.size() > 1;
  GroupedTable t;
  t.stub = {{"iteration", "Iteration"}, {"N", "$N_U$"}};
  if (several) t.stub.push_back({"method", "Method"});
  t.groups = layout.groups;
  t.columns = {{"feasible %", "Feasibility Rate \\%"}, {"time ms", "Time [ms]"}};
  for (int k = 1; k <= 2; ++k) {
    std::vector<GroupedTable::Row> block;
    for (const std::string& m : methods)
      for (int users : layout.sizes) {
        auto cells_of = [k](const IterationRow& r) -> std::vector<std::string> {
          return {fmt::format("{:.1f}", k == 1 ? r.feasible_after_1_pct : r.feasible_after_2_pct),
                  fmt::format("{:.0f}", 1000 * (k == 1 ? r.seconds_after_1 : r.seconds_after_2))};
        };
        for (GroupedTable::Row& line : method_rows(layout, rows, users, {m}, cells_of, t.columns.size())) {
          line.stub = {fmt::format("Iteration {}", k), std::to_string(users)};
          if (several) line.stub.push_back(m);
          block.push_back(std::move(line));
        }
      }
    if (!block.empty()) t.blocks.push_back(std::move(block));
  }
  return t;
}

GroupedTable embedding_table(const PaperLayout& layout, const std::vector<EmbeddingRow>& rows) {
  GroupedTable t;
  t.stub = {{"N", "$N_U$"}, {"d_h", "$d_h$"}, {"method", "Method"}};
  t.groups = layout.groups;
  t.columns = {{"OT", "OT [min.]"}, {"OT / best known", "OT / best"}, {"Viol.%", "Viol.~\\%"}};
  // The methods in order of width (known widths first), then the layout's order.
  std::map<std::string, int> width;
  for (const EmbeddingRow& e : rows) width.emplace(e.row.method, e.d_h);
  std::vector<std::string> methods;
  for (const std::string& m : layout.methods)
    if (width.count(m)) methods.push_back(m);
  std::stable_sort(methods.begin(), methods.end(), [&](const std::string& a, const std::string& b) {
    const int wa = width.at(a), wb = width.at(b);
    return std::make_pair(wa <= 0, wa) < std::make_pair(wb <= 0, wb);
  });
  std::vector<ReportRow> report;
  for (const EmbeddingRow& e : rows) report.push_back(e.row);
  auto cells_of = [](const ReportRow& r) -> std::vector<std::string> {
    const bool any = r.solved > 0;
    return {any ? fmt::format("{:.3f}", r.ot) : "-", any ? fmt::format("{:.4f}", r.ratio_to_best) : "-",
            fmt::format("{:.1f}", r.viol_pct)};
  };
  for (int users : layout.sizes) {
    std::vector<GroupedTable::Row> block = method_rows(layout, report, users, methods, cells_of, t.columns.size());
    for (GroupedTable::Row& line : block) {
      const int d_h = width.at(line.stub[1]);
      line.stub = {line.stub[0], d_h > 0 ? std::to_string(d_h) : "-", line.stub[1]};
    }
    if (!block.empty()) t.blocks.push_back(std::move(block));
  }
  return t;
}

PaperTables paper_tables(const json& config, const std::vector<ReportRow>& rows,
                         const std::vector<IterationRow>& iterations, const std::vector<EmbeddingRow>& widths) {
  const PaperLayout layout = paper_layout(config, rows);
  return {results_table(layout, rows), iteration_table(layout, iterations), embedding_table(layout, widths)};
}

namespace {

struct Titled {
  const GroupedTable* table;
  const char* name;
  const char* title;
};

std::vector<Titled> titled(const PaperTables& t) {
  std::vector<Titled> out;
  auto add = [&](const GroupedTable& table, const char* name, const char* title) {
    if (!table.blocks.empty()) out.push_back({&table, name, title});
  };
  add(t.results, "results", "methods by N and region (Gunma: maebashi-sim, Osaka: sakai-sim)");
  add(t.iterations, "iter_process", "Algorithm 1: runs feasible by iteration 1 and 2, and their mean time");
  add(t.embedding, "difembed", "the learned dispatcher by embedding width d_h");
  return out;
}

}  // namespace

std::string paper_markdown(const PaperTables& tables) {
  std::string s;
  for (const Titled& t : titled(tables))
    s += fmt::format("{}Table \"{}\": {}\n\n{}", s.empty() ? "" : "\n", t.name, t.title, grouped_markdown(*t.table));
  return s;
}

std::string paper_latex(const PaperTables& tables) {
  std::string s;
  for (const Titled& t : titled(tables))
    s += fmt::format("{}% Table \"{}\": {} (nctd experiment report --layout paper)\n{}", s.empty() ? "" : "\n", t.name,
                     t.title, grouped_latex(*t.table));
  return s;
}

ReportLayout parse_layout(const std::string& name) {
  if (name == "sets") return ReportLayout::Sets;
  if (name == "paper") return ReportLayout::Paper;
  throw InputError("--layout", "\"" + name +
                                   "\" is not a layout: sets (the default: a row per test set and method) or paper "
                                   "(the paper's tables: methods as rows per N, a column group per region)");
}

}  // namespace nctd::experiment
