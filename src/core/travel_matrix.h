#pragma once
// The day's travel times in minutes (SPEC §1) as a finished value: row and
// column 0 are the facility, then the users in listed order; the matrix may
// be asymmetric. Core only stores and reads it. Computing it (from the file's
// travel_minutes, from coordinates, from a road-network table) is the job of
// the providers in io/travel_providers.h and io/travel_table.h, so core needs
// no geodesy library and copying an Instance copies numbers, never
// recomputes them.
#include <cstddef>
#include <string>
#include <vector>

namespace nctd {

class TravelMatrix {
 public:
  // minutes holds nodes x nodes entries, row-major. Throws InputError naming
  // the cell ("travel matrix[2][3]") unless nodes >= 1, every entry is finite
  // and in [0, limits::kMaxMinutes], and the diagonal is 0.
  TravelMatrix(size_t nodes, std::vector<double> minutes);

  // From rows as an instance file writes them. Throws InputError with the
  // given JSON path ("travel_minutes", "travel_minutes[2]",
  // "travel_minutes[2][3]") unless there are `nodes` rows of `nodes` finite
  // numbers in [0, limits::kMaxMinutes]. The diagonal is checked like any cell, then taken as 0
  // (a trip from a node to itself takes no time).
  static TravelMatrix from_rows(const std::vector<std::vector<double>>& rows, size_t nodes, const std::string& path);

  size_t nodes() const { return nodes_; }
  double operator()(size_t from, size_t to) const { return minutes_[from * nodes_ + to]; }
  const double* address(size_t from, size_t to) const { return &minutes_[from * nodes_ + to]; }
  const std::vector<double>& row_major() const { return minutes_; }

  bool operator==(const TravelMatrix&) const = default;

 private:
  size_t nodes_;
  std::vector<double> minutes_;
};

}  // namespace nctd
