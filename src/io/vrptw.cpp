#include "io/vrptw.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <sstream>

#include "core/errors.h"
#include "core/fmt_detail.h"
#include "core/limits.h"
#include "core/route_rules.h"
#include "core/utf8.h"
#include "io/build_instance.h"
#include "io/files.h"

namespace nctd::io {

namespace {

struct Node {
  int number = 0;  // Solomon's customer number (0: the depot)
  double x = 0, y = 0;
  double demand = 0, ready = 0, due = 0, service = 0;
  int line = 0;
  int file_id = 0;      // the node's number in a VRPLIB file (its row of an explicit matrix)
  bool has_xy = false;  // listed in NODE_COORD_SECTION (Solomon: always)
};

enum class Metric { Exact, Dimacs, Rounded, Floored };

struct Parsed {
  std::string name;
  int vehicles = 0;
  double capacity = 0;
  Metric metric = Metric::Exact;
  double scale = 1;         // FLOOR_2D / EUC_2D: distances are computed on coordinates times this, then divided
  std::vector<Node> nodes;  // depot first
  // EDGE_WEIGHT_TYPE EXPLICIT, FULL_MATRIX: row-major by file node number (1-based), dimension x dimension.
  std::vector<double> matrix;
  int dimension = 0;
};

std::vector<std::string> split_words(const std::string& line) {
  std::istringstream in(line);
  std::vector<std::string> words;
  for (std::string w; in >> w;) words.push_back(w);
  return words;
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    lines.push_back(line);
  }
  return lines;
}

class Reader {
 public:
  explicit Reader(std::string where) : where_(std::move(where)) {}
  [[noreturn]] void fail(int line, const std::string& what) const {
    throw InputError(where_, (line > 0 ? "line " + std::to_string(line) + ": " : std::string()) + what);
  }
  double number(const std::string& word, int line, const char* field) const {
    char* end = nullptr;
    const double v = std::strtod(word.c_str(), &end);
    if (word.empty() || *end != '\0' || !std::isfinite(v))
      fail(line, std::string(field) + ": expected a number, got \"" + word + "\"");
    return v;
  }
  int integer(const std::string& word, int line, const char* field) const {
    const double v = number(word, line, field);
    if (v != std::floor(v) || std::fabs(v) > 1e9)
      fail(line, std::string(field) + ": expected an integer, got \"" + word + "\"");
    return static_cast<int>(v);
  }

 private:
  std::string where_;
};

// Solomon / Gehring-Homberger: a name line, VEHICLE (NUMBER CAPACITY), CUSTOMER
// (CUST NO. XCOORD. YCOORD. DEMAND READY TIME DUE DATE SERVICE TIME), customer 0 the depot.
Parsed parse_solomon(const std::string& text, const Reader& r) {
  Parsed p;
  const std::vector<std::string> lines = lines_of(text);
  enum { Start, Vehicle, Customer } section = Start;
  bool have_fleet = false;
  for (size_t i = 0; i < lines.size(); ++i) {
    const int line = static_cast<int>(i) + 1;
    const std::vector<std::string> w = split_words(lines[i]);
    if (w.empty()) continue;
    if (p.name.empty() && section == Start) {
      p.name = w[0];
      continue;
    }
    if (w[0] == "VEHICLE") {
      section = Vehicle;
      continue;
    }
    if (w[0] == "CUSTOMER") {
      section = Customer;
      continue;
    }
    const bool numeric = std::isdigit(static_cast<unsigned char>(w[0][0])) != 0 || w[0][0] == '-';
    if (!numeric) continue;  // the column headers
    if (section == Vehicle) {
      if (w.size() != 2) r.fail(line, "VEHICLE: expected NUMBER CAPACITY, got " + std::to_string(w.size()) + " fields");
      p.vehicles = r.integer(w[0], line, "NUMBER");
      p.capacity = r.number(w[1], line, "CAPACITY");
      have_fleet = true;
    } else if (section == Customer) {
      if (w.size() != 7)
        r.fail(line, "CUSTOMER: expected 7 fields (number, x, y, demand, ready, due, service), got " +
                         std::to_string(w.size()));
      Node n;
      n.line = line;
      n.number = r.integer(w[0], line, "CUST NO.");
      n.x = r.number(w[1], line, "XCOORD.");
      n.y = r.number(w[2], line, "YCOORD.");
      n.has_xy = true;
      n.demand = r.number(w[3], line, "DEMAND");
      n.ready = r.number(w[4], line, "READY TIME");
      n.due = r.number(w[5], line, "DUE DATE");
      n.service = r.number(w[6], line, "SERVICE TIME");
      p.nodes.push_back(n);
    } else {
      r.fail(line, "numbers before a VEHICLE or CUSTOMER section");
    }
  }
  if (!have_fleet) r.fail(0, "no VEHICLE section (NUMBER CAPACITY)");
  if (p.nodes.empty()) r.fail(0, "no CUSTOMER section");
  if (p.nodes.front().number != 0) r.fail(p.nodes.front().line, "the first customer row must be the depot, number 0");
  return p;
}

// VRPLIB (CVRPTW as LKH-3 writes it): KEY : VALUE lines, then sections of
// "node values..." rows; DEPOT_SECTION lists the depot and ends with -1.
Parsed parse_vrplib(const std::string& text, const Reader& r) {
  Parsed p;
  const std::vector<std::string> lines = lines_of(text);
  std::string section;
  std::map<int, Node> nodes;  // by node number
  std::vector<int> depots;
  bool have_service_section = false, have_windows = false, have_demands = false;
  double global_service = 0;
  std::string edge_type = "EXACT_2D", edge_format;
  int matrix_line = 0;
  auto node = [&](int id, int line) -> Node& {
    Node& n = nodes[id];
    if (n.line == 0) n.line = line;
    return n;
  };
  for (size_t i = 0; i < lines.size(); ++i) {
    const int line = static_cast<int>(i) + 1;
    const std::string& raw = lines[i];
    const std::vector<std::string> w = split_words(raw);
    if (w.empty()) continue;
    if (w[0] == "EOF") break;
    const size_t colon = raw.find(':');
    if (colon != std::string::npos && section.empty()) {
      std::string key = raw.substr(0, colon), value = raw.substr(colon + 1);
      auto trim = [](std::string s) {
        s.erase(0, s.find_first_not_of(" \t"));
        s.erase(s.find_last_not_of(" \t") + 1);
        return s;
      };
      key = trim(key);
      value = trim(value);
      if (key == "NAME") {
        p.name = value;
      } else if (key == "VEHICLES") {
        p.vehicles = r.integer(value, line, "VEHICLES");
      } else if (key == "CAPACITY") {
        p.capacity = r.number(value, line, "CAPACITY");
      } else if (key == "SERVICE_TIME") {
        global_service = r.number(value, line, "SERVICE_TIME");
      } else if (key == "SCALE") {
        p.scale = r.number(value, line, "SCALE");
        if (p.scale <= 0) r.fail(line, "SCALE must be positive");
      } else if (key == "EDGE_WEIGHT_TYPE") {
        edge_type = value;
        if (value != "EUC_2D" && value != "FLOOR_2D" && value != "EXACT_2D" && value != "EXPLICIT")
          r.fail(line, "EDGE_WEIGHT_TYPE " + value + " is not supported (EUC_2D, FLOOR_2D, EXACT_2D, EXPLICIT)");
      } else if (key == "EDGE_WEIGHT_FORMAT") {
        edge_format = value;
        if (value != "FULL_MATRIX") r.fail(line, "EDGE_WEIGHT_FORMAT " + value + " is not supported (FULL_MATRIX)");
      } else if (key == "TYPE") {
        if (value != "CVRPTW" && value != "VRPTW")
          r.fail(line, "TYPE " + value + ": only CVRPTW files are read (--format vrplib)");
      } else if (key == "DIMENSION") {
        p.dimension = r.integer(value, line, "DIMENSION");
        if (p.dimension < 2) r.fail(line, "DIMENSION must be at least 2 (the depot and a customer)");
      } else if (key == "COMMENT") {
      } else {
        r.fail(line, "unknown key " + key + " (a rule nctd would ignore is an error, not a guess)");
      }
      continue;
    }
    if (w[0].size() > 8 && w[0].compare(w[0].size() - 8, 8, "_SECTION") == 0) {
      section = w[0];
      if (section != "NODE_COORD_SECTION" && section != "DEMAND_SECTION" && section != "TIME_WINDOW_SECTION" &&
          section != "SERVICE_TIME_SECTION" && section != "DEPOT_SECTION" && section != "EDGE_WEIGHT_SECTION")
        r.fail(line, section + " is not supported");
      if (section == "EDGE_WEIGHT_SECTION") matrix_line = line;
      continue;
    }
    if (section.empty()) r.fail(line, "expected KEY : VALUE or a section, got \"" + raw + "\"");
    if (section == "EDGE_WEIGHT_SECTION") {  // numbers, row by row, wrapped anyhow
      if (p.dimension < 2) r.fail(line, "EDGE_WEIGHT_SECTION before DIMENSION");
      for (const std::string& word : w) {
        if (p.matrix.size() == static_cast<size_t>(p.dimension) * p.dimension)
          r.fail(line, "EDGE_WEIGHT_SECTION has more than DIMENSION x DIMENSION numbers");
        const double d = r.number(word, line, "edge weight");
        if (d < 0) r.fail(line, "edge weight: must be >= 0, got " + word);
        p.matrix.push_back(d);
      }
      continue;
    }
    const int id = r.integer(w[0], line, "node");
    if (section == "DEPOT_SECTION") {
      if (id == -1) {
        section.clear();
        continue;
      }
      depots.push_back(id);
      continue;
    }
    if (id < 1) r.fail(line, "node numbers start at 1, got " + w[0]);
    auto need = [&](size_t count, const char* what) {
      if (w.size() != count + 1)
        r.fail(line, section + ": expected the node and " + what + ", got " + std::to_string(w.size()) + " fields");
    };
    if (section == "NODE_COORD_SECTION") {
      need(2, "x y");
      Node& n = node(id, line);
      n.x = r.number(w[1], line, "x");
      n.y = r.number(w[2], line, "y");
      n.has_xy = true;
    } else if (section == "DEMAND_SECTION") {
      need(1, "its demand");
      node(id, line).demand = r.number(w[1], line, "demand");
      have_demands = true;
    } else if (section == "TIME_WINDOW_SECTION") {
      need(2, "ready due");
      Node& n = node(id, line);
      n.ready = r.number(w[1], line, "ready");
      n.due = r.number(w[2], line, "due");
      have_windows = true;
    } else if (section == "SERVICE_TIME_SECTION") {
      need(1, "its service time");
      node(id, line).service = r.number(w[1], line, "service time");
      have_service_section = true;
    }
  }
  if (depots.size() != 1) r.fail(0, "DEPOT_SECTION must name exactly one depot, got " + std::to_string(depots.size()));
  if (p.vehicles <= 0) r.fail(0, "VEHICLES is missing (give --vehicles to set the fleet)");
  if (!have_windows) r.fail(0, "no TIME_WINDOW_SECTION (a CVRP without windows is not a VRPTW)");
  if (!have_demands) r.fail(0, "no DEMAND_SECTION");
  const int depot = depots.front();
  if (!nodes.count(depot)) r.fail(0, "the depot, node " + std::to_string(depot) + ", is not listed in any section");
  if (p.dimension > 0 && static_cast<int>(nodes.size()) != p.dimension)
    r.fail(0, "DIMENSION is " + std::to_string(p.dimension) + " but the sections list " + std::to_string(nodes.size()) +
                  " nodes");
  const bool explicit_matrix = edge_type == "EXPLICIT";
  if (explicit_matrix) {
    if (edge_format.empty()) r.fail(0, "EDGE_WEIGHT_TYPE EXPLICIT needs EDGE_WEIGHT_FORMAT : FULL_MATRIX");
    if (p.dimension == 0) r.fail(0, "EDGE_WEIGHT_TYPE EXPLICIT needs DIMENSION");
    if (p.matrix.size() != static_cast<size_t>(p.dimension) * p.dimension)
      r.fail(matrix_line, "EDGE_WEIGHT_SECTION has " + std::to_string(p.matrix.size()) +
                              " numbers, DIMENSION x DIMENSION is " + std::to_string(p.dimension * p.dimension));
    for (const auto& [id, n] : nodes)
      if (id > p.dimension) r.fail(n.line, "node " + std::to_string(id) + " is beyond DIMENSION");
  } else if (!p.matrix.empty()) {
    r.fail(matrix_line, "EDGE_WEIGHT_SECTION with EDGE_WEIGHT_TYPE " + edge_type + " (only EXPLICIT reads it)");
  } else if (!edge_format.empty()) {
    r.fail(0, "EDGE_WEIGHT_FORMAT applies to EDGE_WEIGHT_TYPE EXPLICIT, not " + edge_type);
  }
  // Coordinates: every node's, or (with an explicit matrix) none.
  const bool any_xy = std::any_of(nodes.begin(), nodes.end(), [](const auto& e) { return e.second.has_xy; });
  for (const auto& [id, n] : nodes)
    if (!n.has_xy && (!explicit_matrix || any_xy))
      r.fail(n.line, "node " + std::to_string(id) + " has no NODE_COORD_SECTION row" +
                         (explicit_matrix ? " (list every node there, or none)" : ""));
  p.metric = edge_type == "EUC_2D" ? Metric::Rounded : edge_type == "FLOOR_2D" ? Metric::Floored : Metric::Exact;
  // The depot first; customers numbered in node order without the depot (depot node 1: node 18 is c17, as in
  // LKH-3's copies of Solomon's files; a depot elsewhere leaves the nodes before it their own numbers).
  Node d = nodes[depot];
  d.number = 0;
  d.service = 0;
  p.nodes.push_back(d);
  p.nodes.front().file_id = depot;
  for (auto& [id, n] : nodes) {
    if (id == depot) continue;
    n.file_id = id;
    n.number = id < depot ? id : id - 1;
    if (!have_service_section) n.service = global_service;
    p.nodes.push_back(n);
  }
  return p;
}

double distance(const Parsed& p, Metric metric, const Node& a, const Node& b) {
  if (!p.matrix.empty()) return p.matrix[static_cast<size_t>(a.file_id - 1) * p.dimension + (b.file_id - 1)];
  const double e = std::hypot(a.x - b.x, a.y - b.y);
  switch (metric) {
    case Metric::Exact:
      return e;
    case Metric::Dimacs:
      return std::floor(10 * e + 1e-9) / 10;
    case Metric::Rounded:
      return std::nearbyint(p.scale * e) / p.scale;
    case Metric::Floored:
      return std::floor(p.scale * e + 1e-9) / p.scale;
  }
  return e;
}

}  // namespace

InstanceSpec import_vrptw_text(const std::string& text, const std::string& where, const VrptwRequest& request) {
  const Reader r(where);
  // Checked first: the name line is copied into the day, whose JSON writer throws on such bytes.
  if (const std::string problem = utf8_problem(text); !problem.empty())
    throw InputError(where, problem + ": the file must be UTF-8");
  Parsed p = request.format == VrptwFormat::Solomon ? parse_solomon(text, r) : parse_vrplib(text, r);
  if (request.vehicles) p.vehicles = *request.vehicles;
  if (p.vehicles <= 0) r.fail(0, "the fleet must have at least one vehicle, got " + std::to_string(p.vehicles));
  if (p.capacity < 1 || p.capacity != std::floor(p.capacity) || p.capacity > kMaxSeats)
    r.fail(0,
           "CAPACITY must be an integer in [1, " + std::to_string(kMaxSeats) + "], got " + detail::fmtnum(p.capacity));
  const Metric metric = request.distances == VrptwDistances::Exact    ? Metric::Exact
                        : request.distances == VrptwDistances::Dimacs ? Metric::Dimacs
                                                                      : p.metric;
  if (p.nodes.size() < 2) r.fail(0, "no customers");
  const Node& depot = p.nodes.front();
  const bool explicit_matrix = !p.matrix.empty();
  if (explicit_matrix && request.distances != VrptwDistances::File)
    r.fail(0,
           "the file gives its distances (EDGE_WEIGHT_TYPE EXPLICIT); --distances exact or dimacs needs coordinates");
  const bool planar = p.nodes.front().has_xy;

  InstanceSpec s;
  s.name = !request.name.empty() ? request.name : p.name;
  if (s.name.empty()) s.name = std::filesystem::path(where).stem().string();
  require_utf8_name(s.name, request.name, where);
  s.params.beta = 0;                     // the depot's due date is the deadline itself
  s.params.gamma = limits::kMaxMinutes;  // no visiting restriction
  s.params.speed_kmh = 60;               // one minute per unit of distance
  s.params.weights.travel = 1;
  s.params.weights.stay = 0;
  s.params.weights.aggregate = Aggregate::Total;
  s.coords = planar ? CoordKind::Planar : CoordKind::None;
  if (planar) s.facility = Point{depot.x, depot.y};
  std::vector<int> seen;
  for (size_t i = 1; i < p.nodes.size(); ++i) {
    const Node& n = p.nodes[i];
    if (std::find(seen.begin(), seen.end(), n.number) != seen.end())
      r.fail(n.line, "customer " + std::to_string(n.number) + " is listed twice");
    seen.push_back(n.number);
    if (n.demand < 1 || n.demand != std::floor(n.demand))
      r.fail(n.line, "customer " + std::to_string(n.number) + ": demand must be a positive integer (seats), got " +
                         detail::fmtnum(n.demand));
    if (n.due < n.ready) r.fail(n.line, "customer " + std::to_string(n.number) + ": due date before ready time");
    UserSpec u;
    u.id = "c" + std::to_string(n.number);
    if (planar) u.location = Point{n.x, n.y};
    // Service cannot start before the vehicle, leaving the depot when it opens, can be there.
    const double reach = depot.ready + distance(p, metric, depot, n);
    u.window = std::make_pair(std::max(n.ready, reach), n.due);
    if (u.window->first > u.window->second)
      r.fail(n.line, "customer " + std::to_string(n.number) + " cannot be reached before its due date " +
                         detail::fmtnum(n.due));
    u.task = n.service;
    u.seats = static_cast<int>(n.demand);
    u.arrive_by = depot.due;
    s.users.push_back(std::move(u));
  }
  for (int k = 0; k < p.vehicles; ++k)
    s.vehicles.push_back({"v" + std::to_string(k + 1), 0, static_cast<int>(p.capacity)});
  if (metric != Metric::Exact || explicit_matrix) {
    std::vector<std::vector<double>> m(p.nodes.size(), std::vector<double>(p.nodes.size(), 0));
    for (size_t a = 0; a < p.nodes.size(); ++a)
      for (size_t b = 0; b < p.nodes.size(); ++b)
        if (a != b) m[a][b] = distance(p, metric, p.nodes[a], p.nodes[b]);
    s.travel_minutes = std::move(m);
  }
  if (request.objective == VrptwObjective::VehiclesThenDistance) {
    // A vehicle costs more than any plan's distance can differ: a trip to every customer and back bounds it
    // (triangle inequality), doubled for rounded distances.
    double bound = 1;
    for (size_t i = 1; i < p.nodes.size(); ++i)
      bound += 2 * (distance(p, metric, depot, p.nodes[i]) + distance(p, metric, p.nodes[i], depot));
    s.params.weights.vehicle = std::ceil(bound);
  }
  try {
    build_instance(s);  // every rule of SPEC §7
  } catch (const InputError& e) {
    throw InputError(where, std::string("the day it gives breaks a rule: ") + e.what());
  }
  return s;
}

InstanceSpec import_vrptw(const VrptwRequest& request) {
  return import_vrptw_text(read_text_file(request.path), request.path, request);
}

}  // namespace nctd::io
