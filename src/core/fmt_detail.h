#pragma once
// Number formatting for messages inside core (no fmt dependency in core).
#include <cmath>
#include <cstdio>
#include <string>

namespace nctd::detail {
// Up to 3 decimals, trailing zeros dropped: 2.5 -> "2.5", 3 -> "3".
inline std::string fmtnum(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.3f", v);
  std::string s = buf;
  while (!s.empty() && s.back() == '0') s.pop_back();
  if (!s.empty() && s.back() == '.') s.pop_back();
  return s == "-0" ? "0" : s;
}
// fmtnum, or "-" for a figure that does not exist (an infinite bound or gap).
inline std::string fmtnum_or_dash(double v) { return std::isfinite(v) ? fmtnum(v) : std::string("-"); }
}  // namespace nctd::detail
