#pragma once
// One tolerance for every comparison of times and costs (docs/ARCHITECTURE.md
// point 12). Times are minutes as doubles (geodesic travel times are not
// integral); a constraint holds when it is violated by at most kTimeEps.
namespace nctd {
inline constexpr double kTimeEps = 1e-6;
}
