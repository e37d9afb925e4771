#include "milp/solution_file.h"

#include <CoinMessageHandler.hpp>
#include <CoinMpsIO.hpp>
#include <cmath>
#include <cstdlib>
#include <sstream>
#include <unordered_set>

#include "core/errors.h"
#include "core/fmt_detail.h"
#include "io/files.h"
#include "milp/solution_mapping.h"

namespace nctd::milp {

namespace {

std::string trim(const std::string& s) {
  const size_t b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t\r") - b + 1);
}

bool starts_with(const std::string& s, const std::string& prefix) { return s.rfind(prefix, 0) == 0; }

std::vector<std::string> fields(const std::string& line) {
  std::istringstream in(line);
  std::vector<std::string> out;
  for (std::string f; in >> f;) out.push_back(f);
  return out;
}

// The number a whole field spells, else nullopt ("1e-5", "inf" and "nan" are refused where they make no sense).
std::optional<double> number(const std::string& s) {
  if (s.empty()) return std::nullopt;
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (end != s.c_str() + s.size() || !std::isfinite(v)) return std::nullopt;
  return v;
}

class Reader {
 public:
  Reader(const std::string& text, std::string where) : where_(std::move(where)) {
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);) lines_.push_back(trim(line));
  }
  size_t size() const { return lines_.size(); }
  const std::string& line(size_t i) const { return lines_[i]; }
  [[noreturn]] void fail(size_t i, const std::string& why) const {
    throw InputError(where_ + ":" + std::to_string(i + 1), why);
  }
  [[noreturn]] void fail(const std::string& why) const { throw InputError(where_, why); }
  double number_at(size_t i, const std::string& field) const {
    if (std::optional<double> v = number(field)) return *v;
    fail(i, "'" + field + "' is not a number");
  }
  void put(SolverSolution& s, size_t i, const std::string& name, const std::string& value) {
    if (!seen_.insert(name).second) fail(i, "column " + name + " appears twice");
    s.values.push_back({name, number_at(i, value), static_cast<int>(i) + 1});
  }
  // The first non-empty line at or after i.
  size_t next(size_t i) const {
    while (i < lines_.size() && lines_[i].empty()) ++i;
    return i;
  }

 private:
  std::string where_;
  std::vector<std::string> lines_;
  std::unordered_set<std::string> seen_;
};

// "Optimal - objective value 31.93333333", "Stopped on time - objective value 35", "Infeasible - objective value ...".
// "Stopped on time (no integer solution - continuous used) - objective value -78.8": the LP relaxation's values.
void parse_cbc(Reader& r, size_t first, SolverSolution& s) {
  s.solver = "CBC";
  const std::string& head = r.line(first);
  const size_t at = head.rfind("objective value");
  const size_t dash = at == std::string::npos ? std::string::npos : head.rfind(" - ", at);
  s.status = trim(head.substr(0, dash != std::string::npos ? dash : at));
  if (at != std::string::npos) s.objective = number(trim(head.substr(at + 15)));
  const std::string lower = [&] {
    std::string l = s.status;
    for (char& c : l) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return l;
  }();
  if (lower.find("infeasible") != std::string::npos || lower.find("unbounded") != std::string::npos ||
      lower.find("no integer solution") != std::string::npos)
    r.fail(first, "CBC found no solution (\"" + s.status + "\")");
  for (size_t i = first + 1; i < r.size(); ++i) {
    if (r.line(i).empty()) continue;
    std::vector<std::string> f = fields(r.line(i));
    // CBC marks values outside their bounds (or fractional integers) with "**" before the index.
    if (!f.empty() && f.front() == "**") f.erase(f.begin());
    if (f.size() < 3 || !number(f[0])) r.fail(i, "expected 'index name value [reduced cost]', got '" + r.line(i) + "'");
    r.put(s, i, f[1], f[2]);
  }
}

void parse_highs(Reader& r, size_t first, SolverSolution& s) {
  s.solver = "HiGHS";
  size_t i = r.next(first + 1);
  if (i < r.size()) s.status = r.line(i);
  for (++i; i < r.size() && !starts_with(r.line(i), "# Primal solution values"); ++i) {
  }
  if (i == r.size()) r.fail("HiGHS file without '# Primal solution values'");
  i = r.next(i + 1);
  if (i == r.size() || r.line(i) == "None") r.fail(i, "HiGHS found no solution (model status \"" + s.status + "\")");
  if (r.line(i) == "Infeasible")  // the primal solution's own status
    r.fail(i, "HiGHS's primal solution is infeasible (model status \"" + s.status + "\")");
  if (r.line(i) == "Feasible") ++i;
  for (; i < r.size() && !starts_with(r.line(i), "# Columns"); ++i) {
    const std::vector<std::string> f = fields(r.line(i));
    if (f.size() == 2 && f[0] == "Objective") s.objective = r.number_at(i, f[1]);
  }
  if (i == r.size()) r.fail("HiGHS file without '# Columns'");
  const std::vector<std::string> head = fields(r.line(i));
  if (head.size() != 3 || !number(head[2])) r.fail(i, "expected '# Columns N'");
  const long columns = std::lround(*number(head[2]));
  for (long c = 0; c < columns; ++c) {
    ++i;
    if (i >= r.size())
      r.fail("HiGHS file ends after " + std::to_string(c) + " of its " + std::to_string(columns) + " columns");
    const std::vector<std::string> f = fields(r.line(i));
    if (f.size() != 2) r.fail(i, "expected 'name value', got '" + r.line(i) + "'");
    r.put(s, i, f[0], f[1]);
  }
}

// Gurobi's .sol: comment lines (# Objective value = v) and "name value" rows. SCIP's: two head lines, then
// "name value (obj:c)".
void parse_name_value(Reader& r, size_t first, SolverSolution& s, bool scip) {
  s.solver = scip ? "SCIP" : "Gurobi";
  for (size_t i = first; i < r.size(); ++i) {
    const std::string& l = r.line(i);
    if (l.empty()) continue;
    if (scip && starts_with(l, "solution status:")) {
      s.status = trim(l.substr(16));
      if (s.status.find("infeasible") != std::string::npos || s.status.find("no solution") != std::string::npos)
        r.fail(i, "SCIP found no solution (\"" + s.status + "\")");
      continue;
    }
    if (scip && starts_with(l, "no solution available")) r.fail(i, "SCIP found no solution (\"" + s.status + "\")");
    if (scip && starts_with(l, "objective value:")) {
      s.objective = r.number_at(i, trim(l.substr(16)));
      continue;
    }
    if (l.front() == '#') {
      const size_t at = l.find("Objective value =");
      if (at != std::string::npos) s.objective = r.number_at(i, trim(l.substr(at + 17)));
      continue;
    }
    const std::vector<std::string> f = fields(l);
    if (f.size() < 2 || (!scip && f.size() != 2)) r.fail(i, "expected 'name value', got '" + l + "'");
    r.put(s, i, f[0], f[1]);
  }
}

}  // namespace

SolverSolution parse_solver_solution(const std::string& text, const std::string& where) {
  Reader r(text, where);
  SolverSolution s;
  const size_t first = r.next(0);
  if (first == r.size()) r.fail("empty solution file");
  const std::string& head = r.line(first);
  if (starts_with(head, "Model status"))
    parse_highs(r, first, s);
  else if (starts_with(head, "solution status:"))
    parse_name_value(r, first, s, /*scip=*/true);
  else if (starts_with(head, "# Solution for model") || starts_with(head, "# Objective value"))
    parse_name_value(r, first, s, /*scip=*/false);
  else if (head.find("objective value") != std::string::npos || starts_with(head, "Infeasible") ||
           starts_with(head, "Integer infeasible"))
    parse_cbc(r, first, s);
  else
    r.fail(first, "not a CBC, HiGHS, Gurobi or SCIP solution file (its first line is '" + head + "')");
  return s;
}

SolverSolution read_solver_solution(const std::string& path) {
  return parse_solver_solution(io::read_text_file(path), path);
}

namespace {

struct MpsColumns {
  std::vector<std::string> names;
  std::vector<double> objective, lower, upper;
};

// Keeps CoinMpsIO's first complaint for our message instead of printing it.
class FirstMessage : public CoinMessageHandler {
 public:
  int print() override {
    if (first.empty()) first = trim(messageBuffer());
    return 0;
  }
  std::string first;
};

MpsColumns read_mps_columns(const std::string& path) {
  io::read_text_file(path);  // the same checks (exists, regular, size) and messages as every input
  CoinMpsIO mps;
  FirstMessage messages;
  mps.passInMessageHandler(&messages);
  if (mps.readMps(path.c_str(), "") != 0)
    throw InputError(path, "not a readable MPS file" + (messages.first.empty() ? "" : " (" + messages.first + ")"));
  MpsColumns out;
  for (int c = 0; c < mps.getNumCols(); ++c) {
    out.names.emplace_back(mps.columnName(c));
    out.objective.push_back(mps.getObjCoefficients()[c]);
    out.lower.push_back(mps.getColLower()[c]);
    out.upper.push_back(mps.getColUpper()[c]);
  }
  return out;
}

}  // namespace

ImportedSolution import_solver_solution(const Instance& inst, const Objective& objective, const std::string& mps_path,
                                        const std::string& solution_path) {
  const Model model(inst, ModelOptions{}, objective);  // columns and costs do not depend on the model options
  const LinearProgram& lp = model.lp();
  const MpsColumns mps = read_mps_columns(mps_path);
  if (static_cast<int>(mps.names.size()) != lp.num_cols())
    throw InputError(mps_path,
                     "has " + std::to_string(mps.names.size()) + " columns, this day's MILP has " +
                         std::to_string(lp.num_cols()) +
                         ": it was exported from another day (or with a deviation weight, which adds columns)");
  auto close = [](double a, double b) { return std::fabs(a - b) <= 1e-9 * std::max(1.0, std::fabs(b)); };
  // A bound beyond CoinMpsIO's infinity reads back as its infinity (1e30); nctd's own are infinite.
  auto bound = [](double v) { return std::fabs(v) >= 1e30 ? std::copysign(kInf, v) : v; };
  for (int c = 0; c < lp.num_cols(); ++c) {
    if (mps.names[c] != lp.col_names[c])
      throw InputError(mps_path, "column " + std::to_string(c + 1) + " is " + mps.names[c] + ", this day's MILP has " +
                                     lp.col_names[c] + " there: it was exported from another day");
    if (!close(mps.objective[c], lp.obj[c]))
      throw InputError(mps_path, "the objective coefficient of " + lp.col_names[c] + " is " +
                                     detail::fmtnum(mps.objective[c]) + ", this day's MILP has " +
                                     detail::fmtnum(lp.obj[c]) +
                                     ": it was exported with other weights (give them with --weights) or from another "
                                     "version of the day (other travel times or tasks)");
    const double lo = bound(mps.lower[c]), hi = bound(mps.upper[c]);
    if (!(lo == lp.col_lb[c] || close(lo, lp.col_lb[c])) || !(hi == lp.col_ub[c] || close(hi, lp.col_ub[c])))
      throw InputError(mps_path, "the bounds of " + lp.col_names[c] + " are [" + detail::fmtnum(lo) + ", " +
                                     detail::fmtnum(hi) + "], this day's MILP has [" + detail::fmtnum(lp.col_lb[c]) +
                                     ", " + detail::fmtnum(lp.col_ub[c]) +
                                     "]: it was exported from another version of the day (other windows or arrive_by)");
  }
  ImportedSolution out;
  out.file = read_solver_solution(solution_path);
  std::unordered_map<std::string, int> index;
  for (int c = 0; c < lp.num_cols(); ++c) index.emplace(lp.col_names[c], c);
  std::vector<double> values(static_cast<size_t>(lp.num_cols()), 0.0);
  for (const SolverSolution::Value& v : out.file.values) {
    const std::string at = solution_path + ":" + std::to_string(v.line);
    const auto it = index.find(v.name);
    if (it == index.end()) throw InputError(at, "column " + v.name + " is not in the MPS file's model");
    const int c = it->second;
    // The solvers' own feasibility tolerances are about 1e-6; a value further out is not a solution of this model.
    const double tol = 1e-5 * std::max(1.0, std::fabs(v.value));
    if (v.value < lp.col_lb[c] - tol || v.value > lp.col_ub[c] + tol)
      throw InputError(at, v.name + " is " + detail::fmtnum(v.value) + ", outside its bounds [" +
                               detail::fmtnum(lp.col_lb[c]) + ", " + detail::fmtnum(lp.col_ub[c]) + "]");
    if (lp.integer[c] && std::fabs(v.value - std::round(v.value)) > 1e-4)
      throw InputError(at, "binary " + v.name + " is " + detail::fmtnum(v.value) + ", not 0 or 1");
    values[static_cast<size_t>(c)] = v.value;
  }
  std::string why;
  std::optional<Solution> plan = decode_solution(model, values, &why);
  if (!plan) throw InputError(solution_path, "its arcs do not form a plan: " + why);
  plan->method = "milp-import";
  if (out.file.objective) plan->stats["solver_objective"] = *out.file.objective;
  out.plan = std::move(*plan);
  return out;
}

}  // namespace nctd::milp
