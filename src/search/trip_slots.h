#pragma once
// Second trips (docs/PROBLEM.md "Multi-trip") as the search plans them: a slot per vehicle and trip. The search
// works on the day with each vehicle listed max_trips times (its trip slots, in trip order); the slots of one
// vehicle are chained by the turnaround, which SearchState keeps as each slot's time bounds (search_state.h,
// "Trip slots"). This module builds that day and maps plans between it and the day as given.
#include <vector>

#include "core/instance.h"
#include "core/solution.h"

namespace nctd::search {

struct TripLayout {
  int trips = 1;                     // slots per vehicle (params.max_trips)
  double turnaround = 0;             // minutes at the facility between a return and the next departure
  std::vector<VehicleShift> shifts;  // per vehicle of the day: its shift (the whole day without one)
  int vehicle_of(int slot) const { return slot / trips; }
  int trip_of(int slot) const { return slot % trips; }  // 0: the first trip
  int first_slot(int vehicle) const { return vehicle * trips; }
  int num_vehicles() const { return static_cast<int>(shifts.size()); }
};

TripLayout trip_layout(const Instance& day);

// The day with vehicle k listed as slots k * T .. k * T + T - 1 (T = max_trips; ids "<id> trip <t>", seats and
// shift as k's), one trip each (max_trips 1), everything else as given. Users fixed to a vehicle are not planned
// with trips (engine::solve refuses them), so none is carried over.
Instance trip_slots_day(const Instance& day);

// A plan on the slots as a plan of the day: vehicle = the slot's vehicle, each vehicle's routes in trip order.
std::vector<Route> day_routes(const TripLayout& layout, std::vector<Route> slot_routes);
// A plan of the day on the slots: a vehicle's t-th route (plan order) takes its slot t; routes past max_trips,
// and routes without a vehicle, keep no slot (kNoVehicle), for the caller's repair to place.
std::vector<Route> slot_routes(const TripLayout& layout, const std::vector<Route>& day_routes);

}  // namespace nctd::search
