#include "io/travel_providers.h"

#include <GeographicLib/Geodesic.hpp>
#include <algorithm>
#include <cmath>
#include <exception>
#include <sstream>
#include <system_error>
#include <thread>

#include "core/errors.h"
#include "core/fmt_detail.h"
#include "core/limits.h"

namespace nctd::io {

namespace {

std::string num(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

// "facility" or "users[3]" ("u04"), the JSON path of a node's location.
std::string node_path(const InstanceSpec& spec, size_t node) {
  if (node == 0) return "facility";
  return "users[" + std::to_string(node - 1) + "] (\"" + spec.users[node - 1].id + "\")";
}

// A derived time must obey the same bound as a given one (TravelMatrix checks
// it again); said here, naming both locations and how the time came about.
double checked_crow_flies_minutes(const InstanceSpec& spec, CoordKind kind, const std::vector<Point>& points, size_t r,
                                  size_t c, double detour) {
  const double minutes = point_travel_minutes(kind, points[r], points[c], spec.params.speed_kmh) * detour;
  if (!(minutes <= limits::kMaxMinutes))  // also NaN
    throw InputError(node_path(spec, r) + " -> " + node_path(spec, c),
                     "travel time of " + num(minutes) + " minutes (" +
                         num(point_distance_km(kind, points[r], points[c])) + " km at params.speed_kmh " +
                         num(spec.params.speed_kmh) + (detour != 1 ? ", detour " + num(detour) : std::string()) +
                         ") exceeds nctd's limit of " + detail::fmtnum(limits::kMaxMinutes) + " minutes");
  return minutes;
}

// Symmetric crow-flies matrix: each pair is computed once, from the lower
// node index to the higher (the order the Instance used before providers, so
// the times stay bit for bit the same).
TravelMatrix crow_flies_matrix(const InstanceSpec& spec, CoordKind kind, double detour, unsigned threads) {
  if (spec.coords != kind)
    throw InputError("facility", std::string("needs ") + (kind == CoordKind::LatLng ? "lat/lng" : "x/y") +
                                     " locations for this travel-time provider");
  check_detour(detour, "detour");
  const size_t nodes = spec.users.size() + 1;
  auto location = [&](size_t node) {
    const std::optional<Point>& p = node == 0 ? spec.facility : spec.users[node - 1].location;
    if (!p) throw InputError(node == 0 ? "facility" : "users[" + std::to_string(node - 1) + "]", "missing location");
    return *p;
  };
  std::vector<Point> points;
  for (size_t node = 0; node < nodes; ++node) points.push_back(location(node));
  std::vector<double> minutes(nodes * nodes, 0.0);
  // Rows are dealt to threads in turn (row r has nodes - r - 1 pairs, so dealing balances the triangle); each
  // cell is one independent computation, so the matrix is the same on any number of threads. Karney's
  // geodesics cost about 0.7 us a pair: 8 s for the 12.5 million pairs of a 5000-user day on one core.
  const size_t pairs = nodes * (nodes - 1) / 2;
  if (threads == 0) threads = pairs < 200000 ? 1u : std::max(1u, std::min(8u, std::thread::hardware_concurrency()));
  std::vector<std::exception_ptr> failed(nodes);  // the first failing pair of each row
  auto fill = [&](unsigned t) {
    for (size_t r = t; r < nodes; r += threads) try {
        for (size_t c = r + 1; c < nodes; ++c)
          minutes[r * nodes + c] = minutes[c * nodes + r] =
              checked_crow_flies_minutes(spec, kind, points, r, c, detour);
      } catch (...) {
        failed[r] = std::current_exception();
      }
  };
  if (threads == 1) {
    fill(0);
  } else {
    std::vector<std::thread> pool;
    unsigned started = 0;
    try {
      for (; started + 1 < threads; ++started) pool.emplace_back(fill, started);
    } catch (const std::system_error&) {  // no more threads: this one deals the rest of the rows
    }
    for (unsigned t = started; t < threads; ++t) fill(t);
    for (std::thread& th : pool) th.join();
  }
  for (const std::exception_ptr& e : failed)  // the same error as one thread meets first, whatever the threads
    if (e) std::rethrow_exception(e);
  return TravelMatrix(nodes, std::move(minutes));
}

}  // namespace

double point_distance_km(CoordKind kind, const Point& p, const Point& q) {
  if (kind == CoordKind::LatLng) {
    double meters = 0;
    GeographicLib::Geodesic::WGS84().Inverse(p.a, p.b, q.a, q.b, meters);
    return meters / 1000.0;
  }
  return std::hypot(p.a - q.a, p.b - q.b);
}

double point_travel_minutes(CoordKind kind, const Point& p, const Point& q, double speed_kmh) {
  return point_distance_km(kind, p, q) / speed_kmh * 60.0;
}

void check_detour(double detour, const std::string& path) {
  if (!std::isfinite(detour) || detour < 1)
    throw InputError(path, "must be a finite factor >= 1 (1 = straight line), got " + num(detour));
}

TravelMatrix explicit_travel_matrix(const InstanceSpec& spec) {
  if (!spec.travel_minutes) throw InputError("travel_minutes", "required for the explicit-matrix provider");
  return TravelMatrix::from_rows(*spec.travel_minutes, spec.users.size() + 1, "travel_minutes");
}

TravelMatrix geodesic_travel_matrix(const InstanceSpec& spec, double detour, unsigned threads) {
  return crow_flies_matrix(spec, CoordKind::LatLng, detour, threads);
}

TravelMatrix planar_travel_matrix(const InstanceSpec& spec, double detour, unsigned threads) {
  return crow_flies_matrix(spec, CoordKind::Planar, detour, threads);
}

TravelMatrix default_travel_matrix(const InstanceSpec& spec, double detour) {
  check_detour(detour, "detour");
  if (spec.travel_minutes) {
    if (detour != 1)
      throw InputError("detour", "applies to travel times computed from locations, not to this day's travel_minutes");
    return explicit_travel_matrix(spec);
  }
  if (spec.coords == CoordKind::LatLng) return geodesic_travel_matrix(spec, detour);
  if (spec.coords == CoordKind::Planar) return planar_travel_matrix(spec, detour);
  throw InputError("facility", "locations are required (lat/lng or x/y) when travel_minutes is absent");
}

}  // namespace nctd::io
