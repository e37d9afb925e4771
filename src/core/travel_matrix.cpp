#include "core/travel_matrix.h"

#include <cmath>
#include <sstream>

#include "core/errors.h"
#include "core/limits.h"

namespace nctd {

namespace {

std::string num(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

std::string cell(const std::string& path, size_t r, size_t c) {
  return path + "[" + std::to_string(r) + "][" + std::to_string(c) + "]";
}

void require_travel_time(double v, const std::string& path) {
  if (!std::isfinite(v)) throw InputError(path, "must be a finite number, got " + num(v));
  if (v < 0) throw InputError(path, "must be >= 0, got " + num(v));
  if (v > limits::kMaxMinutes) throw InputError(path, limits::above_max_minutes(num(v)));
}

// The same test without building the cell's name, which a day of N = 1000
// would otherwise do a million times: the name only when the value fails.
bool valid_travel_time(double v) { return std::isfinite(v) && v >= 0 && v <= limits::kMaxMinutes; }

}  // namespace

TravelMatrix::TravelMatrix(size_t nodes, std::vector<double> minutes) : nodes_(nodes), minutes_(std::move(minutes)) {
  const std::string path = "travel matrix";
  if (nodes_ == 0) throw InputError(path, "needs at least the facility (1 node)");
  if (minutes_.size() != nodes_ * nodes_)
    throw InputError(path, "has " + std::to_string(minutes_.size()) + " entries, expected " + std::to_string(nodes_) +
                               " x " + std::to_string(nodes_));
  for (size_t r = 0; r < nodes_; ++r)
    for (size_t c = 0; c < nodes_; ++c) {
      const double v = (*this)(r, c);
      if (!valid_travel_time(v)) require_travel_time(v, cell(path, r, c));
      if (r == c && v != 0) throw InputError(cell(path, r, c), "the diagonal must be 0, got " + num(v));
    }
}

TravelMatrix TravelMatrix::from_rows(const std::vector<std::vector<double>>& rows, size_t nodes,
                                     const std::string& path) {
  if (nodes == 0) throw InputError(path, "needs at least the facility (1 node)");
  if (rows.size() != nodes)
    throw InputError(path, "has " + std::to_string(rows.size()) + " rows, expected " + std::to_string(nodes) +
                               " (the facility, then " + std::to_string(nodes - 1) + " users)");
  std::vector<double> minutes(nodes * nodes, 0.0);
  for (size_t r = 0; r < nodes; ++r) {
    if (rows[r].size() != nodes)
      throw InputError(path + "[" + std::to_string(r) + "]",
                       "has " + std::to_string(rows[r].size()) + " columns, expected " + std::to_string(nodes));
    for (size_t c = 0; c < nodes; ++c) {
      if (!valid_travel_time(rows[r][c])) require_travel_time(rows[r][c], cell(path, r, c));
      if (r != c) minutes[r * nodes + c] = rows[r][c];
    }
  }
  return TravelMatrix(nodes, std::move(minutes));
}

}  // namespace nctd
