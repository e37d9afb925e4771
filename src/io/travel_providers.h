#pragma once
// Travel-time providers (SPEC §1): each turns a validated spec (validate_spec)
// into the finished TravelMatrix an Instance stores. Row/column 0 is the
// facility, then the users in listed order. Road-network tables read from a
// file are the fifth provider, in io/travel_table.h.
//
// default_travel_matrix applies the SPEC §1 precedence: the file's
// travel_minutes, else lat/lng geodesics, else planar Euclidean distances.
//
// Detour factor: crow-flies times (geodesic, planar) are multiplied by it, a
// correction for roads not running straight. It must be finite and >= 1, and
// it never applies to a matrix (the file's travel_minutes or a road table),
// whose times already follow roads: asking for one there is an error rather
// than silently ignored. A factor of exactly 1 changes no bit of any time.
//
// A crow-flies time above limits::kMaxMinutes (far homes at a crawling speed)
// is an InputError naming both locations: "facility -> users[3] (\"u04\")".
#include "core/instance.h"
#include "core/travel_matrix.h"

namespace nctd::io {

// Distance in km between two points: Karney's geodesic on the WGS84 ellipsoid
// (GeographicLib) for LatLng, Euclidean for Planar.
double point_distance_km(CoordKind kind, const Point& p, const Point& q);
// point_distance_km / speed_kmh, in minutes.
double point_travel_minutes(CoordKind kind, const Point& p, const Point& q, double speed_kmh);

// The file's travel_minutes (which must be present), diagonal taken as 0.
// Errors name "travel_minutes[r][c]".
TravelMatrix explicit_travel_matrix(const InstanceSpec& spec);
// Geodesic minutes at params.speed_kmh between lat/lng locations, times detour.
TravelMatrix geodesic_travel_matrix(const InstanceSpec& spec, double detour = 1, unsigned threads = 0);
// Euclidean minutes at params.speed_kmh between x/y locations (km), times detour.
// Both compute each pair once; threads 0 = one for small days, else the machine's (at most 8): the matrix is
// the same on any number of threads.
TravelMatrix planar_travel_matrix(const InstanceSpec& spec, double detour = 1, unsigned threads = 0);

// The SPEC §1 default for the spec (precedence above). InputError "detour"
// for a factor that is not finite and >= 1, or != 1 with travel_minutes.
TravelMatrix default_travel_matrix(const InstanceSpec& spec, double detour = 1);

// InputError at `path` unless detour is finite and >= 1.
void check_detour(double detour, const std::string& path);

}  // namespace nctd::io
