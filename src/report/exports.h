#pragma once
// `nctd export`: a scored plan for other tools. GeoJSON (RFC 7946: WGS 84,
// [lng, lat]) holds the facility and each stop as Points with their
// properties and each route as a LineString from the facility through its
// homes and back; it needs a day in lat/lng. The CSV schedule is one row per
// stop (the columns of kScheduleCsvHeader), readable back by any spreadsheet.
#include <string>

#include "core/evaluator.h"
#include "core/instance.h"

namespace nctd::report {

// Throws InputError("--format", ...) for a day without lat/lng coordinates.
std::string geojson_export(const Instance& inst, const Evaluation& ev);

inline constexpr const char* kScheduleCsvHeader =
    "vehicle,order,user,name,pickup,window_open,window_close,requested,arrive_by,wheelchair,seats,ride_min,"
    "facility_arrival,notes";
// A drop-off day's schedule: the same columns, the stop time a drop-off and the bound depart_after.
inline constexpr const char* kDropoffScheduleCsvHeader =
    "vehicle,order,user,name,dropoff,window_open,window_close,requested,depart_after,wheelchair,seats,ride_min,"
    "facility_return,notes";
std::string schedule_csv(const Instance& inst, const Evaluation& ev);

}  // namespace nctd::report
