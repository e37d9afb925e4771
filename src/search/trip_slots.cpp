#include "search/trip_slots.h"

#include <algorithm>
#include <string>

namespace nctd::search {

TripLayout trip_layout(const Instance& day) {
  TripLayout layout;
  layout.trips = day.max_trips();
  layout.turnaround = day.turnaround();
  for (int k = 0; k < day.num_vehicles(); ++k) layout.shifts.push_back(day.shift(k));
  return layout;
}

Instance trip_slots_day(const Instance& day) {
  InstanceSpec spec = day.spec();
  const int trips = day.max_trips();
  spec.vehicles.clear();
  for (const VehicleSpec& v : day.spec().vehicles)
    for (int t = 1; t <= trips; ++t) {
      VehicleSpec slot = v;
      slot.id = v.id + " trip " + std::to_string(t);
      spec.vehicles.push_back(std::move(slot));
    }
  spec.params.max_trips = 1;  // the slots are chained by the search, not by the day's rules
  for (UserSpec& u : spec.users) u.vehicle.clear();
  return Instance(std::move(spec), day.travel_matrix());
}

std::vector<Route> day_routes(const TripLayout& layout, std::vector<Route> slot_routes) {
  std::stable_sort(slot_routes.begin(), slot_routes.end(),
                   [](const Route& a, const Route& b) { return a.vehicle < b.vehicle; });
  for (Route& r : slot_routes)
    if (r.vehicle != kNoVehicle) r.vehicle = layout.vehicle_of(r.vehicle);
  return slot_routes;
}

std::vector<Route> slot_routes(const TripLayout& layout, const std::vector<Route>& day_routes) {
  std::vector<int> trips(layout.num_vehicles(), 0);
  std::vector<Route> out;
  for (Route r : day_routes) {
    if (r.vehicle != kNoVehicle && !r.users.empty()) {
      const int t = trips[r.vehicle]++;
      r.vehicle = t < layout.trips ? layout.first_slot(r.vehicle) + t : kNoVehicle;
    }
    out.push_back(std::move(r));
  }
  return out;
}

}  // namespace nctd::search
